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

// The farthest boundary face (the nearest, seen from the front): a cell seen across empty
// space sits behind the gap by the depth of the face that borders the gap, not by its centroid.
double BoundaryDepth(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  const DepthMeasure& depth, std::int64_t t, bool farthest = true)
{
  if (adjacency.TetStatuses()[t] == FaceAdjacency::TetInvalid)
    return std::numeric_limits<double>::infinity();
  double best =
    farthest ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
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
    best = farthest ? std::max(best, depth(c)) : std::min(best, depth(c));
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

// The sort is bound by scattered reads. Two-stage prefetch along a FIFO queue of cells: the
// neighbour ids of a cell far ahead, then the states of the neighbours of a cell nearer ahead,
// whose ids have arrived by then.
template <typename Id>
#if defined(__GNUC__) || defined(__clang__)
__attribute__((
  always_inline)) // once per cell placed; left to the compiler, it halved the ends' speed
#endif
inline void
PrefetchAhead(const Id* queue, std::int64_t head, std::int64_t tail, const std::int32_t* neighbors,
  const MPVOSort::CellState* cells)
{
  if (head + 4 * kLookAhead < tail)
    Prefetch(neighbors + 4 * queue[head + 4 * kLookAhead]);
  if (head + kLookAhead < tail)
  {
    const std::int32_t* n = neighbors + 4 * queue[head + kLookAhead];
    for (int f = 0; f < 4; ++f)
      Prefetch(cells + (n[f] < 0 ? 0 : n[f]));
  }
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
  return static_cast<int>(
    (bits & 1u) + ((bits >> 1) & 1u) + ((bits >> 2) & 1u) + ((bits >> 3) & 1u));
}

// One relation fewer to wait on: true when that was the last.
bool LastWait(std::atomic<std::int8_t>& inDegree)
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

namespace
{
// A face's FaceOrder for one view: the side of its plane the eye is on, with each face's
// tolerance taken per frame from a table by its error exponent.
class FaceSideTest
{
public:
  FaceSideTest(const FaceAdjacency& adjacency, const double viewPoint[3], bool parallel)
    : Planes(adjacency.InteriorFacePlanes().data())
    , Exponents(adjacency.InteriorFaceErrorExponents().data())
    , E{ viewPoint[0], viewPoint[1], viewPoint[2] }
    // The normal points from A into B. Perspective: s > 0 puts the eye on B's side, B nearer.
    // Parallel: the eye is at -infinity along e, so n.e < 0 puts it on B's side.
    , Flip(parallel ? -1.0 : 1.0)
    , OffsetScale(parallel ? 0.0 : 1.0)
  {
    const double eNorm = std::sqrt(E[0] * E[0] + E[1] * E[1] + E[2] * E[2]);
    double a, d;
    if (parallel)
    {
      a = eNorm;
      d = eNorm;
    }
    else
    {
      const double* c = adjacency.GetBoundsCenter();
      const double dx = E[0] - c[0], dy = E[1] - c[1], dz = E[2] - c[2];
      a = eNorm + adjacency.GetMaxPointNorm();
      d = std::sqrt(dx * dx + dy * dy + dz * dz) + adjacency.GetBoundsRadius();
    }
    for (int k = 0; k < 256; ++k)
      this->Tolerance[k] = kToleranceFactor * kEps * (a + std::ldexp(d, k));
  }

  std::uint8_t operator()(std::int64_t face) const
  {
    const FacePlane& p = this->Planes[face];
    const double s = this->Flip *
      (p.Normal[0] * E[0] + p.Normal[1] * E[1] + p.Normal[2] * E[2] - this->OffsetScale * p.Offset);
    const double tol = this->Tolerance[this->Exponents[face]];
    return s > tol ? MPVOSort::AFirst : (s < -tol ? MPVOSort::BFirst : MPVOSort::NoOrder);
  }

private:
  const FacePlane* Planes;
  const std::uint8_t* Exponents;
  double E[3];
  double Flip;
  double OffsetScale;
  double Tolerance[256];
};

void SetCellState(MPVOSort::CellState& cell, unsigned first, unsigned waits, bool boundary)
{
  SetCount(cell.InDegree, BitCount4(waits));
  SetCount(cell.OutDegree, BitCount4(first));
  cell.Info = static_cast<std::uint8_t>((boundary ? kBoundaryBit : 0u) | first);
  cell.Waits = static_cast<std::uint8_t>(waits);
}

// The states of tets [begin, end) from decide(face, onB), the FaceOrder of an interior face met
// from its cell A (onB 0) or B (onB 1). A tet's face r = 2 * face + side: the tet goes first
// across it when the face's FaceOrder is 1 + side (AFirst for A, BFirst for B), and waits on it
// when it is 2 - side.
template <typename Decide>
void FillCellStates(const FaceAdjacency& adjacency, std::int64_t begin, std::int64_t end,
  MPVOSort::CellState* cells, Decide&& decide)
{
  const std::int32_t* refs = adjacency.TetFaceToInteriorFace().data();
  for (std::int64_t t = begin; t < end; ++t)
  {
    const std::int32_t* r = refs + 4 * t;
    unsigned first = 0, waits = 0;
    bool boundary = false;
    for (int f = 0; f < 4; ++f)
    {
      if (r[f] < 0)
      {
        boundary = true;
        continue;
      }
      const unsigned onB = r[f] & 1;
      const unsigned order = decide(r[f] >> 1, onB);
      first |= static_cast<unsigned>(order == 1 + onB) << f;
      waits |= static_cast<unsigned>(order == 2 - onB) << f;
    }
    SetCellState(cells[t], first, waits, boundary);
  }
}
}

void MPVOSort::ComputeFaceOrder(const FaceAdjacency& adjacency, const double viewPoint[3],
  bool parallel, std::int64_t begin, std::int64_t end, std::uint8_t* faceOrder)
{
  const FaceSideTest side(adjacency, viewPoint, parallel);
  for (std::int64_t i = begin; i < end; ++i)
    faceOrder[i] = side(i);
}

std::int64_t MPVOSort::ComputeCellStatesForView(const FaceAdjacency& adjacency,
  const double viewPoint[3], bool parallel, std::int64_t begin, std::int64_t end,
  std::uint8_t* faceOrder, CellState* cells)
{
  const FaceSideTest side(adjacency, viewPoint, parallel);
  // Interior faces are numbered in order of their cell A, the one with the smaller id: a
  // face met from its B has been decided at its A already if that A lies in this range, that
  // is if the face's number is at least that of the range's first face met from A.
  std::int64_t firstFromA = std::numeric_limits<std::int64_t>::max();
  std::int64_t edgeOn = 0;
  FillCellStates(adjacency, begin, end, cells,
    [&](std::int32_t face, unsigned onB) -> unsigned
    {
      if (onB)
        return face >= firstFromA ? faceOrder[face] : side(face);
      const std::uint8_t order = faceOrder[face] = side(face);
      firstFromA = std::min<std::int64_t>(firstFromA, face);
      edgeOn += order == NoOrder;
      return order;
    });
  return edgeOn;
}

void MPVOSort::Sort(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  const double viewPoint[3], bool parallel, std::vector<std::int64_t>& orderBackToFront)
{
  if (this->SortMode == ImageSpaceExact)
    throw std::invalid_argument("uvr::MPVOSort: mode ImageSpaceExact needs a SampleView");
  CheckAdjacency(mesh, adjacency);
  CellState* cells = this->CellStates(mesh.NumberOfTets);
  this->CountFaces(MPVOSort::ComputeCellStatesForView(adjacency, viewPoint, parallel, 0,
                     mesh.NumberOfTets, this->FaceOrderScratch(adjacency), cells),
    adjacency);
  this->OrderCellStates(mesh, adjacency, cells, nullptr, 0, viewPoint, parallel, orderBackToFront);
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
  this->BoundaryRaster.ComputeRelations(mesh, adjacency, view, this->Relations);
  CellState* cells = this->CellStates(mesh.NumberOfTets);
  this->CountFaces(MPVOSort::ComputeCellStatesForView(adjacency, view.ViewPoint, view.Parallel, 0,
                     mesh.NumberOfTets, this->FaceOrderScratch(adjacency), cells),
    adjacency);
  this->OrderCellStates(mesh, adjacency, cells, this->Relations.data(),
    static_cast<std::int64_t>(this->Relations.size()), view.ViewPoint, view.Parallel,
    orderBackToFront);
}

void MPVOSort::ComputeCellStates(const FaceAdjacency& adjacency, const std::uint8_t* faceOrder,
  std::int64_t begin, std::int64_t end, CellState* cells)
{
  FillCellStates(adjacency, begin, end, cells,
    [faceOrder](std::int32_t face, unsigned) -> unsigned { return faceOrder[face] & 3u; });
}

std::uint8_t* MPVOSort::FaceOrderScratch(const FaceAdjacency& adjacency)
{
  this->FaceOrders.resize(static_cast<std::size_t>(adjacency.GetNumberOfInteriorFaces()));
  return this->FaceOrders.data();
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
    this->OrderFromBack(
      mesh, adjacency, cells, extra, extraCount, viewPoint, parallel, orderBackToFront);
    return;
  }
  this->OrderFromBothEnds(mesh, adjacency, cells, viewPoint, parallel, orderBackToFront,
    [](auto&& releaseEnd)
    {
      releaseEnd(Back);
      releaseEnd(Front);
    });
}

