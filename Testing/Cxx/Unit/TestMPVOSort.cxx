// Unit test of uvr::MPVOSort: face-relation checks and an independent ray check on small meshes.
// UVR_BENCH=1 also prints the per-frame sort time for a 1.05M-tet block.
#include "uvrFaceAdjacency.h"
#include "uvrMPVOSort.h"
#include "uvrTestTetMeshes.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>

namespace
{
int Failures = 0;

void Check(bool ok, const char* what, int line)
{
  if (!ok)
  {
    std::fprintf(stderr, "FAILED (line %d): %s\n", line, what);
    ++Failures;
  }
}
#define CHECK(cond) Check((cond), #cond, __LINE__)

using uvrtest::OwnedMesh;

const uvr::MPVOSort::Mode kModes[] = { uvr::MPVOSort::MPVO, uvr::MPVOSort::MPVONC,
  uvr::MPVOSort::MPVONCDeferBoundary };
const char* const kModeNames[] = { "MPVO", "MPVONC", "MPVONCDeferBoundary" };

OwnedMesh TwoTets()
{
  OwnedMesh m;
  m.AddPoint(0, 0, 0);
  m.AddPoint(1, 0, 0);
  m.AddPoint(0, 1, 0);
  m.AddPoint(0.2, 0.2, 1);  // tet 0 above z = 0
  m.AddPoint(0.3, 0.3, -1); // tet 1 below
  m.AddTet(3, 0, 1, 2);
  m.AddTet(1, 2, 0, 4);
  return m;
}

void TestTwoTets()
{
  const OwnedMesh m = TwoTets();
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  for (uvr::MPVOSort::Mode mode : kModes)
  {
    uvr::MPVOSort sort;
    sort.SetMode(mode);
    std::vector<std::int64_t> order;
    const double above[3] = { 0.1, 0.2, 5 }, below[3] = { 0.4, -0.3, -5 };
    sort.Sort(m.View(), adj, above, false, order);
    CHECK(order == (std::vector<std::int64_t>{ 1, 0 })); // eye above: tet 1 is farther
    CHECK(sort.GetNumberOfOrderedFaces() == 1 && sort.GetNumberOfCycleBreaks() == 0);
    sort.Sort(m.View(), adj, below, false, order);
    CHECK(order == (std::vector<std::int64_t>{ 0, 1 }));
    // Parallel: looking down (direction -z) the eye is above.
    const double down[3] = { 0.3, 0, -2 }, up[3] = { 0, 0.1, 1 };
    sort.Sort(m.View(), adj, down, true, order);
    CHECK(order == (std::vector<std::int64_t>{ 1, 0 }));
    sort.Sort(m.View(), adj, up, true, order);
    CHECK(order == (std::vector<std::int64_t>{ 0, 1 }));
    // Eye in the plane of the shared face, or looking along it: edge-on, no relation.
    const double inPlane[3] = { 3, 4, 0 }, along[3] = { 1, 1, 0 };
    sort.Sort(m.View(), adj, inPlane, false, order);
    CHECK(sort.GetNumberOfOrderedFaces() == 0 && sort.GetNumberOfEdgeOnFaces() == 1);
    CHECK(uvrtest::IsPermutation(order, 2));
    sort.Sort(m.View(), adj, along, true, order);
    CHECK(sort.GetNumberOfOrderedFaces() == 0);
    // ...but just off the plane by more than the tolerance it decides again.
    const double nearPlane[3] = { 3, 4, 1e-9 };
    sort.Sort(m.View(), adj, nearPlane, false, order);
    CHECK(order == (std::vector<std::int64_t>{ 1, 0 }));
  }
  // The violation counter sees a wrong order.
  const double above[3] = { 0.1, 0.2, 5 };
  CHECK(uvr::CountOrderViolations(m.View(), adj, above, false, { 0, 1 }) == 1);
  CHECK(uvr::CountOrderViolations(m.View(), adj, above, false, { 1, 0 }) == 0);
  CHECK(uvr::CountOrderViolations(m.View(), adj, above, false, { 1 }) == 1);
}

struct BlockCase
{
  const char* Name;
  double V[3];
  bool Parallel;
};

// Checks one view of a mesh: a permutation, no face violations, no cycle breaks, and the
// ray check. Returns the ray pairs seen.
std::int64_t CheckView(const OwnedMesh& m, const uvr::FaceAdjacency& adj, uvr::MPVOSort& sort,
  const BlockCase& c, const double lo[3], const double hi[3], int rays, bool expectExact,
  std::mt19937& rng)
{
  std::vector<std::int64_t> order;
  sort.Sort(m.View(), adj, c.V, c.Parallel, order);
  const std::int64_t nt = static_cast<std::int64_t>(m.Tets.size() / 4);
  std::int64_t pairs = 0;
  const bool perm = uvrtest::IsPermutation(order, nt);
  CHECK(perm);
  if (!perm)
    return 0;
  const std::int64_t violations = uvr::CountOrderViolations(m.View(), adj, c.V, c.Parallel, order);
  const std::int64_t rayFailures =
    uvrtest::RayOrderCheck(m, order, c.V, c.Parallel, lo, hi, rays, rng, pairs);
  if (expectExact && (violations != 0 || rayFailures != 0 || sort.GetNumberOfCycleBreaks() != 0))
  {
    std::fprintf(stderr, "FAILED view %s (%g %g %g): %lld face violations, %lld ray failures, %lld cycle breaks\n",
      c.Name, c.V[0], c.V[1], c.V[2], static_cast<long long>(violations),
      static_cast<long long>(rayFailures), static_cast<long long>(sort.GetNumberOfCycleBreaks()));
    ++Failures;
  }
  if (!expectExact)
    std::printf("  (informative) %s: %lld face violations, %lld of %lld ray pairs wrong\n", c.Name,
      static_cast<long long>(violations), static_cast<long long>(rayFailures),
      static_cast<long long>(pairs));
  return pairs;
}

void TestKuhnBlock(int orientation, double shift)
{
  const int n[3] = { 3, 3, 3 };
  const double origin[3] = { shift, -0.5 * shift, 0.25 * shift };
  const OwnedMesh m = uvrtest::MakeKuhnBlock(n, origin, 1.0, orientation);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  CHECK(adj.GetNumberOfInteriorFaces() == 270);
  const double lo[3] = { origin[0], origin[1], origin[2] };
  const double hi[3] = { origin[0] + 3, origin[1] + 3, origin[2] + 3 };
  const double mid[3] = { origin[0] + 1.5, origin[1] + 1.5, origin[2] + 1.5 };
  std::mt19937 rng(12345);
  std::vector<BlockCase> cases;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz)
        if (dx || dy || dz)
        {
          cases.push_back({ "parallel", { double(dx), double(dy), double(dz) }, true });
          // the same directions from perspective eyes 4 units out, looking at the centre
          cases.push_back({ "perspective",
            { mid[0] - 4.0 * dx, mid[1] - 4.0 * dy, mid[2] - 4.0 * dz }, false });
        }
  cases.push_back({ "oblique parallel", { 0.3, -0.7, 0.55 }, true });
  cases.push_back({ "eye inside", { mid[0] + 0.37, mid[1] - 0.21, mid[2] + 0.13 }, false });
  cases.push_back({ "eye on a grid plane", { mid[0] + 0.5, mid[1] - 7, mid[2] + 0.2 }, false });
  cases.push_back({ "far eye", { mid[0] + 1e5, mid[1] + 3e4, mid[2] - 2e4 }, false });
  std::int64_t pairs = 0;
  for (uvr::MPVOSort::Mode mode : kModes)
  {
    uvr::MPVOSort sort;
    sort.SetMode(mode);
    for (const BlockCase& c : cases)
      pairs += CheckView(m, adj, sort, c, lo, hi, 40, true, rng);
  }
  CHECK(pairs > 10000); // the ray check saw plenty of consecutive tets
}

