// Unit test of uvr::TetMeshVerifier on hand-built meshes: clean, cracked, non-manifold, overlapping,
// inverted, flat, invalid, boundary mismatch; and a 1M-tet timing.
#include "uvrTetMeshVerifier.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

namespace
{
using Ids = std::vector<std::int64_t>;
int failures = 0;

void Check(bool ok, const std::string& what)
{
  if (!ok)
  {
    std::cerr << "FAILED: " << what << "\n";
    ++failures;
  }
}

uvr::TetMeshReport Run(const std::vector<double>& points, const Ids& tets, const Ids* boundary = nullptr)
{
  uvr::TetMeshView view;
  view.Points = points.data();
  view.NumberOfPoints = static_cast<std::int64_t>(points.size() / 3);
  view.Tets = tets.data();
  view.NumberOfTets = static_cast<std::int64_t>(tets.size() / 4);
  return uvr::TetMeshVerifier::Verify(
    view, boundary ? boundary->data() : nullptr, boundary ? static_cast<std::int64_t>(boundary->size() / 3) : 0);
}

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
const Ids kOctaBoundary = { A, B, T, B, C, T, C, D, T, D, A, T, B, A, U, C, B, U, D, C, U, A, D, U };

void TestTwoTets()
{
  // ABC with T above and U below; both positive.
  const Ids tets = { A, B, C, T, A, C, B, U };
  const uvr::TetMeshReport r = Run(kOcta, tets);
  Check(r.IsClean(), "two tets sharing a face: clean: " + r.Summary());
  Check(r.InteriorTriangles == 1 && r.BoundaryTriangles == 6 && r.DistinctTriangles == 7,
    "two tets: 1 interior, 6 boundary triangles");
  Check(std::fabs(r.TotalVolume - 1.0 / 3) < 1e-15 && r.InvertedTets == 0, "two tets: volume 1/6 + 1/6");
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

  const uvr::TetMeshReport g = Run(kOcta, good, &kOctaBoundary);
  Check(g.IsClean() && g.BoundaryGiven &&  g.InteriorTriangles == 4 && std::fabs(g.TotalVolume - 2.0 / 3) < 1e-15,
    "consistently split octahedron: clean, 4 interior triangles: " + g.Summary());

  const uvr::TetMeshReport c = Run(kOcta, cracked, &kOctaBoundary);
  Check(!c.IsClean() && c.Cracks == 4 && c.UncoveredBoundary == 0 && c.BoundaryMismatch == 4 &&
      c.InteriorTriangles == 2,
    "octahedron split along A-C above and B-D below: 4 cracks: " + c.Summary());
  Check(c.NonManifoldTriangles == 0 && c.InvertedTets == 0 && std::fabs(c.TotalVolume - 2.0 / 3) < 1e-15,
    "cracked octahedron: the crack is the only problem");
}

void TestNonManifoldAndOverlap()
{
  // A third apex below: two tets on the same side of ABC overlap; with T a third one makes it non-manifold.
  std::vector<double> pts = kOcta;
  pts.insert(pts.end(), { 0.4, 0.3, -2 });
  const std::int64_t V = 6;
  const uvr::TetMeshReport overlap = Run(pts, { A, C, B, U, A, C, B, V });
  Check(overlap.SameSideTriangles == 1 && overlap.NonManifoldTriangles == 0 && !overlap.IsClean(),
    "two tets on the same side of a face: overlap reported: " + overlap.Summary());
  const uvr::TetMeshReport nm = Run(pts, { A, B, C, T, A, C, B, U, A, C, B, V });
  Check(nm.NonManifoldTriangles == 1 && !nm.IsClean(), "face shared by three tets: non-manifold: " + nm.Summary());
}

void TestBadTets()
{
  std::vector<double> pts = kOcta;
  pts.insert(pts.end(), { 2, 0, 0 }); // 6: collinear with A and B
  const uvr::TetMeshReport inverted = Run(pts, { A, C, B, T });
  Check(inverted.InvertedTets == 1 && inverted.TotalVolume < 0 && !inverted.IsClean(), "inverted tet counted");
  const uvr::TetMeshReport flat = Run(pts, { A, B, C, D });
  Check(flat.ZeroVolumeTets == 1 && flat.InvertedTets == 0 && !flat.IsClean(), "coplanar tet counted as zero volume");
  const uvr::TetMeshReport invalid = Run(pts, { A, B, B, T, A, B, C, 99, A, B, C, -1 });
  Check(invalid.InvalidTets == 3 && invalid.DistinctTriangles == 0 && !invalid.IsClean(),
    "repeated / out-of-range ids counted invalid and skipped");
  // Sanity: the same-side check must not fire on an inverted pair that is merely mirrored.
  const uvr::TetMeshReport mirrored = Run(pts, { A, C, B, T, A, B, C, U });
  Check(mirrored.InvertedTets == 2 && mirrored.SameSideTriangles == 0, "two inverted neighbours are not an overlap");
}

void TestBoundaryMismatch()
{
  const Ids tets = { A, B, C, T, A, C, D, T, A, C, B, U, A, D, C, U };
  Ids extra = kOctaBoundary;
  extra.insert(extra.end(), { A, B, C }); // interior triangle claimed as boundary
  const uvr::TetMeshReport r = Run(kOcta, tets, &extra);
  Check(r.UncoveredBoundary == 1 && r.Cracks == 0 && r.BoundaryMismatch == 1, "interior triangle listed as boundary: 1 uncovered");
  Ids missing(kOctaBoundary.begin(), kOctaBoundary.end() - 3);
  const uvr::TetMeshReport m = Run(kOcta, tets, &missing);
  Check(m.Cracks == 1 && m.UncoveredBoundary == 0 && m.BoundaryMismatch == 1, "boundary triangle not given: 1 crack");
  Ids reversed = kOctaBoundary;
  std::reverse(reversed.begin(), reversed.end()); // every triangle reversed: orientation is ignored
  Check(Run(kOcta, tets, &reversed).IsClean(), "boundary orientation is ignored");
}

// n^3 unit cubes, each split into the 6 Kuhn tets around its main diagonal (conforming).
void MakeKuhnGrid(int n, std::vector<double>& pts, Ids& tets)
{
  const auto id = [n](int i, int j, int k) { return std::int64_t(i) + (n + 1) * (std::int64_t(j) + (n + 1) * k); };
  pts.clear();
  tets.clear();
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        pts.insert(pts.end(), { double(i), double(j), double(k) });
  const int axes[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 2, 1, 0 } };
  const bool even[6] = { true, false, false, true, true, false };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (int p = 0; p < 6; ++p)
        {
          int c[3] = { i, j, k };
          std::int64_t t[4];
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[axes[p][s]];
            t[s + 1] = id(c[0], c[1], c[2]);
          }
          // Axis order x,y,z gives det(e_x, e_x+e_y, e_x+e_y+e_z) = +1; odd permutations flip it.
          if (!even[p])
          {
            std::swap(t[1], t[2]);
          }
          tets.insert(tets.end(), t, t + 4);
        }
}

