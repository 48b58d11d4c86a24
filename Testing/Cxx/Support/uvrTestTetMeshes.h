// Small tet meshes and checks shared by the visibility-order unit tests
// (TestFaceAdjacency, TestMPVOSort). Header-only so each test stays one executable.
// OwnedMesh and the Kuhn block are in uvrTestMesh.h, which the filter-kernel tests use too.
#ifndef uvrTestTetMeshes_h
#define uvrTestTetMeshes_h

#include "uvrTestMesh.h"
#include "uvrTetMesh.h"
#include "uvrVisibilityOrderCheck.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

namespace uvrtest
{
/// Two tets on the triangle (0,1,2): tet 0 adds point 3 above z = 0, tet 1 point 4 below.
/// flipOrientation lists both with the other orientation.
inline OwnedMesh TwoTets(bool flipOrientation = false)
{
  OwnedMesh m;
  m.Points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, 1, 0.3, 0.3, -1 }; // points 0 to 4
  if (flipOrientation)
  {
    m.AddTet(3, 0, 2, 1);
    m.AddTet(2, 1, 0, 4);
  }
  else
  {
    m.AddTet(3, 0, 1, 2);
    m.AddTet(1, 2, 0, 4);
  }
  return m;
}

/// The parameter interval [tIn, tOut] (tIn >= tMin) of the ray o + t d inside tet `t`;
/// false when the ray misses it or only grazes it.
inline bool RayTetInterval(const OwnedMesh& m, std::int64_t t, const double o[3], const double d[3],
  double tMin, double& tIn, double& tOut)
{
  uvr::Ray ray;
  for (int k = 0; k < 3; ++k)
  {
    ray.Origin[k] = o[k];
    ray.Direction[k] = d[k];
  }
  ray.TMin = tMin;
  return uvr::RayTetInterval(m.View(), t, ray, tIn, tOut);
}

/// Casts rays and checks that, for every two tets that follow each other along a ray, the
/// farther one comes earlier in `order`. Perspective: rays from the eye `v` to points of the
/// box [lo, hi]; parallel: rays along `v` through such points. Returns the failures; `pairs`
/// gets the number of pairs checked, so a caller can insist the check saw something.
template <typename Rng>
std::int64_t RayOrderCheck(const OwnedMesh& m, const std::vector<std::int64_t>& order,
  const double v[3], bool parallel, const double lo[3], const double hi[3], int rays, Rng& rng,
  std::int64_t& pairs)
{
  const std::int64_t nt = static_cast<std::int64_t>(m.Tets.size() / 4);
  std::vector<std::int64_t> position(nt, -1);
  for (std::size_t i = 0; i < order.size(); ++i)
    position[order[i]] = static_cast<std::int64_t>(i);
  double diag = 0;
  for (int k = 0; k < 3; ++k)
    diag += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  std::int64_t failures = 0;
  pairs = 0;
  for (int r = 0; r < rays; ++r)
  {
    double target[3], o[3], d[3];
    for (int k = 0; k < 3; ++k)
      target[k] = lo[k] + (hi[k] - lo[k]) * (static_cast<double>(rng() % 1000003) / 1000003.0);
    double tMin = 0;
    for (int k = 0; k < 3; ++k)
    {
      d[k] = parallel ? v[k] : target[k] - v[k];
      o[k] = parallel ? target[k] : v[k];
    }
    if (parallel)
      tMin = -std::numeric_limits<double>::infinity();
    std::vector<std::pair<double, std::int64_t>> hits;
    for (std::int64_t t = 0; t < nt; ++t)
    {
      double a, b;
      if (RayTetInterval(m, t, o, d, tMin, a, b) && b - a > 1e-9 * (1 + diag))
        hits.emplace_back(a, t);
    }
    std::sort(hits.begin(), hits.end());
    for (std::size_t i = 0; i + 1 < hits.size(); ++i)
    {
      ++pairs;
      if (position[hits[i + 1].second] > position[hits[i].second])
      {
        if (failures < 5)
          std::fprintf(stderr, "  ray %d: tet %lld (nearer) drawn before tet %lld\n", r,
            static_cast<long long>(hits[i].second), static_cast<long long>(hits[i + 1].second));
        ++failures;
      }
    }
  }
  return failures;
}

/// True when `order` holds every id in [0, n) exactly once.
inline bool IsPermutation(const std::vector<std::int64_t>& order, std::int64_t n)
{
  if (static_cast<std::int64_t>(order.size()) != n)
    return false;
  std::vector<char> seen(n, 0);
  for (std::int64_t t : order)
  {
    if (t < 0 || t >= n || seen[t])
      return false;
    seen[t] = 1;
  }
  return true;
}
}

#endif
