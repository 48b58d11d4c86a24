#include "vtkVolumeImageComparison.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkVolumeImageComparison);

namespace
{
struct DifferenceStatistics
{
  double SumSquared = 0;
  double Sum = 0;
  double Max = 0;
  vtkIdType Pixels = 0;
  bool Valid = false;
};

double Scale(vtkDataArray* array)
{
  return array->GetDataType() == VTK_UNSIGNED_CHAR ? 1.0 / 255.0 : 1.0;
}

DifferenceStatistics Compare(vtkImageData* a, vtkImageData* b, vtkDataArray* mask)
{
  DifferenceStatistics stats;
  vtkDataArray* pa = a ? a->GetPointData()->GetScalars() : nullptr;
  vtkDataArray* pb = b ? b->GetPointData()->GetScalars() : nullptr;
  if (!pa || !pb || pa->GetNumberOfTuples() != pb->GetNumberOfTuples() ||
    pa->GetNumberOfComponents() < 3 || pb->GetNumberOfComponents() < 3)
  {
    vtkGenericWarningMacro(
      "vtkVolumeImageComparison: images must have RGB scalars and equal size.");
    return stats;
  }
  if (mask && mask->GetNumberOfTuples() != pa->GetNumberOfTuples())
  {
    vtkGenericWarningMacro("vtkVolumeImageComparison: the mask must have one value per pixel.");
    return stats;
  }
  const double sa = Scale(pa), sb = Scale(pb);
  for (vtkIdType p = 0; p < pa->GetNumberOfTuples(); ++p)
  {
    if (mask && mask->GetComponent(p, 0) <= 0.5)
    {
      continue;
    }
    ++stats.Pixels;
    for (int c = 0; c < 3; ++c)
    {
      const double d = pb->GetComponent(p, c) * sb - pa->GetComponent(p, c) * sa;
      stats.Sum += d;
      stats.SumSquared += d * d;
      stats.Max = std::max(stats.Max, std::fabs(d));
    }
  }
  stats.Valid = stats.Pixels > 0;
  if (!stats.Valid)
  {
    vtkGenericWarningMacro("vtkVolumeImageComparison: the mask selects no pixel.");
  }
  return stats;
}
}

double vtkVolumeImageComparison::ComputeMSE(vtkImageData* a, vtkImageData* b, vtkDataArray* mask)
{
  const DifferenceStatistics s = Compare(a, b, mask);
  return s.Valid ? s.SumSquared / (3.0 * s.Pixels) : -1.0;
}

double vtkVolumeImageComparison::ComputeRMSE(vtkImageData* a, vtkImageData* b, vtkDataArray* mask)
{
  const double mse = ComputeMSE(a, b, mask);
  return mse < 0 ? -1.0 : std::sqrt(mse);
}

double vtkVolumeImageComparison::ComputePSNR(vtkImageData* a, vtkImageData* b, vtkDataArray* mask)
{
  const double mse = ComputeMSE(a, b, mask);
  if (mse < 0)
  {
    return -1.0;
  }
  return mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(1.0 / mse);
}

double vtkVolumeImageComparison::ComputeMeanDifference(
  vtkImageData* a, vtkImageData* b, vtkDataArray* mask)
{
  const DifferenceStatistics s = Compare(a, b, mask);
  return s.Valid ? s.Sum / (3.0 * s.Pixels) : 0.0;
}

double vtkVolumeImageComparison::ComputeMaxDifference(
  vtkImageData* a, vtkImageData* b, vtkDataArray* mask)
{
  return Compare(a, b, mask).Max;
}

vtkIdType vtkVolumeImageComparison::CountMaskedPixels(vtkImageData* a, vtkDataArray* mask)
{
  if (!mask)
  {
    return a ? a->GetNumberOfPoints() : 0;
  }
  vtkIdType count = 0;
  for (vtkIdType p = 0; p < mask->GetNumberOfTuples(); ++p)
  {
    count += mask->GetComponent(p, 0) > 0.5 ? 1 : 0;
  }
  return count;
}

void vtkVolumeImageComparison::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