// Two blocks, one behind the other along x with a gap, seen from -x: the far block must come
// first across the empty space. MPVONC gets it; plain MPVO may not (printed only).
void TestTwoBlocks()
{
  const int n[3] = { 2, 2, 2 };
  const double o1[3] = { 0, 0, 0 }, o2[3] = { 3.5, 0, 0 };
  OwnedMesh m = uvrtest::MakeKuhnBlock(n, o2, 1.0, 1); // the far block first: ids matter
  m.Append(uvrtest::MakeKuhnBlock(n, o1, 1.0, 1));
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  const double lo[3] = { 0, 0, 0 }, hi[3] = { 5.5, 2, 2 };
  std::mt19937 rng(777);
  const BlockCase views[] = { { "two blocks, perspective", { -6, 1.1, 0.9 }, false },
    { "two blocks, parallel", { 1, 0.05, -0.03 }, true },
    { "two blocks, reversed", { 12, 1.1, 0.9 }, false } };
  uvr::MPVOSort sort; // MPVONC by default
  CHECK(sort.GetMode() == uvr::MPVOSort::MPVONC);
  std::int64_t pairs = 0;
  for (const BlockCase& c : views)
    pairs += CheckView(m, adj, sort, c, lo, hi, 60, true, rng);
  CHECK(pairs > 100);
  sort.SetMode(uvr::MPVOSort::MPVONCDeferBoundary);
  for (const BlockCase& c : views)
    CheckView(m, adj, sort, c, lo, hi, 60, true, rng);
  sort.SetMode(uvr::MPVOSort::MPVO);
  for (const BlockCase& c : views)
    CheckView(m, adj, sort, c, lo, hi, 60, false, rng);
}

