// Unit test of uvr::TetMeshVerifier on hand-built meshes: clean, cracked, non-manifold,
// overlapping, inverted, flat, invalid, boundary mismatch; and a 1M-tet mesh, its verification time
// printed.
#include "uvrTestMesh.h"
#include "uvrTestTetrahedralization.h"
#include "uvrTetMeshVerifier.h"
#include "uvrUnitTest.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
using Ids = std::vector<std::int64_t>;
using uvrtest::Check;
using uvrtest::Verify;

// Square A B C D at z = 0 with apexes T above and U below: two square pyramids glued on ABCD.
const std::vector<double> kOcta = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1, 0.5, 0.5, -1 };
enum
{
  A,
  B,
  C,
  D,
  T,
  U
};
// The 8 side triangles, outward.
const Ids kOctaBoundary = { A, B, T, B, C, T, C, D, T, D, A, T, B, A, U, C, B, U, D, C, U, A, D,
  U };

void TestTwoTets()
{
  // ABC with T above and U below; both positive.
  const Ids tets = { A, B, C, T, A, C, B, U };
  const uvr::TetMeshReport r = Verify(kOcta, tets);
  Check(r.IsClean(), "two tets sharing a face: clean: " + r.Summary());
  Check(r.InteriorTriangles == 1 && r.BoundaryTriangles == 6 && r.DistinctTriangles == 7,
    "two tets: 1 interior, 6 boundary triangles");
  Check(std::fabs(r.TotalVolume - 1.0 / 3) < 1e-15 && r.InvertedTets == 0,
    "two tets: volume 1/6 + 1/6");
  Check(!r.BoundaryGiven && r.Cracks == 0, "no boundary given: no crack count");
}

void TestCrack()
{
  // Top pyramid split along A-C, bottom one along A-C (consistent) or B-D (cracked).
  const Ids top = { A, B, C, T, A, C, D, T };
  const Ids bottomAC = { A, C, B, U, A, D, C, U };
  const Ids bottomBD = { B, A, D, U, B, D, C, U };
  Ids good = top, cracked = top;
  good.insert(good.end(), bottomAC.begin(), bottomAC.end());
  cracked.insert(cracked.end(), bottomBD.begin(), bottomBD.end());

  const uvr::TetMeshReport g = Verify(kOcta, good, &kOctaBoundary);
  Check(g.IsClean() && g.BoundaryGiven && g.InteriorTriangles == 4 &&
      std::fabs(g.TotalVolume - 2.0 / 3) < 1e-15,
    "consistently split octahedron: clean, 4 interior triangles: " + g.Summary());

  const uvr::TetMeshReport c = Verify(kOcta, cracked, &kOctaBoundary);
  Check(!c.IsClean() && c.Cracks == 4 && c.UncoveredBoundary == 0 && c.BoundaryMismatch == 4 &&
      c.InteriorTriangles == 2,
    "octahedron split along A-C above and B-D below: 4 cracks: " + c.Summary());
  Check(c.NonManifoldTriangles == 0 && c.InvertedTets == 0 &&
      std::fabs(c.TotalVolume - 2.0 / 3) < 1e-15,
    "cracked octahedron: the crack is the only problem");
}

void TestNonManifoldAndOverlap()
{
  // A third apex below: two tets on the same side of ABC overlap; with T a third one makes it
  // non-manifold.
  std::vector<double> pts = kOcta;
  pts.insert(pts.end(), { 0.4, 0.3, -2 });
  const std::int64_t V = 6;
  const uvr::TetMeshReport overlap = Verify(pts, { A, C, B, U, A, C, B, V });
  Check(overlap.SameSideTriangles == 1 && overlap.NonManifoldTriangles == 0 && !overlap.IsClean(),
    "two tets on the same side of a face: overlap reported: " + overlap.Summary());
  const uvr::TetMeshReport nm = Verify(pts, { A, B, C, T, A, C, B, U, A, C, B, V });
  Check(nm.NonManifoldTriangles == 1 && !nm.IsClean(),
    "face shared by three tets: non-manifold: " + nm.Summary());
}

