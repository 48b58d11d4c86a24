// Unit test of uvr::MPVOSort: face-relation checks and an independent ray check on small meshes.
// UVR_BENCH=1 also prints the per-frame sort time for a 1.05M-tet block.
#include "uvrFaceAdjacency.h"
#include "uvrImageSpaceOrder.h"
#include "uvrMPVOSort.h"
#include "uvrSampleView.h"
#include "uvrTestTetMeshes.h"
#include "uvrUnitTest.h"
#include "uvrVisibilityOrderCheck.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>

namespace
{
using uvrtest::OwnedMesh;
using uvrtest::TwoTets;

const uvr::MPVOSort::Mode kModes[] = { uvr::MPVOSort::MPVO, uvr::MPVOSort::MPVONC,
  uvr::MPVOSort::MPVONCDeferBoundary };
const char* const kModeNames[] = { "MPVO", "MPVONC", "MPVONCDeferBoundary" };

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
    UVR_CHECK(order == (std::vector<std::int64_t>{ 1, 0 })); // eye above: tet 1 is farther
    UVR_CHECK(sort.GetNumberOfOrderedFaces() == 1 && sort.GetNumberOfCycleBreaks() == 0);
    sort.Sort(m.View(), adj, below, false, order);
    UVR_CHECK(order == (std::vector<std::int64_t>{ 0, 1 }));
    // Parallel: looking down (direction -z) the eye is above.
    const double down[3] = { 0.3, 0, -2 }, up[3] = { 0, 0.1, 1 };
    sort.Sort(m.View(), adj, down, true, order);
    UVR_CHECK(order == (std::vector<std::int64_t>{ 1, 0 }));
    sort.Sort(m.View(), adj, up, true, order);
    UVR_CHECK(order == (std::vector<std::int64_t>{ 0, 1 }));
    // Eye in the plane of the shared face, or looking along it: edge-on, no relation.
    const double inPlane[3] = { 3, 4, 0 }, along[3] = { 1, 1, 0 };
    sort.Sort(m.View(), adj, inPlane, false, order);
    UVR_CHECK(sort.GetNumberOfOrderedFaces() == 0 && sort.GetNumberOfEdgeOnFaces() == 1);
    UVR_CHECK(uvrtest::IsPermutation(order, 2));
    sort.Sort(m.View(), adj, along, true, order);
    UVR_CHECK(sort.GetNumberOfOrderedFaces() == 0);
    // ...but just off the plane by more than the tolerance it decides again.
    const double nearPlane[3] = { 3, 4, 1e-9 };
    sort.Sort(m.View(), adj, nearPlane, false, order);
    UVR_CHECK(order == (std::vector<std::int64_t>{ 1, 0 }));
  }
  // The violation counter sees a wrong order.
  const double above[3] = { 0.1, 0.2, 5 };
  UVR_CHECK(uvr::CountOrderViolations(m.View(), adj, above, false, { 0, 1 }) == 1);
  UVR_CHECK(uvr::CountOrderViolations(m.View(), adj, above, false, { 1, 0 }) == 0);
  UVR_CHECK(uvr::CountOrderViolations(m.View(), adj, above, false, { 1 }) == 1);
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
  UVR_CHECK(perm);
  if (!perm)
    return 0;
  const std::int64_t violations = uvr::CountOrderViolations(m.View(), adj, c.V, c.Parallel, order);
  const std::int64_t rayFailures =
    uvrtest::RayOrderCheck(m, order, c.V, c.Parallel, lo, hi, rays, rng, pairs);
  if (expectExact)
  {
    char what[200];
    std::snprintf(what, sizeof(what),
      "view %s (%g %g %g): %lld face violations, %lld ray failures, %lld cycle breaks", c.Name,
      c.V[0], c.V[1], c.V[2], static_cast<long long>(violations),
      static_cast<long long>(rayFailures), static_cast<long long>(sort.GetNumberOfCycleBreaks()));
    uvrtest::Check(violations == 0 && rayFailures == 0 && sort.GetNumberOfCycleBreaks() == 0, what);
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
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 270);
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
          cases.push_back(
            { "perspective", { mid[0] - 4.0 * dx, mid[1] - 4.0 * dy, mid[2] - 4.0 * dz }, false });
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
  UVR_CHECK(pairs > 10000); // the ray check saw plenty of consecutive tets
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
  UVR_CHECK(sort.GetMode() == uvr::MPVOSort::MPVONC);
  std::int64_t pairs = 0;
  for (const BlockCase& c : views)
    pairs += CheckView(m, adj, sort, c, lo, hi, 60, true, rng);
  UVR_CHECK(pairs > 100);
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
  UVR_CHECK(adj.GetNumberOfTets() == 6 * 11);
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
      pairs +=
        CheckView(m, adj, sort, c, lo, hi, 60, mode == uvr::MPVOSort::MPVONCDeferBoundary, rng);
    UVR_CHECK(pairs > 100);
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
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 3);
  UVR_CHECK(adj.GetNumberOfNonManifoldFaces() == 1);
  uvr::MPVOSort sort;
  std::vector<std::int64_t> order;
  // Seen from (5, 5, 0.5) the slanted face is front-facing, the faces x = 0 and y = 0 are not.
  const double eye[3] = { 5, 5, 0.5 };
  sort.Sort(m.View(), adj, eye, false, order);
  UVR_CHECK(uvrtest::IsPermutation(order, 3));
  UVR_CHECK(sort.GetNumberOfCycleBreaks() == 1);
  UVR_CHECK(uvr::CountOrderViolations(m.View(), adj, eye, false, order) >= 1); // no order exists
  // From straight above every face is front-facing: no cycle.
  const double above[3] = { 0.3, 0.3, 4 };
  sort.Sort(m.View(), adj, above, false, order);
  UVR_CHECK(uvrtest::IsPermutation(order, 3));
  UVR_CHECK(sort.GetNumberOfCycleBreaks() == 0);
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
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 3);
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
    UVR_CHECK(uvrtest::IsPermutation(order, 3));
    UVR_CHECK(sort.GetNumberOfCycleBreaks() == 1);
    // The break takes the cell with the farthest centroid (tet 1, on the side away from the
    // eye), then the cycle unrolls from it: 1, 2, 0.
    UVR_CHECK(order == (std::vector<std::int64_t>{ 1, 2, 0 }));
  }
  // Without the cycle the same fan needs no break.
  uvr::MPVOSort sort;
  std::vector<std::int64_t> order;
  sort.Sort(m.View(), adj, eye, false, order);
  UVR_CHECK(sort.GetNumberOfCycleBreaks() == 0);
  UVR_CHECK(uvr::CountOrderViolations(m.View(), adj, eye, false, order) == 0);
}