// A U of cubes open towards +z (arms at x in [0,1] and [4,5], base at z in [0,1]), seen from
// -x: rays through both arms cross the gap. Connected, so the parts are not separated by
// seeding alone; the deferred-boundary mode must get it, the others are printed.
void TestUShape()
{
  const int n[3] = { 5, 1, 4 };
  const double origin[3] = { 0, 0, 0 };
  const OwnedMesh m = uvrtest::MakeKuhnBlock(n, origin, 1.0, 1,
    [](std::int64_t i, std::int64_t, std::int64_t k) { return k == 0 || i == 0 || i == 4; });
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  CHECK(adj.GetNumberOfTets() == 6 * 11);
  const double lo[3] = { 0, 0, 1 }, hi[3] = { 5, 1, 4 };
  std::mt19937 rng(99);
  const BlockCase views[] = { { "U, perspective", { -6, 0.45, 2.6 }, false },
    { "U, parallel", { 1, 0.02, -0.05 }, true } };
  uvr::MPVOSort sort;
  for (uvr::MPVOSort::Mode mode : kModes)
  {
    sort.SetMode(mode);
    std::int64_t pairs = 0;
    for (const BlockCase& c : views)
      pairs += CheckView(m, adj, sort, c, lo, hi, 60, mode == uvr::MPVOSort::MPVONCDeferBoundary, rng);
    CHECK(pairs > 100);
  }
}

// The same tet listed twice: each face is shared by the two copies, and from any eye outside
// some faces are seen from outside and some from inside, so A before B and B before A.
void TestDuplicateTetCycle()
{
  OwnedMesh m = TwoTets();
  m.AddTet(3, 0, 1, 2);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  // tets 0 and 2 share 3 faces with each other; (0,1,2) is used 3 times (non-manifold).
  CHECK(adj.GetNumberOfInteriorFaces() == 3);
  CHECK(adj.GetNumberOfNonManifoldFaces() == 1);
  uvr::MPVOSort sort;
  std::vector<std::int64_t> order;
  // Seen from (5, 5, 0.5) the slanted face is front-facing, the faces x = 0 and y = 0 are not.
  const double eye[3] = { 5, 5, 0.5 };
  sort.Sort(m.View(), adj, eye, false, order);
  CHECK(uvrtest::IsPermutation(order, 3));
  CHECK(sort.GetNumberOfCycleBreaks() == 1);
  CHECK(uvr::CountOrderViolations(m.View(), adj, eye, false, order) >= 1); // no order exists
  // From straight above every face is front-facing: no cycle.
  const double above[3] = { 0.3, 0.3, 4 };
  sort.Sort(m.View(), adj, above, false, order);
  CHECK(uvrtest::IsPermutation(order, 3));
  CHECK(sort.GetNumberOfCycleBreaks() == 0);
}

