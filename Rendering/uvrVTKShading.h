// uvrVTKShading: a vtkVolumeProperty's shading (ShadeOn, Ambient, Diffuse, Specular,
// SpecularPower) and gradient opacity, with the renderer's lights, as the kernels' settings
// (uvrShading.h). The one conversion for vtkCellWalkRayCaster, the marched reference and the
// mapper. Private to UVR's modules.
#ifndef uvrVTKShading_h
#define uvrVTKShading_h

#include "uvrRenderingModule.h"

#include "uvrShading.h"

class vtkCamera;
class vtkLightCollection;
class vtkVolumeProperty;

namespace uvr
{
/// Component 0 of the property. Lights: those of the collection (a renderer's GetLights) that are
/// switched on, as directional lights in world coordinates (from the light's position towards its
/// focal point), colour = diffuse colour times intensity; with no collection, or none switched
/// on, a white headlight along the camera's direction of projection.
UVRRENDERING_EXPORT ShadingSettings ConvertShading(
  vtkVolumeProperty* property, vtkLightCollection* lights, vtkCamera* camera);
}

#endif