// Callers with threads split ComputeFaceOrder over face ranges, ComputeCellStatesForView over tet
// ranges. Uneven ranges in any order must give the face relations, and so the order, of one Sort.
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
      UVR_CHECK(one == ranges);
      split.OrderCells(m.View(), adj, ranges.data(), v, parallel != 0, b);
      // The cell states from the view over the same ranges: a range decides again the faces
      // whose cell A lies in another, so the states and the edge-on count must not change.
      const std::int64_t nt = adj.GetNumberOfTets();
      uvr::MPVOSort wholeStates, splitStates;
      uvr::MPVOSort::CellState* x = wholeStates.CellStates(nt);
      uvr::MPVOSort::CellState* y = splitStates.CellStates(nt);
      const std::int64_t edgeOn = uvr::MPVOSort::ComputeCellStatesForView(
        adj, v, parallel != 0, 0, nt, wholeStates.FaceOrderScratch(adj), x);
      const std::int64_t tetCuts[] = { 0, 0, 1, 999, 1000, nt / 3, nt / 3, nt - 5, nt };
      std::int64_t splitEdgeOn = 0;
      for (int i = ncuts - 2; i >= 0; --i)
        splitEdgeOn += uvr::MPVOSort::ComputeCellStatesForView(
          adj, v, parallel != 0, tetCuts[i], tetCuts[i + 1], splitStates.FaceOrderScratch(adj), y);
      UVR_CHECK(edgeOn == splitEdgeOn && edgeOn == whole.GetNumberOfEdgeOnFaces());
      bool sameStates = true;
      for (std::int64_t t = 0; t < nt; ++t)
        sameStates = sameStates && x[t].Info == y[t].Info && x[t].Waits == y[t].Waits &&
          x[t].InDegree.load() == y[t].InDegree.load() &&
          x[t].OutDegree.load() == y[t].OutDegree.load();
      UVR_CHECK(sameStates);
      uvr::MPVOSort::ComputeCellStates(adj, one.data(), 0, nt, y);
      for (std::int64_t t = 0; t < nt; ++t)
        sameStates = sameStates && x[t].Info == y[t].Info && x[t].Waits == y[t].Waits;
      UVR_CHECK(sameStates);
      UVR_CHECK(a == b);
      UVR_CHECK(uvrtest::IsPermutation(b, adj.GetNumberOfTets()));
      UVR_CHECK(uvr::CountOrderViolations(m.View(), adj, v, parallel != 0, b) == 0);
      UVR_CHECK(split.GetNumberOfCycleBreaks() == whole.GetNumberOfCycleBreaks());
    }
  }
}

