#include "uvrVTKScalars.h"

#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkVolumeProperty.h"

#include <cmath>

namespace uvr
{
double ScalarAt(vtkDataArray* scalars, vtkIdType id, int component)
{
  const int components = scalars->GetNumberOfComponents();
  if (component >= 0 || components == 1)
  {
    return scalars->GetComponent(id, component < 0 ? 0 : component);
  }
  double sum = 0.0;
  for (int c = 0; c < components; ++c)
  {
    const double v = scalars->GetComponent(id, c);
    sum += v * v;
  }
  return std::sqrt(sum);
}

int EffectiveComponent(int requested, vtkVolumeProperty* property)
{
  if (requested != kComponentFromTransferFunction)
  {
    return requested;
  }
  vtkColorTransferFunction* color = property ? property->GetRGBTransferFunction(0) : nullptr;
  if (!color)
  {
    return 0;
  }
  return color->GetVectorMode() == vtkScalarsToColors::MAGNITUDE ? -1 : color->GetVectorComponent();
}

void FiniteScalarRange(vtkDataArray* scalars, int component, double range[2])
{
  const int components = scalars->GetNumberOfComponents();
  scalars->GetFiniteRange(range, component < 0 && components == 1 ? 0 : component);
  if (!(range[0] <= range[1]))
  {
    range[0] = 0.0;
    range[1] = 1.0;
  }
}

void ConvertScalars(vtkDataArray* scalars, vtkIdType count, int component, std::vector<double>& out)
{
  out.resize(static_cast<std::size_t>(count));
  for (vtkIdType id = 0; id < count; ++id)
  {
    out[static_cast<std::size_t>(id)] = ScalarAt(scalars, id, component);
  }
}
}