// Three tets around the edge (0,1): build the real adjacency, then impose the cyclic
// relations A -> B -> C -> A through OrderCells.
void TestSyntheticCycle()
{
  OwnedMesh m;
  m.AddPoint(0, 0, -1);
  m.AddPoint(0, 0, 1);
  for (int i = 0; i < 3; ++i)
    m.AddPoint(std::cos(2.0944 * i), std::sin(2.0944 * i), 0);
  m.AddTet(0, 1, 2, 3);
  m.AddTet(0, 1, 3, 4);
  m.AddTet(0, 1, 4, 2);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  CHECK(adj.GetNumberOfInteriorFaces() == 3);
  if (adj.GetNumberOfInteriorFaces() != 3)
    return;
  // Face i joins cells (a, b); want tet k before tet (k+1)%3.
  std::vector<std::uint8_t> faceOrder(3);
  for (int i = 0; i < 3; ++i)
  {
    const std::int64_t a = adj.InteriorFaceCells()[2 * i], b = adj.InteriorFaceCells()[2 * i + 1];
    faceOrder[i] = (a + 1) % 3 == b ? uvr::MPVOSort::AFirst : uvr::MPVOSort::BFirst;
  }
  const double eye[3] = { 5, 1, 0.5 };
  for (uvr::MPVOSort::Mode mode : kModes)
  {
    uvr::MPVOSort sort;
    sort.SetMode(mode);
    std::vector<std::int64_t> order;
    sort.OrderCells(m.View(), adj, faceOrder.data(), eye, false, order);
    CHECK(uvrtest::IsPermutation(order, 3));
    CHECK(sort.GetNumberOfCycleBreaks() == 1);
    // The break takes the cell with the farthest centroid (tet 1, on the side away from the
    // eye), then the cycle unrolls from it: 1, 2, 0.
    CHECK(order == (std::vector<std::int64_t>{ 1, 2, 0 }));
  }
  // Without the cycle the same fan needs no break.
  uvr::MPVOSort sort;
  std::vector<std::int64_t> order;
  sort.Sort(m.View(), adj, eye, false, order);
  CHECK(sort.GetNumberOfCycleBreaks() == 0);
  CHECK(uvr::CountOrderViolations(m.View(), adj, eye, false, order) == 0);
}

// The kernel is serial; callers with threads split ComputeFaceOrder over face ranges. Uneven
// ranges in any order must give the face relations, and so the order, of one Sort.
void TestRangesSameOrder()
{
  const int n[3] = { 24, 24, 24 }; // 82944 tets
  const double origin[3] = { 0, 0, 0 };
  const OwnedMesh m = uvrtest::MakeKuhnBlock(n, origin, 1.0, -1);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  const std::int64_t nf = adj.GetNumberOfInteriorFaces();
  const double eye[3] = { -9, 31, 40 }, dir[3] = { 0.3, -0.8, 0.5 };
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    const double* v = parallel ? dir : eye;
    for (uvr::MPVOSort::Mode mode : kModes)
    {
      uvr::MPVOSort whole, split;
      whole.SetMode(mode);
      split.SetMode(mode);
      std::vector<std::int64_t> a, b;
      whole.Sort(m.View(), adj, v, parallel != 0, a);
      std::vector<std::uint8_t> one(nf), ranges(nf, 255);
      uvr::MPVOSort::ComputeFaceOrder(adj, v, parallel != 0, 0, nf, one.data());
      // the last range first, then the rest, with a few empty and one-face ranges
      const std::int64_t cuts[] = { 0, 0, 1, 1000, 1001, nf / 3, nf / 3, nf - 7, nf };
      const int ncuts = static_cast<int>(sizeof(cuts) / sizeof(cuts[0]));
      for (int i = ncuts - 2; i >= 0; --i)
        uvr::MPVOSort::ComputeFaceOrder(adj, v, parallel != 0, cuts[i], cuts[i + 1], ranges.data());
      CHECK(one == ranges);
      split.OrderCells(m.View(), adj, ranges.data(), v, parallel != 0, b);
      CHECK(a == b);
      CHECK(uvrtest::IsPermutation(b, adj.GetNumberOfTets()));
      CHECK(uvr::CountOrderViolations(m.View(), adj, v, parallel != 0, b) == 0);
      CHECK(split.GetNumberOfCycleBreaks() == whole.GetNumberOfCycleBreaks());
    }
  }
}