// The sort runs from both ends in rounds (two threads in vtkMPVOVisibilitySort). Within a
// round the ends may run in any order, or at once: the order must come out the same, be a
// visibility order of every cell once, and use both ends.
void TestBothEnds()
{
  const int n[3] = { 30, 20, 20 }; // 72000 tets: rounds of at least 4096 cells
  const double origin[3] = { 0, 0, 0 };
  const OwnedMesh m = uvrtest::MakeKuhnBlock(n, origin, 1.0, 1);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  const std::int64_t nt = adj.GetNumberOfTets(), nf = adj.GetNumberOfInteriorFaces();
  const double views[4][3] = { { -9, 53, 70 }, { 15.5, 10.5, 10 }, { 0.3, -0.8, 0.5 },
    { 0, 0, 1 } };
  std::vector<std::uint8_t> faceOrder(nf);
  for (uvr::MPVOSort::Mode mode : kModes)
    for (int v = 0; v < 4; ++v)
    {
      const bool parallel = v >= 2;
      uvr::MPVOSort::ComputeFaceOrder(adj, views[v], parallel, 0, nf, faceOrder.data());
      std::vector<std::int64_t> orders[3];
      for (int interleave = 0; interleave < 3; ++interleave)
      {
        uvr::MPVOSort sort;
        sort.SetMode(mode);
        UVR_CHECK(sort.SortsFromBothEnds(0) && !sort.SortsFromBothEnds(1));
        uvr::MPVOSort::CellState* cells = sort.CellStates(nt);
        uvr::MPVOSort::ComputeCellStates(adj, faceOrder.data(), 0, nt, cells);
        std::vector<std::int64_t>& order = orders[interleave];
        // back first, front first, or alternating by round
        int round = 0;
        sort.OrderFromBothEnds(m.View(), adj, cells, views[v], parallel, order,
          [&](auto&& releaseEnd)
          {
            const bool frontFirst = interleave == 1 || (interleave == 2 && round % 2);
            releaseEnd(frontFirst ? uvr::MPVOSort::Front : uvr::MPVOSort::Back);
            releaseEnd(frontFirst ? uvr::MPVOSort::Back : uvr::MPVOSort::Front);
            ++round;
          });
        UVR_CHECK(sort.GetNumberOfRounds() > 2);
        UVR_CHECK(sort.GetEndCount(uvr::MPVOSort::Back) > nt / 4 &&
          sort.GetEndCount(uvr::MPVOSort::Front) > nt / 4);
        UVR_CHECK(uvrtest::IsPermutation(order, nt));
        UVR_CHECK(uvr::CountOrderViolations(m.View(), adj, views[v], parallel, order) == 0);
        UVR_CHECK(sort.GetNumberOfCycleBreaks() == 0);
      }
      UVR_CHECK(orders[0] == orders[1] && orders[0] == orders[2]);
      uvr::MPVOSort whole;
      whole.SetMode(mode);
      std::vector<std::int64_t> again;
      whole.OrderCells(m.View(), adj, faceOrder.data(), views[v], parallel, again);
      UVR_CHECK(orders[0] == again);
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
  UVR_CHECK(adj.GetNumberOfDegenerateTets() == 4);
  const std::int64_t nt = static_cast<std::int64_t>(m.Tets.size() / 4);
  for (uvr::MPVOSort::Mode mode : kModes)
  {
    uvr::MPVOSort sort;
    sort.SetMode(mode);
    std::vector<std::int64_t> order;
    const double eye[3] = { -3, 0.4, 0.3 }, dir[3] = { 1, 1, 1 };
    sort.Sort(m.View(), adj, eye, false, order);
    UVR_CHECK(uvrtest::IsPermutation(order, nt));
    sort.Sort(m.View(), adj, dir, true, order);
    UVR_CHECK(uvrtest::IsPermutation(order, nt));
    // Eye on a vertex of the mesh: every face through it is edge-on.
    const double onVertex[3] = { 1, 1, 1 };
    sort.Sort(m.View(), adj, onVertex, false, order);
    UVR_CHECK(uvrtest::IsPermutation(order, nt));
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
  UVR_CHECK(threw);
  // An empty mesh gives an empty order.
  OwnedMesh empty;
  uvr::FaceAdjacency none;
  none.Build(empty.View());
  uvr::MPVOSort sort;
  std::vector<std::int64_t> order{ 7 };
  const double eye[3] = { 0, 0, 5 };
  sort.Sort(empty.View(), none, eye, false, order);
  UVR_CHECK(order.empty());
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
        static_cast<long long>(
          uvr::CountOrderViolations(m.View(), adj, views[v], parallel, order)));
    }
  }
}
}

