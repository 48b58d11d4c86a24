// Helpers shared by the tetrahedralization tests (TestCellSplit, TestPolyhedronTetrahedralizer,
// TestTetMeshVerifier). Filter kernels and uvrTestMesh.h only: no rendering kernel.
#ifndef uvrTestTetrahedralization_h
#define uvrTestTetrahedralization_h

#include "uvrCellSplit.h"
#include "uvrTestMesh.h"
#include "uvrTetMeshVerifier.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace uvrtest
{
/// a == b to the relative tolerance `rel`, absolute where |b| < 1.
inline bool Near(double a, double b, double rel)
{
  return std::fabs(a - b) <= rel * std::max(1.0, std::fabs(b));
}

/// Steiner ids -1-k become points appended after the given ones.
inline void ResolveSteiner(std::vector<double>& points, std::vector<std::int64_t>& tets,
  std::vector<uvr::SteinerPoint>& steiner)
{
  const std::int64_t base = static_cast<std::int64_t>(points.size() / 3);
  for (const auto& s : steiner)
  {
    points.insert(points.end(), s.Position, s.Position + 3);
  }
  for (auto& id : tets)
  {
    if (id < 0)
    {
      id = base + (-1 - id);
    }
  }
  steiner.clear();
}

/// The verifier's report on the mesh, against the boundary triangles when given.
inline uvr::TetMeshReport Verify(const std::vector<double>& points,
  const std::vector<std::int64_t>& tets, const std::vector<std::int64_t>* boundary = nullptr)
{
  return uvr::TetMeshVerifier::Verify(MakeView(points, tets), boundary ? boundary->data() : nullptr,
    boundary ? static_cast<std::int64_t>(boundary->size() / 3) : 0);
}
}

#endif
