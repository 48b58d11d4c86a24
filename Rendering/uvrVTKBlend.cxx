#include "uvrVTKBlend.h"

#include "vtkVolumeRayCaster.h"

namespace uvr
{
// One spelling of each value: the VTK classes' enums are the kernel's.
static_assert(vtkVolumeRayCaster::COMPOSITE_BLEND == static_cast<int>(BlendMode::Composite), "");
static_assert(
  vtkVolumeRayCaster::MAXIMUM_INTENSITY_BLEND == static_cast<int>(BlendMode::MaximumIntensity), "");
static_assert(
  vtkVolumeRayCaster::MINIMUM_INTENSITY_BLEND == static_cast<int>(BlendMode::MinimumIntensity), "");
static_assert(
  vtkVolumeRayCaster::AVERAGE_INTENSITY_BLEND == static_cast<int>(BlendMode::AverageIntensity), "");
static_assert(vtkVolumeRayCaster::ADDITIVE_BLEND == static_cast<int>(BlendMode::Additive), "");
static_assert(vtkVolumeRayCaster::ABSORPTION_BLEND == static_cast<int>(BlendMode::Absorption), "");

bool ConvertBlendMode(int vtkBlendMode, const double averageRange[2], const double scalarRange[2],
  double opacityUnitDistance, BlendSettings& out, std::string& error)
{
  switch (vtkBlendMode)
  {
    case vtkVolumeRayCaster::COMPOSITE_BLEND:
    case vtkVolumeRayCaster::MAXIMUM_INTENSITY_BLEND:
    case vtkVolumeRayCaster::MINIMUM_INTENSITY_BLEND:
    case vtkVolumeRayCaster::AVERAGE_INTENSITY_BLEND:
    case vtkVolumeRayCaster::ADDITIVE_BLEND:
    case vtkVolumeRayCaster::ABSORPTION_BLEND:
      out.Mode = static_cast<BlendMode>(vtkBlendMode);
      break;
    default:
      error = "BlendMode " + std::to_string(vtkBlendMode) +
        " is not drawn: use COMPOSITE, MAXIMUM_INTENSITY, MINIMUM_INTENSITY, AVERAGE_INTENSITY, "
        "ADDITIVE or ABSORPTION.";
      return false;
  }
  out.AverageRange[0] = averageRange[0];
  out.AverageRange[1] = averageRange[1];
  out.ScalarRange[0] = scalarRange[0];
  out.ScalarRange[1] = scalarRange[1];
  out.OpacityUnitDistance = opacityUnitDistance;
  return true;
}
}
