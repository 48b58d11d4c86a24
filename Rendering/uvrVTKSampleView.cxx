#include "uvrVTKSampleView.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"

namespace uvr
{
bool ComputeSampleView(vtkCamera* camera, vtkMatrix4x4* modelToWorld, double aspect, int width,
  int height, SampleView& view, std::string& error)
{
  static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  if (width < 1 || height < 1)
  {
    error = "The image is empty.";
    return false;
  }
  if (!(aspect > 0.0))
  {
    aspect = static_cast<double>(width) / height;
  }
  // The matrix is read here, not through a cached inverse, so one edited in place is honoured.
  const double* model = modelToWorld ? *modelToWorld->Element : identity;
  if (vtkMatrix4x4::Determinant(model) == 0.0)
  {
    error = "The model transform is singular.";
    return false;
  }
  double inverse[16];
  vtkMatrix4x4::Invert(model, inverse);
  view.Parallel = camera->GetParallelProjection() != 0;
  if (view.Parallel)
  {
    // A direction: the linear part only.
    const double* d = camera->GetDirectionOfProjection();
    for (int i = 0; i < 3; ++i)
    {
      view.ViewPoint[i] =
        inverse[4 * i] * d[0] + inverse[4 * i + 1] * d[1] + inverse[4 * i + 2] * d[2];
    }
  }
  else
  {
    double eye[4] = { 0.0, 0.0, 0.0, 1.0 };
    camera->GetPosition(eye);
    double m[4];
    vtkMatrix4x4::MultiplyPoint(inverse, eye, m);
    if (m[3] == 0.0)
    {
      error = "The model transform sends the eye to infinity.";
      return false;
    }
    for (int i = 0; i < 3; ++i)
    {
      view.ViewPoint[i] = m[i] / m[3];
    }
  }
  view.Width = width;
  view.Height = height;
  vtkMatrix4x4::Multiply4x4(
    *camera->GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0)->Element, model,
    view.ModelToNDC);
  return true;
}
}