// A look-at view: perspective with half-angle tan `t`, or parallel with half-height `t`, on
// a w x h grid (square pixels: the x extent scales with w / h).
uvr::SampleView LookAt(const double eye[3], const double target[3], const double up[3], double t,
  bool parallel, int w, int h)
{
  auto normalize = [](double v[3])
  {
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; ++k)
      v[k] /= l;
  };
  auto dot = [](const double a[3], const double b[3])
  { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  double f[3], r[3], u[3];
  for (int k = 0; k < 3; ++k)
    f[k] = target[k] - eye[k];
  normalize(f);
  r[0] = f[1] * up[2] - f[2] * up[1];
  r[1] = f[2] * up[0] - f[0] * up[2];
  r[2] = f[0] * up[1] - f[1] * up[0];
  normalize(r);
  u[0] = r[1] * f[2] - r[2] * f[1];
  u[1] = r[2] * f[0] - r[0] * f[2];
  u[2] = r[0] * f[1] - r[1] * f[0];
  uvr::SampleView v;
  v.Width = w;
  v.Height = h;
  v.Parallel = parallel;
  const double tx = t * w / h;
  double* m = v.ModelToNDC;
  for (int k = 0; k < 3; ++k)
  {
    m[k] = r[k] / tx;
    m[4 + k] = u[k] / t;
    m[8 + k] = parallel ? f[k] : 0.0;
    m[12 + k] = parallel ? 0.0 : f[k];
    v.ViewPoint[k] = parallel ? f[k] : eye[k];
  }
  m[3] = -dot(r, eye) / tx;
  m[7] = -dot(u, eye) / t;
  m[11] = parallel ? -dot(f, eye) : 1.0;
  m[15] = parallel ? 1.0 : -dot(f, eye);
  return v;
}

