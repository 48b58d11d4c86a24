// uvrVTKBlend: a VTK blend mode value (vtkVolumeMapper::BlendModes, 0 to 4, and UVR's
// ABSORPTION_BLEND, 16) as the kernels' blend settings (uvrRayBlend.h), with what the intensity
// modes normalise by. The one conversion for vtkCellWalkRayCaster and the mapper. Private to UVR's
// modules.
#ifndef uvrVTKBlend_h
#define uvrVTKBlend_h

#include "uvrRenderingModule.h"

#include "uvrRayBlend.h"

#include <string>

namespace uvr
{
/// False, with `error` set for the user, for a mode UVR does not draw (ISOSURFACE_BLEND,
/// SLICE_BLEND, an unknown value).
UVRRENDERING_EXPORT bool ConvertBlendMode(int vtkBlendMode, const double averageRange[2],
  const double scalarRange[2], double opacityUnitDistance, BlendSettings& out, std::string& error);
}

#endif
