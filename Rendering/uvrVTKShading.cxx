#include "uvrVTKShading.h"

#include "vtkCamera.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <cmath>

namespace uvr
{
ShadingSettings ConvertShading(
  vtkVolumeProperty* property, vtkLightCollection* lights, vtkCamera* camera)
{
  ShadingSettings out;
  if (!property)
  {
    return out;
  }
  out.Shade = property->GetShade(0) != 0;
  out.Ambient = property->GetAmbient(0);
  out.Diffuse = property->GetDiffuse(0);
  out.Specular = property->GetSpecular(0);
  out.SpecularPower = property->GetSpecularPower(0);
  if (property->HasGradientOpacity(0) && !property->GetDisableGradientOpacity(0))
  {
    vtkPiecewiseFunction* f = property->GetGradientOpacity(0);
    out.GradientOpacity = f && f->GetSize() > 0;
    double node[4];
    for (int i = 0; out.GradientOpacity && i < f->GetSize(); ++i)
    {
      f->GetNodeValue(i, node);
      out.GradientOpacityFunction.X.push_back(node[0]);
      out.GradientOpacityFunction.Y.push_back(node[1]);
    }
  }
  if (!out.Shade)
  {
    return out;
  }
  auto add = [&out](const double* from, const double* to, const double* color, double intensity)
  {
    Light light;
    double length = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      light.Direction[c] = from[c] - to[c];
      length += light.Direction[c] * light.Direction[c];
      light.Color[c] = color[c] * intensity;
    }
    length = std::sqrt(length);
    if (length > 0.0)
    {
      for (double& c : light.Direction)
      {
        c /= length;
      }
      out.Lights.push_back(light);
    }
  };
  if (lights)
  {
    vtkCollectionSimpleIterator it;
    lights->InitTraversal(it);
    while (vtkLight* light = lights->GetNextLight(it))
    {
      if (light->GetSwitch())
      {
        double position[3], focal[3];
        light->GetTransformedPosition(position);
        light->GetTransformedFocalPoint(focal);
        add(position, focal, light->GetDiffuseColor(), light->GetIntensity());
      }
    }
  }
  if (out.Lights.empty() && camera)
  {
    static const double white[3] = { 1.0, 1.0, 1.0 };
    add(camera->GetPosition(), camera->GetFocalPoint(), white, 1.0);
  }
  return out;
}
}
