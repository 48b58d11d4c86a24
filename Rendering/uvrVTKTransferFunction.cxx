#include "uvrVTKTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <vector>

namespace uvr
{
bool ConvertTransferFunction(vtkVolumeProperty* property, TransferFunction& out, bool* approximated)
{
  out.Clear();
  vtkColorTransferFunction* color = property ? property->GetRGBTransferFunction(0) : nullptr;
  vtkPiecewiseFunction* opacity = property ? property->GetScalarOpacity(0) : nullptr;
  if (!color || !opacity || color->GetSize() == 0 || opacity->GetSize() == 0)
  {
    return false;
  }
  const double unit = property->GetScalarOpacityUnitDistance(0);
  std::vector<double> xs;
  bool linear = color->GetColorSpace() == VTK_CTF_RGB;
  double node[6];
  for (int i = 0; i < color->GetSize(); ++i)
  {
    color->GetNodeValue(i, node);
    xs.push_back(node[0]);
    linear = linear && node[4] == 0.5 && node[5] == 0.0;
  }
  double pnode[4];
  for (int i = 0; i < opacity->GetSize(); ++i)
  {
    opacity->GetNodeValue(i, pnode);
    xs.push_back(pnode[0]);
    linear = linear && pnode[2] == 0.5 && pnode[3] == 0.0;
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  if (!linear && xs.size() > 1)
  {
    std::vector<double> dense;
    for (std::size_t i = 0; i + 1 < xs.size(); ++i)
    {
      for (int k = 0; k < kNonLinearSamples; ++k)
      {
        dense.push_back(xs[i] + (xs[i + 1] - xs[i]) * k / kNonLinearSamples);
      }
    }
    dense.push_back(xs.back());
    xs.swap(dense);
  }
  for (double x : xs)
  {
    double rgb[3];
    color->GetColor(x, rgb);
    out.AddNode(x, rgb[0], rgb[1], rgb[2], opacity->GetValue(x) / unit);
  }
  if (approximated)
  {
    *approximated = !linear;
  }
  return true;
}
}