void MPVOSort::CountFaces(std::int64_t edgeOn, const FaceAdjacency& adjacency)
{
  this->NumberOfEdgeOnFaces = edgeOn;
  this->NumberOfOrderedFaces = adjacency.GetNumberOfInteriorFaces() - edgeOn;
}

void MPVOSort::PrepareEnds(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  const double viewPoint[3], bool parallel, std::vector<std::int64_t>& orderBackToFront)
{
  CheckAdjacency(mesh, adjacency);
  orderBackToFront.resize(mesh.NumberOfTets);
  this->BackOrder = orderBackToFront.data();
  this->FrontQueue.resize(static_cast<std::size_t>(mesh.NumberOfTets));
  for (EndState& end : this->Ends)
  {
    end.Head = end.Tail = 0;
    end.Seeded = false;
    end.Heap.clear();
  }
  this->EndMesh = mesh;
  std::copy(viewPoint, viewPoint + 3, this->EndViewPoint);
  this->EndParallel = parallel;
  this->Round = -1;
}

namespace
{
// Rounds stamp the cells they place (-1 - round, in int8): at most kLastRound of them, the
// last unbounded.
constexpr int kLastRound = 120;
constexpr std::int64_t kSmallestRound = 4096;
}

bool MPVOSort::NextRound()
{
  if (this->Round >= 0)
  {
    bool more = false;
    for (const EndState& end : this->Ends)
      more |= end.Head < end.Tail || !end.Heap.empty();
    if (!more)
      return false;
  }
  ++this->Round;
  // Each end may place up to a quarter of the cells neither has placed yet: few rounds while
  // the ends are far apart, small ones where they meet, for in its round an end may also
  // place cells the other placed in the same round (as many as the round's size at most).
  const std::int64_t left =
    this->EndMesh.NumberOfTets - this->Ends[Back].Tail - this->Ends[Front].Tail;
  this->RoundSize = std::max(kSmallestRound, left / 4);
  return true;
}