// Two separate tets, looking along +z. Tet 0 is a long sliver whose base (z = 2) covers the
// axis; its far vertex (50, 0, 100) pulls its boundary faces' depths far back, although along
// the axis it spans only z in [2, 3.92] (by hand: apex weight <= 1/51). Tet 1 spans z in [5, 6]
// on the axis: it is behind tet 0, so the only right order is {1, 0}. MPVO pops the lower id,
// MPVONC the larger boundary depth: both give {0, 1}. The exact mode sees the exit of tet 0
// and the entry into tet 1 on the sample rays.
void TestExactTwoSeparateTets()
{
  OwnedMesh m;
  m.AddPoint(-1, -1, 2);
  m.AddPoint(1, -1, 2);
  m.AddPoint(0, 1.5, 2);
  m.AddPoint(50, 0, 100);
  m.AddTet(0, 1, 2, 3);
  m.AddPoint(-1, -1, 5);
  m.AddPoint(1, -1, 5);
  m.AddPoint(0, 1, 5);
  m.AddPoint(0, 0, 6);
  m.AddTet(4, 5, 6, 7);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  const double up[3] = { 0, 1, 0 };
  const double eyes[2][3] = { { 0, 0, -10 }, { 0.1, -0.2, -10 } };
  const double target[3] = { 0, 0, 5 };
  for (int parallel = 0; parallel < 2; ++parallel)
  {
    // 16 x 16 pixels over a 4-unit wide view (parallel) or a 0.15 half-angle (perspective).
    const uvr::SampleView view =
      LookAt(eyes[parallel], target, up, parallel ? 2.0 : 0.15, parallel != 0, 16, 16);
    const std::vector<uvr::Ray> rays = uvr::SampleRays(view, 16, 16);
    for (uvr::MPVOSort::Mode mode : kModes)
    {
      uvr::MPVOSort sort;
      sort.SetMode(mode);
      std::vector<std::int64_t> order;
      sort.Sort(m.View(), adj, view, order);
      UVR_CHECK(order == (std::vector<std::int64_t>{ 0, 1 })); // wrong, as worked out above
      const uvr::RayOrderCheckResult r = uvr::CheckRayOrder(m.View(), rays, order);
      UVR_CHECK(r.Pairs >= 4 && r.Violations == r.Pairs); // every ray through both sees it
      if (r.Pairs < 4 || r.Violations != r.Pairs)
        std::fprintf(stderr, "  two tets: %lld pairs, %lld violations\n",
          static_cast<long long>(r.Pairs), static_cast<long long>(r.Violations));
    }
    uvr::MPVOSort exact;
    exact.SetMode(uvr::MPVOSort::ImageSpaceExact);
    std::vector<std::int64_t> order;
    exact.Sort(m.View(), adj, view, order);
    UVR_CHECK(order == (std::vector<std::int64_t>{ 1, 0 }));
    UVR_CHECK(exact.GetNumberOfExtraRelations() == 1 && exact.GetNumberOfCycleBreaks() == 0);
    const uvr::RayOrderCheckResult r = uvr::CheckRayOrder(m.View(), rays, order);
    UVR_CHECK(r.Pairs >= 4 && r.Violations == 0);
    // The kernel's relation: tet 1 before tet 0, once however many pixels saw it.
    uvr::BoundaryFaceRaster raster;
    std::vector<uvr::CellRelation> relations;
    raster.ComputeRelations(m.View(), adj, view, relations);
    UVR_CHECK(raster.GetNumberOfBoundaryFaces() == 8);
    UVR_CHECK(relations.size() == 1 && relations[0].First == 1 && relations[0].Later == 0);
    // Rows in any split give the same relations.
    std::vector<uvr::CellRelation> split;
    uvr::BoundaryFaceRaster::Scratch scratch;
    for (int y = view.Height; y > 0; y -= 3)
      raster.Rasterize(std::max(0, y - 3), y, scratch, split);
    uvr::BoundaryFaceRaster::SortUnique(split);
    UVR_CHECK(split == relations);
  }
  // The view-point-only Sort refuses the exact mode instead of silently not being exact.
  uvr::MPVOSort exact;
  exact.SetMode(uvr::MPVOSort::ImageSpaceExact);
  bool threw = false;
  try
  {
    std::vector<std::int64_t> order;
    const double eye[3] = { 0, 0, -10 };
    exact.Sort(m.View(), adj, eye, false, order);
  }
  catch (const std::invalid_argument&)
  {
    threw = true;
  }
  UVR_CHECK(threw);
}

