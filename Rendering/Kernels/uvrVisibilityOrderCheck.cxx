#include "uvrVisibilityOrderCheck.h"
#include "uvrVector3.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace uvr
{
bool RayTetInterval(
  const TetMeshView& mesh, std::int64_t t, const Ray& ray, double& tIn, double& tOut)
{
  const std::int64_t* tet = mesh.Tets + 4 * t;
  for (int i = 0; i < 4; ++i)
    if (tet[i] < 0 || tet[i] >= mesh.NumberOfPoints)
      return false;
  tIn = ray.TMin;
  tOut = std::numeric_limits<double>::infinity();
  for (int f = 0; f < 4; ++f)
  {
    const double* p0 = mesh.Points + 3 * tet[kTetFaceVertices[f][0]];
    const double* p1 = mesh.Points + 3 * tet[kTetFaceVertices[f][1]];
    const double* p2 = mesh.Points + 3 * tet[kTetFaceVertices[f][2]];
    const double* opposite = mesh.Points + 3 * tet[f];
    double u[3], v[3], n[3];
    for (int k = 0; k < 3; ++k)
    {
      u[k] = p1[k] - p0[k];
      v[k] = p2[k] - p0[k];
    }
    Cross(u, v, n);
    double side = 0.0, num = 0.0, den = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      side += n[k] * (opposite[k] - p0[k]);
      num += n[k] * (ray.Origin[k] - p0[k]);
      den += n[k] * ray.Direction[k];
    }
    if (side == 0.0)
      return false;
    if (side > 0.0) // make n point out of the tet
    {
      num = -num;
      den = -den;
    }
    // Inside the half-space where num + t den <= 0.
    if (den == 0.0)
    {
      if (num > 0.0)
        return false;
      continue;
    }
    const double tc = -num / den;
    if (den > 0.0)
      tOut = std::min(tOut, tc);
    else
      tIn = std::max(tIn, tc);
  }
  return tOut > tIn;
}

RayOrderCheckResult CheckRayOrder(const TetMeshView& mesh, const std::vector<Ray>& rays,
  const std::vector<std::int64_t>& orderBackToFront, double minimumLength)
{
  RayOrderCheckResult result;
  result.Rays = static_cast<std::int64_t>(rays.size());
  const std::int64_t nt = mesh.NumberOfTets;
  if (minimumLength <= 0.0)
  {
    double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], mesh.Points[3 * p + k]);
        hi[k] = std::max(hi[k], mesh.Points[3 * p + k]);
      }
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k)
      d2 += mesh.NumberOfPoints > 0 ? (hi[k] - lo[k]) * (hi[k] - lo[k]) : 0.0;
    minimumLength = 1e-9 * std::sqrt(d2);
  }
  std::vector<std::int64_t> position(nt, -1);
  for (std::size_t i = 0; i < orderBackToFront.size(); ++i)
  {
    const std::int64_t t = orderBackToFront[i];
    if (t >= 0 && t < nt)
      position[t] = static_cast<std::int64_t>(i);
  }
  // Slab test data per ray, structure of arrays so the box test over all rays vectorizes.
  // A zero direction component gets a huge finite inverse instead of infinity: the slab is
  // then all or nothing as it should be, and no 0 * inf makes a NaN.
  const std::size_t nr = rays.size();
  std::vector<double> soa(7 * nr);
  double* ox = soa.data();
  double* oy = ox + nr;
  double* oz = oy + nr;
  double* ix = oz + nr;
  double* iy = ix + nr;
  double* iz = iy + nr;
  double* tmin = iz + nr;
  for (std::size_t r = 0; r < nr; ++r)
  {
    const Ray& ray = rays[r];
    ox[r] = ray.Origin[0];
    oy[r] = ray.Origin[1];
    oz[r] = ray.Origin[2];
    double* inv[3] = { ix, iy, iz };
    for (int k = 0; k < 3; ++k)
      inv[k][r] = ray.Direction[k] != 0.0 ? 1.0 / ray.Direction[k] : 1e300;
    tmin[r] = std::max(ray.TMin, -1e300);
  }
  std::vector<unsigned char> maybe(nr);
  std::vector<std::vector<std::pair<double, std::int64_t>>> hits(nr);
  for (std::int64_t t = 0; t < nt; ++t)
  {
    const std::int64_t* tet = mesh.Tets + 4 * t;
    bool valid = true;
    double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (int i = 0; i < 4 && valid; ++i)
    {
      valid = tet[i] >= 0 && tet[i] < mesh.NumberOfPoints;
      if (!valid)
        break;
      const double* p = mesh.Points + 3 * tet[i];
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    }
    if (!valid)
      continue;
    bool any = false;
    for (std::size_t r = 0; r < nr; ++r)
    {
      const double ax = (lo[0] - ox[r]) * ix[r], bx = (hi[0] - ox[r]) * ix[r];
      const double ay = (lo[1] - oy[r]) * iy[r], by = (hi[1] - oy[r]) * iy[r];
      const double az = (lo[2] - oz[r]) * iz[r], bz = (hi[2] - oz[r]) * iz[r];
      const double t0 =
        std::max(std::max(tmin[r], std::min(ax, bx)), std::max(std::min(ay, by), std::min(az, bz)));
      const double t1 = std::min(std::min(std::max(ax, bx), std::max(ay, by)), std::max(az, bz));
      // A box reject only: conservative by a relative margin.
      const bool m = t1 >= t0 - 1e-9 * (std::fabs(t0) + std::fabs(t1) + 1.0);
      maybe[r] = m;
      any |= m;
    }
    if (!any)
      continue;
    for (std::size_t r = 0; r < nr; ++r)
    {
      double tIn, tOut;
      if (maybe[r] && RayTetInterval(mesh, t, rays[r], tIn, tOut) && tOut - tIn > minimumLength)
        hits[r].emplace_back(0.5 * (tIn + tOut), t);
    }
  }
  for (auto& list : hits)
  {
    std::sort(list.begin(), list.end());
    result.Hits += static_cast<std::int64_t>(list.size());
    for (std::size_t i = 0; i + 1 < list.size(); ++i)
    {
      ++result.Pairs;
      const std::int64_t nearer = position[list[i].second], farther = position[list[i + 1].second];
      if (nearer < 0 || farther < 0 || farther > nearer)
        ++result.Violations;
    }
  }
  return result;
}

std::vector<Ray> SampleRays(const SampleView& view, int columns, int rows)
{
  const PixelRays pixels(view);
  std::vector<Ray> rays;
  if (columns < 1 || rows < 1)
    return rays;
  rays.reserve(static_cast<std::size_t>(columns) * rows);
  for (int r = 0; r < rows; ++r)
  {
    const int j = static_cast<int>(std::floor((r + 0.5) * view.Height / rows));
    for (int c = 0; c < columns; ++c)
    {
      const int i = static_cast<int>(std::floor((c + 0.5) * view.Width / columns));
      Ray ray;
      pixels.At(i + 0.5, j + 0.5, ray);
      rays.push_back(ray);
    }
  }
  return rays;
}
}
