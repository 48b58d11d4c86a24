// The unit tests' own copy of VTK's camera conventions (vtkCamera): a look-at camera, its
// projection matrix (what vtkCamera::GetCompositeProjectionTransformMatrix gives) as a
// uvr::SampleView. Header-only; for the rendering kernels' tests.
#ifndef uvrTestCamera_h
#define uvrTestCamera_h

#include "uvrSampleView.h"

#include <cmath>

namespace uvrtest
{
// A look-at camera (vtkCamera's conventions).
struct TestCamera
{
  double Position[3] = { 0.0, 0.0, 1.0 };
  double FocalPoint[3] = { 0.0, 0.0, 0.0 };
  double ViewUp[3] = { 0.0, 1.0, 0.0 };
  double ViewAngle = 30.0; ///< vertical, degrees (perspective)
  bool ParallelProjection = false;
  double ParallelScale = 1.0; ///< half the viewport height in world units (parallel)
  double ClippingRange[2] = { 0.01, 1000.01 };
};

// Unit direction of projection, right and up of a look-at camera.
inline void CameraFrame(const TestCamera& c, double d[3], double r[3], double u[3])
{
  auto norm = [](double* v)
  {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; ++k)
    {
      v[k] /= n;
    }
  };
  for (int k = 0; k < 3; ++k)
  {
    d[k] = c.FocalPoint[k] - c.Position[k];
  }
  norm(d);
  r[0] = d[1] * c.ViewUp[2] - d[2] * c.ViewUp[1];
  r[1] = d[2] * c.ViewUp[0] - d[0] * c.ViewUp[2];
  r[2] = d[0] * c.ViewUp[1] - d[1] * c.ViewUp[0];
  norm(r);
  u[0] = r[1] * d[2] - r[2] * d[1];
  u[1] = r[2] * d[0] - r[0] * d[2];
  u[2] = r[0] * d[1] - r[1] * d[0];
}

// Projection times view, row-major, for a w x h grid (aspect w / h), depth range [-1, 1].
inline uvr::SampleView ViewOf(const TestCamera& c, int w, int h)
{
  double d[3], r[3], u[3];
  CameraFrame(c, d, r, u);
  const double n = c.ClippingRange[0], f = c.ClippingRange[1];
  const double aspect = double(w) / h;
  double view[16] = {};
  for (int k = 0; k < 3; ++k)
  {
    view[k] = r[k];
    view[4 + k] = u[k];
    view[8 + k] = -d[k];
  }
  for (int row = 0; row < 3; ++row)
  {
    view[4 * row + 3] = -(view[4 * row] * c.Position[0] + view[4 * row + 1] * c.Position[1] +
      view[4 * row + 2] * c.Position[2]);
  }
  view[15] = 1.0;
  double projection[16] = {};
  if (c.ParallelProjection)
  {
    projection[0] = 1.0 / (c.ParallelScale * aspect);
    projection[5] = 1.0 / c.ParallelScale;
    projection[10] = -2.0 / (f - n);
    projection[11] = -(f + n) / (f - n);
    projection[15] = 1.0;
  }
  else
  {
    const double th = std::tan(0.5 * c.ViewAngle * 3.14159265358979323846 / 180.0);
    projection[0] = 1.0 / (th * aspect);
    projection[5] = 1.0 / th;
    projection[10] = -(f + n) / (f - n);
    projection[11] = -2.0 * f * n / (f - n);
    projection[14] = -1.0;
  }
  uvr::SampleView sv;
  for (int row = 0; row < 4; ++row)
  {
    for (int col = 0; col < 4; ++col)
    {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k)
      {
        sum += projection[4 * row + k] * view[4 * k + col];
      }
      sv.ModelToNDC[4 * row + col] = sum;
    }
  }
  sv.Width = w;
  sv.Height = h;
  sv.Parallel = c.ParallelProjection;
  for (int k = 0; k < 3; ++k)
  {
    sv.ViewPoint[k] = c.ParallelProjection ? d[k] : c.Position[k];
  }
  return sv;
}

inline TestCamera Parallel(
  const double eye[3], const double focal[3], const double up[3], double scale)
{
  TestCamera c;
  for (int k = 0; k < 3; ++k)
  {
    c.Position[k] = eye[k];
    c.FocalPoint[k] = focal[k];
    c.ViewUp[k] = up[k];
  }
  c.ParallelProjection = true;
  c.ParallelScale = scale;
  c.ClippingRange[0] = 0.1;
  c.ClippingRange[1] = 100.0;
  return c;
}

}

#endif