// The pixel rays by hand: pixel centres, perspective rays from the eye, parallel whole lines.
// Eye on +z looking at the origin, up +y: right is +x.
void TestPixelRays()
{
  const double eye[3] = { 0, 0, 10 }, target[3] = { 0, 0, 0 }, up[3] = { 0, 1, 0 };
  const uvr::SampleView persp = LookAt(eye, target, up, 0.5, false, 4, 2);
  const uvr::PixelRays rays(persp);
  uvr::Ray ray;
  rays.At(2.0, 1.0, ray); // the centre of the grid: straight at the target
  UVR_CHECK(std::fabs(ray.Direction[2] + 1) < 1e-12 && std::fabs(ray.Origin[2] - 10) < 1e-12 &&
    ray.TMin == 0);
  // Pixel (3, 1)'s centre is at NDC (0.75, 0.5): x = 0.75 * 0.5 * 2 (aspect), y = 0.5 * 0.5
  // per unit depth.
  rays.At(3.5, 1.5, ray);
  UVR_CHECK(std::fabs(-ray.Direction[0] / ray.Direction[2] - 0.75) < 1e-12);
  UVR_CHECK(std::fabs(-ray.Direction[1] / ray.Direction[2] - 0.25) < 1e-12);
  double x, y;
  const double p[3] = { 7.5, 2.5, 0 }; // depth 10
  UVR_CHECK(rays.Project(p, x, y) && std::fabs(x - 3.5) < 1e-12 && std::fabs(y - 1.5) < 1e-12);
  const double behind[3] = { 0, 0, 11 };
  UVR_CHECK(!rays.Project(behind, x, y));
  const uvr::SampleView par = LookAt(eye, target, up, 3.0, true, 4, 4);
  uvr::PixelRays(par).At(0.5, 0.5, ray); // NDC (-0.75, -0.75) of a 6 x 6 view
  UVR_CHECK(std::fabs(ray.Origin[0] + 2.25) < 1e-12 && std::fabs(ray.Origin[1] + 2.25) < 1e-12);
  UVR_CHECK(std::fabs(ray.Direction[2] + 1) < 1e-12 && std::isinf(ray.TMin) && ray.TMin < 0);
}

// The ray check on the 3x3x3 block: MPVO orders pass, the reverse of each fails at every pair,
// and the counts are those of the hand-countable axis-aligned case.
void TestRayCheckBlock()
{
  const int n[3] = { 3, 3, 3 };
  const double origin[3] = { 0, 0, 0 };
  const OwnedMesh m = uvrtest::MakeKuhnBlock(n, origin, 1.0, 1);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  const double up[3] = { 0, 0, 1 }, target[3] = { 1.5, 1.5, 1.5 };
  const double eyes[3][3] = { { -6, 1.2, 0.7 }, { 7, -5, 6 }, { 1.6, 1.4, -9 } };
  for (int parallel = 0; parallel < 2; ++parallel)
    for (const auto& eye : eyes)
    {
      const uvr::SampleView view =
        LookAt(eye, target, up, parallel ? 2.6 : 0.3, parallel != 0, 40, 30);
      const std::vector<uvr::Ray> rays = uvr::SampleRays(view, 20, 15);
      for (uvr::MPVOSort::Mode mode :
        { uvr::MPVOSort::MPVO, uvr::MPVOSort::MPVONC, uvr::MPVOSort::ImageSpaceExact })
      {
        uvr::MPVOSort sort;
        sort.SetMode(mode);
        std::vector<std::int64_t> order;
        sort.Sort(m.View(), adj, view, order);
        UVR_CHECK(sort.GetNumberOfExtraRelations() == 0); // convex: never leaves and re-enters
        const uvr::RayOrderCheckResult r = uvr::CheckRayOrder(m.View(), rays, order);
        UVR_CHECK(r.Rays == 300 && r.Pairs > 300 && r.Violations == 0);
        std::vector<std::int64_t> reversed(order.rbegin(), order.rend());
        const uvr::RayOrderCheckResult w = uvr::CheckRayOrder(m.View(), rays, reversed);
        UVR_CHECK(w.Pairs == r.Pairs && w.Violations == w.Pairs);
      }
    }
  // One ray along x through the middle of a row of cubes (y = 1.3, z = 0.6; off every
  // diagonal plane of the Kuhn split, which are x = y, y = z, x = z and so on): it crosses 3
  // cubes; within a cube at (y, z) = (0.3, 0.6) from its corner, x < y < z, the ray meets the
  // tets with x < y < z, y < x < z, y < z < x: 3 per cube, 9 in all, 8 consecutive pairs.
  uvr::Ray ray = { { -1, 1.3, 0.6 }, { 1, 0, 0 }, 0.0 };
  std::vector<std::int64_t> identity(m.Tets.size() / 4);
  for (std::size_t i = 0; i < identity.size(); ++i)
    identity[i] = static_cast<std::int64_t>(i);
  const uvr::RayOrderCheckResult one = uvr::CheckRayOrder(m.View(), { ray }, identity);
  UVR_CHECK(one.Hits == 9 && one.Pairs == 8);
  // The ray is in cubes (i, 1, 0), ids 6 (3 + i) + perm: in each, the tets of the orders
  // z > y > x, z > x > y, x > z > y, perms 5, 4, 1, so the hits are 23 22 19 29 28 25 35 34 31.
  // In the identity order ids falling along the ray are right, the 2 rises between cubes wrong.
  UVR_CHECK(one.Violations == 2);
  std::vector<std::int64_t> missing(identity);
  missing.erase(missing.begin() + 23); // a cell missing from the order spoils its pair too
  UVR_CHECK(uvr::CheckRayOrder(m.View(), { ray }, missing).Violations == 3);
}

