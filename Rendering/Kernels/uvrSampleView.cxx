#include "uvrSampleView.h"

#include <cmath>
#include <stdexcept>

namespace uvr
{
namespace
{
// Gauss-Jordan with partial pivoting; false when singular.
bool Invert4(const double m[16], double inv[16])
{
  double a[4][8];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
    {
      a[r][c] = m[4 * r + c];
      a[r][c + 4] = r == c ? 1.0 : 0.0;
    }
  for (int c = 0; c < 4; ++c)
  {
    int pivot = c;
    for (int r = c + 1; r < 4; ++r)
      if (std::fabs(a[r][c]) > std::fabs(a[pivot][c]))
        pivot = r;
    if (a[pivot][c] == 0.0 || !std::isfinite(a[pivot][c]))
      return false;
    for (int k = 0; k < 8; ++k)
      std::swap(a[c][k], a[pivot][k]);
    const double s = 1.0 / a[c][c];
    for (int k = 0; k < 8; ++k)
      a[c][k] *= s;
    for (int r = 0; r < 4; ++r)
      if (r != c && a[r][c] != 0.0)
      {
        const double f = a[r][c];
        for (int k = 0; k < 8; ++k)
          a[r][k] -= f * a[c][k];
      }
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      inv[4 * r + c] = a[r][c + 4];
  return true;
}

void Unproject(const double inv[16], double x, double y, double z, double p[3])
{
  double h[4];
  for (int r = 0; r < 4; ++r)
    h[r] = inv[4 * r] * x + inv[4 * r + 1] * y + inv[4 * r + 2] * z + inv[4 * r + 3];
  for (int k = 0; k < 3; ++k)
    p[k] = h[k] / h[3];
}
}

PixelRays::PixelRays(const SampleView& view)
  : Samples(view)
{
  if (view.Width < 1 || view.Height < 1)
    throw std::invalid_argument("uvr::PixelRays: the sample grid needs at least one pixel");
  if (!Invert4(view.ModelToNDC, this->Inverse))
    throw std::invalid_argument("uvr::PixelRays: the model-to-NDC matrix is singular");
  const double* v = view.ViewPoint;
  const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (view.Parallel && !(len > 0.0))
    throw std::invalid_argument("uvr::PixelRays: zero direction of projection");
  for (int k = 0; k < 3; ++k)
    this->Direction[k] = view.Parallel ? v[k] / len : 0.0;
}

void PixelRays::At(double x, double y, Ray& ray) const
{
  const double nx = 2.0 * x / this->Samples.Width - 1.0;
  const double ny = 2.0 * y / this->Samples.Height - 1.0;
  double onFar[3];
  if (this->Samples.Parallel)
  {
    // A whole line along the direction of projection through the pixel centre; the same
    // direction the face tests use, so both agree on which cell is nearer.
    Unproject(this->Inverse, nx, ny, 0.0, onFar);
    for (int k = 0; k < 3; ++k)
    {
      ray.Origin[k] = onFar[k];
      ray.Direction[k] = this->Direction[k];
    }
    ray.TMin = -INFINITY;
    return;
  }
  Unproject(this->Inverse, nx, ny, 1.0, onFar);
  double d[3], len2 = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    d[k] = onFar[k] - this->Samples.ViewPoint[k];
    len2 += d[k] * d[k];
  }
  const double s = len2 > 0.0 ? 1.0 / std::sqrt(len2) : 0.0;
  for (int k = 0; k < 3; ++k)
  {
    ray.Origin[k] = this->Samples.ViewPoint[k];
    ray.Direction[k] = d[k] * s;
  }
  ray.TMin = 0.0;
}

bool PixelRays::Project(const double p[3], double& x, double& y) const
{
  const double* m = this->Samples.ModelToNDC;
  double h[4];
  for (int r = 0; r < 4; ++r)
    h[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
  if (!(h[3] > 0.0))
    return false;
  x = 0.5 * (h[0] / h[3] + 1.0) * this->Samples.Width;
  y = 0.5 * (h[1] / h[3] + 1.0) * this->Samples.Height;
  return std::isfinite(x) && std::isfinite(y);
}
}