void MPVOSort::ReleaseFromEnd(const FaceAdjacency& adjacency, CellState* cells, End end)
{
  if (end == Back)
    this->ReleaseCells<true>(adjacency, cells, this->BackOrder);
  else
    this->ReleaseCells<false>(adjacency, cells, this->FrontQueue.data());
}

template <bool FromBack, typename Id>
void MPVOSort::ReleaseCells(const FaceAdjacency& adjacency, CellState* cells, Id* queue)
{
  const std::int64_t nt = adjacency.GetNumberOfTets();
  const std::int32_t* neighbors = adjacency.Neighbors32().data();
  EndState& state = this->Ends[FromBack ? Back : Front];
  const int round = this->Round;
  const std::int8_t stamp = static_cast<std::int8_t>(-1 - std::min(round, kLastRound));
  // A round processes up to RoundSize cells (the last all that are left).
  const std::int64_t limit = round >= kLastRound ? nt : state.Head + this->RoundSize;
  // An end counts down its own count over its own relations and sets it to its round's stamp
  // when it places the cell. It skips a cell the other end placed in an earlier round; one
  // placed in this round (or being placed: the read may see either value) it takes as well,
  // and JoinEnds keeps the back's. So no decision depends on timing.
  auto own = [cells](std::int64_t t) -> std::atomic<std::int8_t>&
  { return FromBack ? cells[t].InDegree : cells[t].OutDegree; };
  auto placedBefore = [cells, stamp](std::int64_t t)
  {
    const std::int8_t c = Count(FromBack ? cells[t].OutDegree : cells[t].InDegree);
    return c < 0 && c > stamp;
  };
  const bool byDepth = this->SortMode != MPVO;
  const bool deferBoundary = this->SortMode == MPVONCDeferBoundary;
  const DepthMeasure depth = {
    { this->EndViewPoint[0], this->EndViewPoint[1], this->EndViewPoint[2] }, this->EndParallel
  };
  std::vector<std::pair<double, std::int64_t>>& heap = state.Heap;
  // Head and tail in locals: the queue's stores could alias the members, and the loop is
  // bound by every cycle it waits.
  std::int64_t head = state.Head, tail = state.Tail;
  // MPVONC's boundary cells wait in a heap, farthest first from the back, nearest first from
  // the front (keyed by minus the depth), placed only when no other cell is ready.
  auto makeReady = [&](std::int64_t t, bool toHeap)
  {
    if (toHeap && (cells[t].Info & kBoundaryBit))
    {
      const double d = BoundaryDepth(this->EndMesh, adjacency, depth, t, FromBack);
      heap.emplace_back(FromBack ? d : -d, t);
      std::push_heap(heap.begin(), heap.end(), HeapLess);
      SetCount(own(t), 0); // ready, not placed
    }
    else
    {
      SetCount(own(t), stamp);
      queue[tail++] = static_cast<Id>(t);
    }
  };
  if (!state.Seeded)
  {
    state.Seeded = true;
    for (std::int64_t t = 0; t < nt; ++t)
      if (Count(own(t)) == 0 && !placedBefore(t))
        makeReady(t, byDepth);
  }
  // The queue is the end's order: FIFO, so the cells to come are known some way ahead and
  // their scattered data (the sort is bound by these reads) can be prefetched.
  while (head < limit)
  {
    if (head == tail)
    {
      // Nothing else ready: the heap's first cell not placed by the other end already.
      while (!heap.empty() && head == tail)
      {
        std::pop_heap(heap.begin(), heap.end(), HeapLess);
        const std::int64_t t = heap.back().second;
        heap.pop_back();
        if (!placedBefore(t))
          makeReady(t, false);
      }
      if (head == tail)
        break;
    }
    PrefetchAhead(queue, head, tail, neighbors, cells);
    const std::int64_t t = queue[head++];
    const unsigned relations = FromBack ? cells[t].Info : cells[t].Waits;
    const std::int32_t* next = neighbors + 4 * t;
    for (int f = 0; f < 4; ++f)
    {
      if (!(relations & (1u << f)))
        continue;
      const std::int32_t u = next[f];
      const int left = Count(own(u)) - 1;
      if (left == 0 && !placedBefore(u))
        makeReady(u, deferBoundary);
      else
        SetCount(own(u), left);
    }
  }
  state.Head = head;
  state.Tail = tail;
}