// The U and the two blocks: the exact mode is exact at its sample rays in every view, where
// MPVO (and on the U also MPVONC) is not.
void TestExactNonConvex()
{
  const int nu[3] = { 5, 1, 4 }, nb[3] = { 2, 2, 2 };
  const double o0[3] = { 0, 0, 0 }, o2[3] = { 3.5, 0, 0 };
  const OwnedMesh u = uvrtest::MakeKuhnBlock(nu, o0, 1.0, 1,
    [](std::int64_t i, std::int64_t, std::int64_t k) { return k == 0 || i == 0 || i == 4; });
  OwnedMesh blocks = uvrtest::MakeKuhnBlock(nb, o2, 1.0, 1);
  blocks.Append(uvrtest::MakeKuhnBlock(nb, o0, 1.0, 1));
  struct Case
  {
    const OwnedMesh* Mesh;
    double Eye[3], Target[3];
  };
  const Case cases[] = { { &u, { -6, 0.45, 2.6 }, { 2.5, 0.5, 2.5 } },
    { &u, { -5, 4, 4.5 }, { 2.5, 0.5, 2 } }, { &u, { 9, -3, 3.1 }, { 2.5, 0.5, 2.5 } },
    { &blocks, { -6, 1.1, 0.9 }, { 2.75, 1, 1 } }, { &blocks, { 12, 1.1, 0.9 }, { 2.75, 1, 1 } },
    { &blocks, { -4, -3, 5 }, { 2.75, 1, 1 } } };
  const double up[3] = { 0, 0, 1 };
  std::int64_t wrongMPVO = 0, relations = 0;
  for (const Case& c : cases)
  {
    uvr::FaceAdjacency adj;
    adj.Build(c.Mesh->View());
    for (int parallel = 0; parallel < 2; ++parallel)
    {
      const uvr::SampleView view =
        LookAt(c.Eye, c.Target, up, parallel ? 3.5 : 0.45, parallel != 0, 64, 48);
      const std::vector<uvr::Ray> rays = uvr::SampleRays(view, 64, 48); // every sample ray
      for (uvr::MPVOSort::Mode mode : { uvr::MPVOSort::MPVO, uvr::MPVOSort::ImageSpaceExact })
      {
        uvr::MPVOSort sort;
        sort.SetMode(mode);
        std::vector<std::int64_t> order;
        sort.Sort(c.Mesh->View(), adj, view, order);
        UVR_CHECK(uvrtest::IsPermutation(order, adj.GetNumberOfTets()));
        UVR_CHECK(uvr::CountOrderViolations(
                    c.Mesh->View(), adj, view.ViewPoint, view.Parallel, order) == 0);
        const uvr::RayOrderCheckResult r = uvr::CheckRayOrder(c.Mesh->View(), rays, order);
        UVR_CHECK(r.Pairs > 100);
        if (mode == uvr::MPVOSort::ImageSpaceExact)
        {
          UVR_CHECK(r.Violations == 0 && sort.GetNumberOfCycleBreaks() == 0);
          relations += sort.GetNumberOfExtraRelations();
        }
        else
          wrongMPVO += r.Violations;
      }
    }
  }
  std::printf("  (informative) U and two blocks, 12 views: MPVO %lld ray pairs wrong, exact 0; "
              "%lld boundary relations\n",
    static_cast<long long>(wrongMPVO), static_cast<long long>(relations));
  UVR_CHECK(wrongMPVO > 0); // the cases do need the boundary relations
  UVR_CHECK(relations > 0);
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
  TestBothEnds();
  TestPixelRays();
  TestExactTwoSeparateTets();
  TestRayCheckBlock();
  TestExactNonConvex();
  const char* bench = std::getenv("UVR_BENCH");
  if (bench && bench[0] == '1')
    Bench();
  return uvrtest::Finish("TestMPVOSort");
}
