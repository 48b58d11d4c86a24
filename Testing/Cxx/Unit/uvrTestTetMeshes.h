// Small tet meshes and checks shared by the visibility-order unit tests
// (TestFaceAdjacency, TestMPVOSort). Header-only so each test stays one executable.
#ifndef uvrTestTetMeshes_h
#define uvrTestTetMeshes_h

#include "uvrTetMesh.h"
#include "uvrVisibilityOrderCheck.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

namespace uvrtest
{
struct OwnedMesh
{
  std::vector<double> Points;
  std::vector<std::int64_t> Tets;
  uvr::TetMeshView View() const
  {
    uvr::TetMeshView v;
    v.Points = this->Points.data();
    v.NumberOfPoints = static_cast<std::int64_t>(this->Points.size() / 3);
    v.Tets = this->Tets.data();
    v.NumberOfTets = static_cast<std::int64_t>(this->Tets.size() / 4);
    return v;
  }
  std::int64_t AddPoint(double x, double y, double z)
  {
    this->Points.insert(this->Points.end(), { x, y, z });
    return static_cast<std::int64_t>(this->Points.size() / 3 - 1);
  }
  void AddTet(std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d)
  {
    this->Tets.insert(this->Tets.end(), { a, b, c, d });
  }
  /// Appends another mesh, its point ids shifted (no points merged).
  void Append(const OwnedMesh& other)
  {
    const std::int64_t shift = static_cast<std::int64_t>(this->Points.size() / 3);
    this->Points.insert(this->Points.end(), other.Points.begin(), other.Points.end());
    for (std::int64_t id : other.Tets)
      this->Tets.push_back(id + shift);
  }
};

inline double SignedVolume6(const double* pts, const std::int64_t* tet)
{
  const double* p0 = pts + 3 * tet[0];
  double e[3][3];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      e[i][k] = pts[3 * tet[i + 1] + k] - p0[k];
  return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
    e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
    e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
}

/// n[0] x n[1] x n[2] cubes of edge `h` from `origin`, each split into the 6 Kuhn tets around
/// its diagonal from the low to the high corner (0 -> e_i -> e_i + e_j -> 1 for every axis
/// order i, j, k). The split is translation invariant, so neighbouring cubes agree on the
/// diagonals of their shared squares and the mesh conforms. orientation +1 makes every tet
/// positively oriented, -1 every one negatively.
/// keep(i, j, k) says which cubes to build (all by default): points stay, unused or not.
template <typename Keep>
inline OwnedMesh MakeKuhnBlock(
  const int n[3], const double origin[3], double h, int orientation, Keep keep)
{
  OwnedMesh m;
  const std::int64_t px = n[0] + 1, py = n[1] + 1, pz = n[2] + 1;
  m.Points.reserve(3 * px * py * pz);
  for (std::int64_t k = 0; k < pz; ++k)
    for (std::int64_t j = 0; j < py; ++j)
      for (std::int64_t i = 0; i < px; ++i)
        m.AddPoint(origin[0] + h * i, origin[1] + h * j, origin[2] + h * k);
  static const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  m.Tets.reserve(24 * static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  for (std::int64_t k = 0; k < n[2]; ++k)
    for (std::int64_t j = 0; j < n[1]; ++j)
      for (std::int64_t i = 0; i < n[0]; ++i)
        for (const auto& perm : perms)
        {
          if (!keep(i, j, k))
            continue;
          std::int64_t c[3] = { i, j, k };
          std::int64_t ids[4];
          ids[0] = c[0] + px * (c[1] + py * c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[perm[s]];
            ids[s + 1] = c[0] + px * (c[1] + py * c[2]);
          }
          const double v = SignedVolume6(m.Points.data(), ids);
          if ((v > 0) != (orientation > 0))
            std::swap(ids[2], ids[3]);
          m.AddTet(ids[0], ids[1], ids[2], ids[3]);
        }
  return m;
}

inline OwnedMesh MakeKuhnBlock(const int n[3], const double origin[3], double h, int orientation)
{
  return MakeKuhnBlock(n, origin, h, orientation, [](std::int64_t, std::int64_t, std::int64_t) { return true; });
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