void TestBadTets()
{
  std::vector<double> pts = kOcta;
  pts.insert(pts.end(), { 2, 0, 0 }); // 6: collinear with A and B
  const uvr::TetMeshReport inverted = Verify(pts, { A, C, B, T });
  Check(inverted.InvertedTets == 1 && inverted.TotalVolume < 0 && !inverted.IsClean(),
    "inverted tet counted");
  const uvr::TetMeshReport flat = Verify(pts, { A, B, C, D });
  Check(flat.ZeroVolumeTets == 1 && flat.InvertedTets == 0 && !flat.IsClean(),
    "coplanar tet counted as zero volume");
  const uvr::TetMeshReport invalid = Verify(pts, { A, B, B, T, A, B, C, 99, A, B, C, -1 });
  Check(invalid.InvalidTets == 3 && invalid.DistinctTriangles == 0 && !invalid.IsClean(),
    "repeated / out-of-range ids counted invalid and skipped");
  // Sanity: the same-side check must not fire on an inverted pair that is merely mirrored.
  const uvr::TetMeshReport mirrored = Verify(pts, { A, C, B, T, A, B, C, U });
  Check(mirrored.InvertedTets == 2 && mirrored.SameSideTriangles == 0,
    "two inverted neighbours are not an overlap");
}

void TestBoundaryMismatch()
{
  const Ids tets = { A, B, C, T, A, C, D, T, A, C, B, U, A, D, C, U };
  Ids extra = kOctaBoundary;
  extra.insert(extra.end(), { A, B, C }); // interior triangle claimed as boundary
  const uvr::TetMeshReport r = Verify(kOcta, tets, &extra);
  Check(r.UncoveredBoundary == 1 && r.Cracks == 0 && r.BoundaryMismatch == 1,
    "interior triangle listed as boundary: 1 uncovered");
  Ids missing(kOctaBoundary.begin(), kOctaBoundary.end() - 3);
  const uvr::TetMeshReport m = Verify(kOcta, tets, &missing);
  Check(m.Cracks == 1 && m.UncoveredBoundary == 0 && m.BoundaryMismatch == 1,
    "boundary triangle not given: 1 crack");
  Ids reversed = kOctaBoundary;
  std::reverse(reversed.begin(), reversed.end()); // every triangle reversed: orientation is ignored
  Check(Verify(kOcta, tets, &reversed).IsClean(), "boundary orientation is ignored");
}

// n^3 unit cubes, each split into the 6 Kuhn tets around its main diagonal (conforming, positive).
uvrtest::OwnedMesh KuhnGrid(int n)
{
  const int cubes[3] = { n, n, n };
  const double origin[3] = { 0, 0, 0 };
  return uvrtest::MakeKuhnBlock(cubes, origin, 1.0, 1);
}

void TestKuhnGridAndTiming()
{
  const uvrtest::OwnedMesh grid = KuhnGrid(2);
  const uvr::TetMeshReport small = Verify(grid.Points, grid.Tets);
  Check(small.IsClean() && small.BoundaryTriangles == 6 * 4 * 2 &&
      std::fabs(small.TotalVolume - 8) < 1e-12,
    "2^3 Kuhn grid: clean, 48 boundary triangles, volume 8: " + small.Summary());

  const int n = 55; // 55^3 * 6 = 998,250 tets
  const uvrtest::OwnedMesh large = KuhnGrid(n);
  const auto start = std::chrono::steady_clock::now();
  const uvr::TetMeshReport big = Verify(large.Points, large.Tets);
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Check(big.IsClean() && big.BoundaryTriangles == 6LL * n * n * 2 &&
      std::fabs(big.TotalVolume - n * n * n) < 1e-6,
    "55^3 Kuhn grid: clean: " + big.Summary());
  // Printed, not checked: under ctest -j on a loaded machine a time limit fails for the load.
  std::printf("verified %lld tets in %g s\n", static_cast<long long>(big.NumberOfTets), seconds);
}
}

int main()
{
  TestTwoTets();
  TestCrack();
  TestNonManifoldAndOverlap();
  TestBadTets();
  TestBoundaryMismatch();
  TestKuhnGridAndTiming();
  return uvrtest::Finish("TestTetMeshVerifier");
}