void MPVOSort::JoinEnds(const TetMeshView& mesh, const FaceAdjacency& adjacency, CellState* cells,
  const double viewPoint[3], bool parallel, std::vector<std::int64_t>& orderBackToFront)
{
  CheckAdjacency(mesh, adjacency);
  const std::int64_t nt = mesh.NumberOfTets;
  if (orderBackToFront.data() != this->BackOrder ||
    static_cast<std::int64_t>(orderBackToFront.size()) != nt)
    throw std::invalid_argument("uvr::MPVOSort: JoinEnds needs the order given to PrepareEnds");
  std::int64_t* out = this->BackOrder;
  const std::int32_t* front = this->FrontQueue.data();
  std::int64_t placed = this->Ends[Back].Tail;
  for (std::int64_t i = this->Ends[Front].Tail - 1; i >= 0 && placed < nt; --i)
    if (Count(cells[front[i]].InDegree) >= 0) // not also taken by the back
      out[placed++] = front[i];
  this->BackOrder = nullptr;
  this->NumberOfCycleBreaks = 0;
  this->NumberOfExtraRelations = 0;
  if (placed == nt)
    return;
  // A cycle stopped both ends: sort again from the back alone, with its cycle breaks.
  for (std::int64_t t = 0; t < nt; ++t)
    SetCellState(
      cells[t], cells[t].Info & 15u, cells[t].Waits, (cells[t].Info & kBoundaryBit) != 0);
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
        throw std::invalid_argument(
          "uvr::MPVOSort: an extra relation names a cell outside the mesh");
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
  auto makeReady = [&](std::int64_t t, bool byDepth)
  {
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
      PrefetchAhead(queue, head, tail, neighbors, cells);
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
          [](const std::pair<double, std::int64_t>& x, const std::pair<double, std::int64_t>& y)
          { return HeapLess(y, x); });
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
      if (Count(cells[u].InDegree) > 0 && LastWait(cells[u].InDegree))
        makeReady(u, deferBoundary);
    }
    if (first & kExtraBit)
    {
      const CellRelation key = { static_cast<std::int32_t>(t), -1 };
      for (const CellRelation* r = std::lower_bound(extra, extra + extraCount, key);
           r != extra + extraCount && r->First == t; ++r)
      {
        const std::int32_t u = r->Later;
        if (Count(cells[u].InDegree) > 0 && --extraIn[u] == 0 && LastWait(cells[u].InDegree))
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
