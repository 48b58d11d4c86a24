#include "uvrMPVOSort.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace uvr
{
namespace
{
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kToleranceFactor = 8.0;
constexpr unsigned kBoundaryBit = 16;
constexpr unsigned kExtraBit = 32;
constexpr std::int64_t kLookAhead = 16;

// Depth along the view: larger is farther. Squared distance for perspective keeps the order
// of distances without a square root.
struct DepthMeasure
{
  double V[3];
  bool Parallel;
  double operator()(const double p[3]) const
  {
    if (this->Parallel)
      return p[0] * this->V[0] + p[1] * this->V[1] + p[2] * this->V[2];
    const double dx = p[0] - this->V[0], dy = p[1] - this->V[1], dz = p[2] - this->V[2];
    return dx * dx + dy * dy + dz * dz;
  }
};

double CellDepth(const TetMeshView& mesh, const FaceAdjacency& adjacency, const DepthMeasure& depth,
  std::int64_t t)
{
  if (adjacency.TetStatuses()[t] == FaceAdjacency::TetInvalid)
    return std::numeric_limits<double>::infinity(); // its points cannot be read: draw it first
  double c[3] = { 0.0, 0.0, 0.0 };
  for (int i = 0; i < 4; ++i)
  {
    const double* p = mesh.Points + 3 * mesh.Tets[4 * t + i];
    for (int k = 0; k < 3; ++k)
      c[k] += 0.25 * p[k];
  }
  return depth(c);
}

// The farthest boundary face: a cell seen across empty space sits behind the gap by the
// depth of the face that borders the gap, not by its centroid.
double BoundaryDepth(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  const DepthMeasure& depth, std::int64_t t)
{
  if (adjacency.TetStatuses()[t] == FaceAdjacency::TetInvalid)
    return std::numeric_limits<double>::infinity();
  double best = -std::numeric_limits<double>::infinity();
  for (int f = 0; f < 4; ++f)
  {
    if (adjacency.Neighbor(t, f) >= 0)
      continue;
    double c[3] = { 0.0, 0.0, 0.0 };
    for (int i = 0; i < 3; ++i)
    {
      const double* p = mesh.Points + 3 * mesh.Tets[4 * t + kTetFaceVertices[f][i]];
      for (int k = 0; k < 3; ++k)
        c[k] += p[k] / 3.0;
    }
    best = std::max(best, depth(c));
  }
  return best;
}

inline void Prefetch(const void* p)
{
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

// Max-heap on depth; among equal depths the smaller cell id comes out first.
bool HeapLess(const std::pair<double, std::int64_t>& x, const std::pair<double, std::int64_t>& y)
{
  return x.first != y.first ? x.first < y.first : x.second > y.second;
}

std::int8_t Count(const std::atomic<std::int8_t>& c)
{
  return c.load(std::memory_order_relaxed);
}

void SetCount(std::atomic<std::int8_t>& c, int value)
{
  c.store(static_cast<std::int8_t>(value), std::memory_order_relaxed);
}

int BitCount4(unsigned bits)
{
  return static_cast<int>((bits & 1u) + ((bits >> 1) & 1u) + ((bits >> 2) & 1u) + ((bits >> 3) & 1u));
}

// One relation fewer to wait on: true when that was the last.
bool Release(std::atomic<std::int8_t>& inDegree)
{
  const int left = Count(inDegree) - 1;
  SetCount(inDegree, left);
  return left == 0;
}

void CheckAdjacency(const TetMeshView& mesh, const FaceAdjacency& adjacency)
{
  if (adjacency.GetNumberOfTets() != mesh.NumberOfTets)
    throw std::invalid_argument("uvr::MPVOSort: the face adjacency was built for another mesh");
}
}

void MPVOSort::ComputeFaceOrder(const FaceAdjacency& adjacency, const double viewPoint[3],
  bool parallel, std::int64_t begin, std::int64_t end, std::uint8_t* faceOrder)
{
  const double e[3] = { viewPoint[0], viewPoint[1], viewPoint[2] };
  const double eNorm = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  // Per frame, the tolerance of a face depends only on its error exponent: tabulate it.
  double a, d;
  if (parallel)
  {
    a = eNorm;
    d = eNorm;
  }
  else
  {
    const double* c = adjacency.GetBoundsCenter();
    const double dx = e[0] - c[0], dy = e[1] - c[1], dz = e[2] - c[2];
    a = eNorm + adjacency.GetMaxPointNorm();
    d = std::sqrt(dx * dx + dy * dy + dz * dz) + adjacency.GetBoundsRadius();
  }
  double tolerance[256];
  for (int k = 0; k < 256; ++k)
    tolerance[k] = kToleranceFactor * kEps * (a + std::ldexp(d, k));

  const FacePlane* planes = adjacency.InteriorFacePlanes().data();
  const std::uint8_t* exponents = adjacency.InteriorFaceErrorExponents().data();
  // The normal points from A into B. Perspective: s > 0 puts the eye on B's side, B nearer.
  // Parallel: the eye is at -infinity along e, so n.e < 0 puts it on B's side.
  const double flip = parallel ? -1.0 : 1.0;
  const double offsetScale = parallel ? 0.0 : 1.0;
  for (std::int64_t i = begin; i < end; ++i)
  {
    const FacePlane& p = planes[i];
    const double s = flip *
      (p.Normal[0] * e[0] + p.Normal[1] * e[1] + p.Normal[2] * e[2] - offsetScale * p.Offset);
    const double tol = tolerance[exponents[i]];
    faceOrder[i] = s > tol ? AFirst : (s < -tol ? BFirst : NoOrder);
  }
}

void MPVOSort::ComputeFaceOrders(const FaceAdjacency& adjacency, const double viewPoint[3], bool parallel)
{
  const std::int64_t nf = adjacency.GetNumberOfInteriorFaces();
  this->FaceOrders.resize(nf);
  MPVOSort::ComputeFaceOrder(adjacency, viewPoint, parallel, 0, nf, this->FaceOrders.data());
  this->NumberOfEdgeOnFaces = std::count(this->FaceOrders.begin(), this->FaceOrders.end(), NoOrder);
  this->NumberOfOrderedFaces = nf - this->NumberOfEdgeOnFaces;
}

void MPVOSort::Sort(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  const double viewPoint[3], bool parallel, std::vector<std::int64_t>& orderBackToFront)
{
  if (this->SortMode == ImageSpaceExact)
    throw std::invalid_argument("uvr::MPVOSort: mode ImageSpaceExact needs a SampleView");
  CheckAdjacency(mesh, adjacency);
  this->ComputeFaceOrders(adjacency, viewPoint, parallel);
  this->OrderCells(mesh, adjacency, this->FaceOrders.data(), viewPoint, parallel, orderBackToFront);
}

void MPVOSort::Sort(const TetMeshView& mesh, const FaceAdjacency& adjacency, const SampleView& view,
  std::vector<std::int64_t>& orderBackToFront)
{
  if (this->SortMode != ImageSpaceExact)
  {
    this->Sort(mesh, adjacency, view.ViewPoint, view.Parallel, orderBackToFront);
    return;
  }
  CheckAdjacency(mesh, adjacency);
  this->ComputeFaceOrders(adjacency, view.ViewPoint, view.Parallel);
  this->BoundaryRaster.ComputeRelations(mesh, adjacency, view, this->Relations);
  CellState* cells = this->CellStates(mesh.NumberOfTets);
  MPVOSort::ComputeCellStates(adjacency, this->FaceOrders.data(), 0, mesh.NumberOfTets, cells);
  this->OrderCellStates(mesh, adjacency, cells, this->Relations.data(),
    static_cast<std::int64_t>(this->Relations.size()), view.ViewPoint, view.Parallel, orderBackToFront);
}

void MPVOSort::ComputeCellStates(const FaceAdjacency& adjacency, const std::uint8_t* faceOrder,
  std::int64_t begin, std::int64_t end, CellState* cells)
{
  // A tet's face r = 2 * face + side: the tet goes first across it when the face's
  // FaceOrder is 1 + side (AFirst for A, BFirst for B), and waits on it when it is 2 - side.
  // kRelation[2 * FaceOrder + side] is bit 0: waits, bit 1: goes first; boundary faces use
  // entry 6: no relation.
  static constexpr std::uint8_t kRelation[8] = { 0, 0, 2, 1, 1, 2, 0, 0 };
  const std::int32_t* refs = adjacency.TetFaceToInteriorFace().data();
  for (std::int64_t t = begin; t < end; ++t)
  {
    const std::int32_t* r = refs + 4 * t;
    unsigned waits = 0, first = 0, boundary = 0;
    for (int f = 0; f < 4; ++f)
    {
      const bool isBoundary = r[f] < 0;
      const unsigned code = isBoundary ? 6u : ((faceOrder[r[f] >> 1] & 3u) << 1) | (r[f] & 1);
      waits |= (kRelation[code] & 1u) << f;
      first |= (kRelation[code] >> 1) << f;
      boundary |= isBoundary ? kBoundaryBit : 0u;
    }
    SetCount(cells[t].InDegree, BitCount4(waits));
    SetCount(cells[t].OutDegree, BitCount4(first));
    cells[t].Info = static_cast<std::uint8_t>(boundary | first);
    cells[t].Waits = static_cast<std::uint8_t>(waits);
  }
}

MPVOSort::CellState* MPVOSort::CellStates(std::int64_t count)
{
  if (count > this->CellCapacity)
  {
    this->Cells.reset(new CellState[static_cast<std::size_t>(count)]);
    this->CellCapacity = count;
  }
  return this->Cells.get();
}

void MPVOSort::OrderCells(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  const std::uint8_t* faceOrder, const double viewPoint[3], bool parallel,
  std::vector<std::int64_t>& orderBackToFront)
{
  CheckAdjacency(mesh, adjacency);
  CellState* cells = this->CellStates(mesh.NumberOfTets);
  MPVOSort::ComputeCellStates(adjacency, faceOrder, 0, mesh.NumberOfTets, cells);
  this->OrderCellStates(mesh, adjacency, cells, nullptr, 0, viewPoint, parallel, orderBackToFront);
}

void MPVOSort::OrderCellStates(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  CellState* cells, const CellRelation* extra, std::int64_t extraCount, const double viewPoint[3],
  bool parallel, std::vector<std::int64_t>& orderBackToFront)
{
  CheckAdjacency(mesh, adjacency);
  if (!this->SortsFromBothEnds(extraCount))
  {
    this->OrderFromBack(mesh, adjacency, cells, extra, extraCount, viewPoint, parallel, orderBackToFront);
    return;
  }
  this->PrepareEnds(mesh, adjacency);
  this->ReleaseFromEnd(adjacency, cells, Back);
  this->ReleaseFromEnd(adjacency, cells, Front);
  this->JoinEnds(mesh, adjacency, cells, viewPoint, parallel, orderBackToFront);
}

void MPVOSort::PrepareEnds(const TetMeshView& mesh, const FaceAdjacency& adjacency)
{
  CheckAdjacency(mesh, adjacency);
  for (std::vector<std::int32_t>& queue : this->EndQueues)
    queue.resize(static_cast<std::size_t>(mesh.NumberOfTets) + 1);
  this->EndCounts[Back] = this->EndCounts[Front] = 0;
}

void MPVOSort::ReleaseFromEnd(const FaceAdjacency& adjacency, CellState* cells, End end)
{
  const std::int64_t nt = adjacency.GetNumberOfTets();
  const std::int32_t* neighbors = adjacency.Neighbors32().data();
  const bool fromBack = end == Back;
  // This end counts down its own count over its own relations, and skips cells the other
  // end has released (its count is -1). A stale read of the other's count only lets both
  // take a cell, which JoinEnds resolves.
  auto own = [&](std::int64_t t) -> std::atomic<std::int8_t>& {
    return fromBack ? cells[t].InDegree : cells[t].OutDegree;
  };
  auto other = [&](std::int64_t t) -> const std::atomic<std::int8_t>& {
    return fromBack ? cells[t].OutDegree : cells[t].InDegree;
  };
  // Ready cells wait in a FIFO queue, not a stack, so the cells to come are known some way
  // ahead and their scattered data (the sort is bound by these reads) can be prefetched.
  // The queue is also the end's order: a cell is released (queued) at most once per end.
  std::int32_t* queue = this->EndQueues[end].data();
  std::int64_t head = 0, tail = 0;
  for (std::int64_t t = 0; t < nt; ++t)
    if (Count(own(t)) == 0 && Count(other(t)) >= 0)
    {
      SetCount(own(t), -1);
      queue[tail++] = static_cast<std::int32_t>(t);
    }
  while (head < tail)
  {
    // Two-stage prefetch along the queue: the neighbour ids of a cell far ahead, then the
    // states of the neighbours of a cell nearer ahead, whose ids have arrived by then.
    if (head + 4 * kLookAhead < tail)
      Prefetch(neighbors + 4 * queue[head + 4 * kLookAhead]);
    if (head + kLookAhead < tail)
    {
      const std::int32_t* n = neighbors + 4 * queue[head + kLookAhead];
      for (int f = 0; f < 4; ++f)
        Prefetch(cells + (n[f] < 0 ? 0 : n[f]));
    }
    const std::int32_t t = queue[head++];
    const unsigned relations = fromBack ? cells[t].Info : cells[t].Waits;
    const std::int32_t* next = neighbors + 4 * t;
    for (int f = 0; f < 4; ++f)
    {
      if (!(relations & (1u << f)))
        continue;
      const std::int32_t u = next[f];
      const int left = Count(own(u)) - 1;
      if (left == 0 && Count(other(u)) >= 0)
      {
        SetCount(own(u), -1);
        queue[tail++] = u;
      }
      else
        SetCount(own(u), left);
    }
  }
  this->EndCounts[end] = tail;
}

void MPVOSort::JoinEnds(const TetMeshView& mesh, const FaceAdjacency& adjacency, CellState* cells,
  const double viewPoint[3], bool parallel, std::vector<std::int64_t>& orderBackToFront)
{
  CheckAdjacency(mesh, adjacency);
  const std::int64_t nt = mesh.NumberOfTets;
  orderBackToFront.resize(nt);
  std::int64_t* out = orderBackToFront.data();
  const std::int32_t* back = this->EndQueues[Back].data();
  const std::int32_t* front = this->EndQueues[Front].data();
  const std::int64_t backCount = this->EndCounts[Back];
  std::int64_t placed = 0;
  if (backCount <= nt)
  {
    placed = std::copy(back, back + backCount, out) - out;
    for (std::int64_t i = this->EndCounts[Front] - 1; i >= 0 && placed < nt; --i)
      if (Count(cells[front[i]].InDegree) >= 0) // not also taken by the back
        out[placed++] = front[i];
  }
  this->NumberOfCycleBreaks = 0;
  this->NumberOfExtraRelations = 0;
  if (placed == nt)
    return;
  // A cycle stopped both ends: sort again from the back alone, with its cycle breaks.
  for (std::int64_t t = 0; t < nt; ++t)
  {
    SetCount(cells[t].InDegree, BitCount4(cells[t].Waits));
    SetCount(cells[t].OutDegree, BitCount4(cells[t].Info & 15u));
  }
  this->OrderFromBack(mesh, adjacency, cells, nullptr, 0, viewPoint, parallel, orderBackToFront);
}

void MPVOSort::OrderFromBack(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  CellState* cells, const CellRelation* extra, std::int64_t extraCount, const double viewPoint[3],
  bool parallel, std::vector<std::int64_t>& orderBackToFront)
{
  const std::int64_t nt = mesh.NumberOfTets;
  const std::int32_t* neighbors = adjacency.Neighbors32().data();
  const DepthMeasure depth = { { viewPoint[0], viewPoint[1], viewPoint[2] }, parallel };
  const bool seedByDepth = this->SortMode != MPVO;
  const bool deferBoundary = this->SortMode == MPVONCDeferBoundary;
  this->NumberOfCycleBreaks = 0;
  this->NumberOfExtraRelations = extraCount;

  // Extra relations: a cell waiting on any counts one more in its InDegree (which stays
  // within int8) and keeps the number of extra predecessors in ExtraInDegree; the last one
  // placed releases that one count.
  std::int32_t* extraIn = nullptr;
  if (extraCount > 0)
  {
    this->ExtraInDegree.assign(nt, 0);
    extraIn = this->ExtraInDegree.data();
    for (std::int64_t i = 0; i < extraCount; ++i)
    {
      const CellRelation& r = extra[i];
      if (r.First < 0 || r.First >= nt || r.Later < 0 || r.Later >= nt)
        throw std::invalid_argument("uvr::MPVOSort: an extra relation names a cell outside the mesh");
      if (extraIn[r.Later]++ == 0)
        SetCount(cells[r.Later].InDegree, Count(cells[r.Later].InDegree) + 1);
      cells[r.First].Info |= kExtraBit;
    }
  }

  // Ready cells wait in a FIFO queue, not a stack, so the cells to come are known some way
  // ahead and their scattered data (the sort is bound by these reads) can be prefetched.
  // A cell is queued at most once: nt slots suffice.
  this->Ready.resize(static_cast<std::size_t>(nt) + 1);
  std::int32_t* queue = this->Ready.data();
  std::int64_t head = 0, tail = 0;
  std::vector<std::pair<double, std::int64_t>>& heap = this->Heap;
  heap.clear();
  auto makeReady = [&](std::int64_t t, bool byDepth) {
    if (byDepth && (cells[t].Info & kBoundaryBit))
    {
      heap.emplace_back(BoundaryDepth(mesh, adjacency, depth, t), t);
      std::push_heap(heap.begin(), heap.end(), HeapLess);
    }
    else
      queue[tail++] = static_cast<std::int32_t>(t);
  };
  for (std::int64_t t = 0; t < nt; ++t)
    if (Count(cells[t].InDegree) == 0)
      makeReady(t, seedByDepth);

  orderBackToFront.resize(nt);
  std::int64_t* out = orderBackToFront.data();
  std::int64_t placed = 0;
  std::size_t remainingCursor = 0;
  bool remainingBuilt = false;
  while (placed < nt)
  {
    std::int64_t t;
    if (head < tail)
    {
      // Two-stage prefetch along the queue: the neighbour ids of a cell far ahead, then the
      // states of the neighbours of a cell nearer ahead, whose ids have arrived by then.
      if (head + 4 * kLookAhead < tail)
        Prefetch(neighbors + 4 * queue[head + 4 * kLookAhead]);
      if (head + kLookAhead < tail)
      {
        const std::int32_t* n = neighbors + 4 * queue[head + kLookAhead];
        for (int f = 0; f < 4; ++f)
          Prefetch(cells + (n[f] < 0 ? 0 : n[f]));
      }
      t = queue[head++];
    }
    else if (!heap.empty())
    {
      std::pop_heap(heap.begin(), heap.end(), HeapLess);
      t = heap.back().second;
      heap.pop_back();
    }
    else
    {
      // Every unplaced cell waits on another: a cycle. Sort the unplaced cells by depth once;
      // later breaks take the farthest one still unplaced.
      if (!remainingBuilt)
      {
        this->Remaining.clear();
        for (std::int64_t u = 0; u < nt; ++u)
          if (Count(cells[u].InDegree) > 0)
            this->Remaining.emplace_back(CellDepth(mesh, adjacency, depth, u), u);
        std::sort(this->Remaining.begin(), this->Remaining.end(),
          [](const std::pair<double, std::int64_t>& x, const std::pair<double, std::int64_t>& y) {
            return HeapLess(y, x);
          });
        remainingBuilt = true;
      }
      while (Count(cells[this->Remaining[remainingCursor].second].InDegree) < 0)
        ++remainingCursor;
      t = this->Remaining[remainingCursor++].second;
      ++this->NumberOfCycleBreaks;
    }

    SetCount(cells[t].InDegree, -1); // placed; relations still pointing at it are ignored
    out[placed++] = t;
    const unsigned first = cells[t].Info;
    const std::int32_t* next = neighbors + 4 * t;
    for (int f = 0; f < 4; ++f)
    {
      if (!(first & (1u << f)))
        continue;
      const std::int32_t u = next[f];
      if (Count(cells[u].InDegree) > 0 && Release(cells[u].InDegree))
        makeReady(u, deferBoundary);
    }
    if (first & kExtraBit)
    {
      const CellRelation key = { static_cast<std::int32_t>(t), -1 };
      for (const CellRelation* r = std::lower_bound(extra, extra + extraCount, key);
           r != extra + extraCount && r->First == t; ++r)
      {
        const std::int32_t u = r->Later;
        if (Count(cells[u].InDegree) > 0 && --extraIn[u] == 0 && Release(cells[u].InDegree))
          makeReady(u, deferBoundary);
      }
    }
  }
}

std::int64_t CountOrderViolations(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  const double viewPoint[3], bool parallel, const std::vector<std::int64_t>& orderBackToFront)
{
  CheckAdjacency(mesh, adjacency);
  const std::int64_t nf = adjacency.GetNumberOfInteriorFaces();
  std::vector<std::uint8_t> faceOrder(nf);
  MPVOSort::ComputeFaceOrder(adjacency, viewPoint, parallel, 0, nf, faceOrder.data());
  std::vector<std::int64_t> position(mesh.NumberOfTets, -1);
  for (std::size_t i = 0; i < orderBackToFront.size(); ++i)
  {
    const std::int64_t t = orderBackToFront[i];
    if (t >= 0 && t < mesh.NumberOfTets)
      position[t] = static_cast<std::int64_t>(i);
  }
  const std::vector<std::int64_t>& cells = adjacency.InteriorFaceCells();
  std::int64_t violations = 0;
  for (std::int64_t i = 0; i < nf; ++i)
  {
    const std::int64_t pa = position[cells[2 * i]], pb = position[cells[2 * i + 1]];
    if (pa < 0 || pb < 0)
      ++violations;
    else if (faceOrder[i] == MPVOSort::AFirst)
      violations += pa > pb;
    else if (faceOrder[i] == MPVOSort::BFirst)
      violations += pb > pa;
  }
  return violations;
}
}