// Degenerate tets inside a block: no crash, no endless loop, every cell once.
void TestDegenerate()
{
  const int n[3] = { 2, 2, 2 };
  const double origin[3] = { 0, 0, 0 };
  OwnedMesh m = uvrtest::MakeKuhnBlock(n, origin, 1.0, 1);
  m.AddTet(0, 1, 1, 2);   // repeated id
  m.AddTet(0, 1, 2, 500); // out of range
  m.AddTet(0, 1, 4, 3);   // flat on z = 0, glued to the block's bottom by two faces
  m.AddTet(4, 4, 4, 4);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  CHECK(adj.GetNumberOfDegenerateTets() == 4);
  const std::int64_t nt = static_cast<std::int64_t>(m.Tets.size() / 4);
  for (uvr::MPVOSort::Mode mode : kModes)
  {
    uvr::MPVOSort sort;
    sort.SetMode(mode);
    std::vector<std::int64_t> order;
    const double eye[3] = { -3, 0.4, 0.3 }, dir[3] = { 1, 1, 1 };
    sort.Sort(m.View(), adj, eye, false, order);
    CHECK(uvrtest::IsPermutation(order, nt));
    sort.Sort(m.View(), adj, dir, true, order);
    CHECK(uvrtest::IsPermutation(order, nt));
    // Eye on a vertex of the mesh: every face through it is edge-on.
    const double onVertex[3] = { 1, 1, 1 };
    sort.Sort(m.View(), adj, onVertex, false, order);
    CHECK(uvrtest::IsPermutation(order, nt));
  }
  // A mismatched adjacency is refused, not read out of bounds.
  uvr::FaceAdjacency other;
  other.Build(TwoTets().View());
  bool threw = false;
  try
  {
    uvr::MPVOSort sort;
    std::vector<std::int64_t> order;
    const double eye[3] = { 0, 0, 5 };
    sort.Sort(m.View(), other, eye, false, order);
  }
  catch (const std::invalid_argument&)
  {
    threw = true;
  }
  CHECK(threw);
  // An empty mesh gives an empty order.
  OwnedMesh empty;
  uvr::FaceAdjacency none;
  none.Build(empty.View());
  uvr::MPVOSort sort;
  std::vector<std::int64_t> order{ 7 };
  const double eye[3] = { 0, 0, 5 };
  sort.Sort(empty.View(), none, eye, false, order);
  CHECK(order.empty());
}

void Bench()
{
  const int n[3] = { 56, 56, 56 };
  const double origin[3] = { 0, 0, 0 };
  const OwnedMesh m = uvrtest::MakeKuhnBlock(n, origin, 1.0, 1);
  uvr::FaceAdjacency adj;
  auto t0 = std::chrono::steady_clock::now();
  adj.Build(m.View());
  auto t1 = std::chrono::steady_clock::now();
  std::printf("Build %lld tets: %.1f ms\n", static_cast<long long>(adj.GetNumberOfTets()),
    1e3 * std::chrono::duration<double>(t1 - t0).count());
  for (uvr::MPVOSort::Mode mode : kModes)
  {
    uvr::MPVOSort sort;
    sort.SetMode(mode);
    std::vector<std::int64_t> order;
    const double views[4][3] = { { -40, 100, 130 }, { 28.3, 27.9, 29.1 }, { 0.3, -0.5, 0.8 },
      { 1, 0, 0 } };
    for (int v = 0; v < 4; ++v)
    {
      const bool parallel = v >= 2;
      double best = 1e30;
      for (int rep = 0; rep < 5; ++rep)
      {
        t0 = std::chrono::steady_clock::now();
        sort.Sort(m.View(), adj, views[v], parallel, order);
        t1 = std::chrono::steady_clock::now();
        best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
      }
      std::printf("%s, view %d (%s): %.2f ms, %lld cycle breaks, %lld face violations\n",
        kModeNames[mode], v, parallel ? "parallel" : "perspective", 1e3 * best,
        static_cast<long long>(sort.GetNumberOfCycleBreaks()),
        static_cast<long long>(uvr::CountOrderViolations(m.View(), adj, views[v], parallel, order)));
    }
  }
}
}

int main()
{
  TestTwoTets();
  TestKuhnBlock(1, 0.0);
  TestKuhnBlock(-1, 0.0);
  TestKuhnBlock(1, 1e6); // far from the origin: the tolerances scale with the coordinates
  TestTwoBlocks();
  TestUShape();
  TestDuplicateTetCycle();
  TestSyntheticCycle();
  TestDegenerate();
  TestRangesSameOrder();
  const char* bench = std::getenv("UVR_BENCH");
  if (bench && bench[0] == '1')
    Bench();
  if (Failures)
  {
    std::fprintf(stderr, "TestMPVOSort: %d check(s) failed\n", Failures);
    return 1;
  }
  std::printf("TestMPVOSort: all checks passed\n");
  return 0;
}
