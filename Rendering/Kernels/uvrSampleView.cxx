#include "uvrSampleView.h"

#include <algorithm>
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

void UnprojectNDC(const double inv[16], double x, double y, double z, double p[3])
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
    UnprojectNDC(this->Inverse, nx, ny, 0.0, onFar);
    for (int k = 0; k < 3; ++k)
    {
      ray.Origin[k] = onFar[k];
      ray.Direction[k] = this->Direction[k];
    }
    ray.TMin = -INFINITY;
    return;
  }
  UnprojectNDC(this->Inverse, nx, ny, 1.0, onFar);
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

void PixelRays::Unproject(double x, double y, double z, double point[3]) const
{
  UnprojectNDC(this->Inverse, 2.0 * x / this->Samples.Width - 1.0,
    2.0 * y / this->Samples.Height - 1.0, z, point);
}

void PixelRays::Segment(double x, double y, double nearPoint[3], double farPoint[3]) const
{
  this->Unproject(x, y, -1.0, nearPoint);
  this->Unproject(x, y, 1.0, farPoint);
}

bool PixelRays::Make(const SampleView& view, std::optional<PixelRays>& rays)
{
  rays.reset();
  if (view.Width <= 0 || view.Height <= 0)
  {
    return false;
  }
  try
  {
    rays.emplace(view);
  }
  catch (const std::invalid_argument&)
  {
    return false;
  }
  return true;
}

void PixelRays::UnitRay(
  double x, double y, double origin[3], double direction[3], double& length) const
{
  double farPoint[3];
  this->Segment(x, y, origin, farPoint);
  for (int k = 0; k < 3; ++k)
  {
    direction[k] = farPoint[k] - origin[k];
  }
  length = std::sqrt(
    direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  for (int k = 0; k < 3; ++k)
  {
    direction[k] /= length;
  }
}

double PixelRays::DistanceOfDepth(double x, double y, double z) const
{
  double origin[3], direction[3], length, p[3];
  this->UnitRay(x, y, origin, direction, length);
  this->Unproject(x, y, z, p);
  return (p[0] - origin[0]) * direction[0] + (p[1] - origin[1]) * direction[1] +
    (p[2] - origin[2]) * direction[2];
}

Footprint PixelRays::FaceFootprint(const double* const* corners, int n, PixelBox& box) const
{
  const double* m = this->Samples.ModelToNDC;
  const int w = this->Samples.Width, h = this->Samples.Height;
  double lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
  int side = 0;
  for (int i = 0; i < n; ++i)
  {
    const double* p = corners[i];
    double c[4];
    for (int r = 0; r < 4; ++r)
      c[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
    // A point behind the eye projects onto the pixel whose line holds it (both signs cancel), so
    // only a face with corners on both sides of the eye's plane, or on it, is unbounded.
    const double scale = std::fabs(c[0]) + std::fabs(c[1]) + std::fabs(c[3]);
    const int s = c[3] > 1e-12 * scale ? 1 : (c[3] < -1e-12 * scale ? -1 : 0);
    if (s == 0 || (side != 0 && s != side))
      return Footprint::Unbounded;
    side = s;
    const double x = 0.5 * (c[0] / c[3] + 1.0) * w;
    const double y = 0.5 * (c[1] / c[3] + 1.0) * h;
    if (!std::isfinite(x) || !std::isfinite(y))
      return Footprint::Outside;
    lo[0] = std::min(lo[0], x);
    hi[0] = std::max(hi[0], x);
    lo[1] = std::min(lo[1], y);
    hi[1] = std::max(hi[1], y);
  }
  // Pixel i's centre is at x = i + 0.5.
  const double margin = 1e-3 * (1.0 + std::fabs(lo[0]) * 1e-6);
  const double i0 = std::ceil(lo[0] - 0.5 - margin), i1 = std::floor(hi[0] - 0.5 + margin);
  const double j0 = std::ceil(lo[1] - 0.5 - margin), j1 = std::floor(hi[1] - 0.5 + margin);
  if (i1 < 0.0 || j1 < 0.0 || i0 > w - 1.0 || j0 > h - 1.0 || i0 > i1 || j0 > j1)
    return Footprint::Outside;
  box.X0 = static_cast<int>(std::max(i0, 0.0));
  box.X1 = static_cast<int>(std::min(i1, w - 1.0));
  box.Y0 = static_cast<int>(std::max(j0, 0.0));
  box.Y1 = static_cast<int>(std::min(j1, h - 1.0));
  return Footprint::Box;
}
}