void TestKuhnGridAndTiming()
{
  std::vector<double> pts;
  Ids tets;
  MakeKuhnGrid(2, pts, tets);
  const uvr::TetMeshReport small = Run(pts, tets);
  Check(small.IsClean() && small.BoundaryTriangles == 6 * 4 * 2 && std::fabs(small.TotalVolume - 8) < 1e-12,
    "2^3 Kuhn grid: clean, 48 boundary triangles, volume 8: " + small.Summary());

  const int n = 55; // 55^3 * 6 = 998,250 tets
  MakeKuhnGrid(n, pts, tets);
  const auto start = std::chrono::steady_clock::now();
  const uvr::TetMeshReport big = Run(pts, tets);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Check(big.IsClean() && big.BoundaryTriangles == 6LL * n * n * 2 && std::fabs(big.TotalVolume - n * n * n) < 1e-6,
    "55^3 Kuhn grid: clean: " + big.Summary());
  std::cout << "verified " << big.NumberOfTets << " tets in " << seconds << " s\n";
#if defined(__SANITIZE_ADDRESS__) || !defined(__OPTIMIZE__)
  // Instrumented or unoptimized builds only report the time.
#else
  Check(seconds < 2.0, "1M tets verified in under 2 s (took " + std::to_string(seconds) + " s)");
#endif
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
  if (failures)
  {
    std::cerr << failures << " check(s) failed\n";
    return 1;
  }
  return 0;
}
