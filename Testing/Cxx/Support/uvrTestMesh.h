// A small tet mesh that owns its arrays, and a Kuhn-split block of cubes, for the unit tests.
// Only uvrTetMesh.h (Common/Kernels): the tetrahedralization tests use it too, and they link the
// filter kernels alone.
#ifndef uvrTestMesh_h
#define uvrTestMesh_h

#include "uvrTetMesh.h"

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace uvrtest
{
/// The view of points (3 doubles each) and tets (4 ids each) held in vectors.
inline uvr::TetMeshView MakeView(
  const std::vector<double>& points, const std::vector<std::int64_t>& tets)
{
  uvr::TetMeshView v;
  v.Points = points.data();
  v.NumberOfPoints = static_cast<std::int64_t>(points.size() / 3);
  v.Tets = tets.data();
  v.NumberOfTets = static_cast<std::int64_t>(tets.size() / 4);
  return v;
}

struct OwnedMesh
{
  std::vector<double> Points;
  std::vector<std::int64_t> Tets;
  uvr::TetMeshView View() const { return MakeView(this->Points, this->Tets); }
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
  return MakeKuhnBlock(
    n, origin, h, orientation, [](std::int64_t, std::int64_t, std::int64_t) { return true; });
}
}

#endif
