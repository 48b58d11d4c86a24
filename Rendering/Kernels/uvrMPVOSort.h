// uvrMPVOSort: a back-to-front visibility order of the tets of a mesh for one viewpoint,
// by Williams' Meshed Polyhedra Visibility Ordering (MPVO, ACM TOG 1992).
//
// For every interior face shared by cells A and B, the side of the face plane the eye lies on
// says which cell is nearer: that one must be drawn later. A topological sort (Kahn) of these
// relations gives the order. Limits:
// - Exact for convex, connected meshes whose relation graph is acyclic (Delaunay meshes are
//   acyclic from every viewpoint). An eye inside the mesh is fine.
// - Non-convex or disconnected meshes: mode MPVO may put a cell before one it hides across
//   empty space. Mode MPVONC (the default) lowers that risk without making it exact: the
//   sources (cells that wait on none) with a boundary face go into a priority queue, keyed by
//   the depth of their farthest boundary face centroid, and the farthest is released whenever
//   no other cell is ready. Disconnected parts thus come out farthest part first. (Sorting
//   from the front, see PrepareEnds, mirrors this: the nearest boundary cell goes last.)
//   MPVONCDeferBoundary queues every boundary cell that becomes ready, not only the sources:
//   better for connected non-convex meshes (a U seen across its gap), but the depth-ordered
//   releases scatter the memory accesses (about 2x slower on a 1M-tet block).
// - Mode ImageSpaceExact: exact for acyclic non-convex or disconnected meshes at the rays of a
//   sample grid (a SampleView: the frame's pixel grid, or any stated grid). The boundary faces
//   are ray-tested at the sample pixels (uvrImageSpaceOrder.h) and every exit of the mesh
//   followed farther along the ray by an entry into cell B adds "B before the exited cell" to
//   the face relations; then MPVONC's sort. Why this rather than XMPVO's or BSP-XMPVO's
//   object-space boundary relations: those need a sweep or a BSP tree of the boundary, rebuilt
//   or traversed per view, with their own robustness problems; the image-space test is a
//   bounded amount of work per frame (boundary faces x the pixels they cover), trivially
//   parallel over pixel rows, and exact exactly where it matters: along the rays the image is
//   made of. Between the sample rays two cells can still be misordered where they overlap in
//   less than a pixel. Costs extra only on this mode; the MPVO modes are unchanged.
// - Cycles (possible in non-Delaunay, folded or duplicated cells): when no cell is ready, the
//   remaining cell whose centroid is farthest goes next; GetNumberOfCycleBreaks() counts these.
// - Degenerate tets (see uvrFaceAdjacency.h) have no relations and come out by their depth.
// - Two threads: without extra relations the sort runs from both ends of the order at once,
//   in rounds that make the result independent of timing (PrepareEnds). On a 1.08M-tet block
//   on two cores this halves the sort's serial part, which is bound by scattered reads.
//
// Edge-on faces and the tolerance. With unit normal n and offset o of a face, the eye e is on
// the side of s = n.e - o (perspective) or of -n.d for the direction of projection d (parallel).
// The computed s differs from the exact distance of e to the exact face plane by at most about
//   eps * [ c1 (|e| + M) + c2 2^k D ]      (perspective),  eps * |d| * [ c1 + c2 2^k ] (parallel)
// where M = max |p| over the points (rounding in the products and in the offset), 2^k bounds
// M (|e1| + |e2|) / |e1 x e2| for the face's edges e1, e2 (the rounding of the edge vectors
// tilts the normal by about eps 2^k), and D = |e - centre| + radius of the bounding sphere
// bounds the distance of the eye from any face point. Faces with |s| <= 8 eps [...] are taken
// as seen edge-on and add no relation: then the eye is (almost) in the plane, both cells project
// on either side of one line, and either order is right. Wrong signs from rounding, the usual
// source of false cycles (Kraus and Ertl 2001), are thereby excluded.
#ifndef uvrMPVOSort_h
#define uvrMPVOSort_h

#include "uvrFaceAdjacency.h"
#include "uvrImageSpaceOrder.h"
#include "uvrSampleView.h"
#include "uvrTetMesh.h"

#include <atomic>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace uvr
{
class MPVOSort
{
public:
  enum Mode
  {
    MPVO,                ///< plain Kahn order from the face relations
    MPVONC,              ///< Williams' MPVONC: boundary sources released by depth, farthest first
    MPVONCDeferBoundary, ///< also every boundary cell that becomes ready later (slower)
    ImageSpaceExact ///< MPVONC plus the boundary relations at a SampleView's rays (exact there)
  };

  /// Per interior face of a frame: which of its cells goes first.
  enum FaceOrder : std::uint8_t
  {
    NoOrder = 0, ///< seen edge-on, or a face whose side cannot be decided
    AFirst = 1,  ///< draw cell A before cell B (B is nearer the eye)
    BFirst = 2   ///< draw cell B before cell A
  };

  void SetMode(Mode mode) { this->SortMode = mode; }
  Mode GetMode() const { return this->SortMode; }

  /// Back-to-front order of all mesh.NumberOfTets cells, each exactly once.
  /// viewPoint: the eye position in model coordinates (perspective), or, with parallel true,
  /// the direction of projection (from the eye towards the focal point; any length > 0).
  /// `adjacency` must have been built from this mesh (throws std::invalid_argument if its
  /// number of tets differs). Mode ImageSpaceExact needs a view: it throws
  /// std::invalid_argument here; use the overload with a SampleView.
  void Sort(const TetMeshView& mesh, const FaceAdjacency& adjacency, const double viewPoint[3],
    bool parallel, std::vector<std::int64_t>& orderBackToFront);
  /// The same, with the view point and projection taken from `view` (every mode; only
  /// ImageSpaceExact reads its matrix and size).
  void Sort(const TetMeshView& mesh, const FaceAdjacency& adjacency, const SampleView& view,
    std::vector<std::int64_t>& orderBackToFront);

  /// The face relations alone: FaceOrder values for interior faces [begin, end) into
  /// faceOrder[begin..end); touches nothing else, so ranges may run concurrently. Sort itself
  /// decides each face where it fills the cell states (ComputeCellStatesForView), the same way.
  static void ComputeFaceOrder(const FaceAdjacency& adjacency, const double viewPoint[3],
    bool parallel, std::int64_t begin, std::int64_t end, std::uint8_t* faceOrder);
  /// Kahn's sort of the relations in faceOrder (one FaceOrder per interior face), with the
  /// mode's seeding and the cycle breaks: ComputeCellStates over all tets, then
  /// OrderCellStates without extra relations.
  void OrderCells(const TetMeshView& mesh, const FaceAdjacency& adjacency,
    const std::uint8_t* faceOrder, const double viewPoint[3], bool parallel,
    std::vector<std::int64_t>& orderBackToFront);

  /// Per tet, what the sort needs of its faces, so the sort itself reads no face data. The
  /// counts are atomic (relaxed loads and stores, never read-modify-write) because the two
  /// ends of ReleaseFromEnd, one thread each, read each other's: each end writes only its own.
  struct CellState
  {
    std::atomic<std::int8_t>
      InDegree; ///< relations still to wait on; negative once placed from the
                ///< back (-1 - the round that placed it; -1 in the serial sort)
    std::atomic<std::int8_t> OutDegree; ///< cells still to go before it (from the front); negative
                                        ///< once placed from the front (-1 - its round)
    std::uint8_t Info;  ///< bit f: goes first across face f; bit 4: has a boundary face;
                        ///< bit 5: goes first in some extra relation
    std::uint8_t Waits; ///< bit f: waits on the cell across face f
  };
  /// Fills cells[begin..end) from the face relations; touches nothing else, so tet ranges may
  /// run concurrently.
  static void ComputeCellStates(const FaceAdjacency& adjacency, const std::uint8_t* faceOrder,
    std::int64_t begin, std::int64_t end, CellState* cells);
  /// The same from the view, deciding each face as ComputeFaceOrder does, once, at its cell
  /// A, and keeping the decision in faceOrder (FaceOrderScratch) for its cell B: one pass over
  /// the tets instead of one over the faces and another over the tets. Tet ranges may run
  /// concurrently (vtkMPVOVisibilitySort splits it over vtkSMPTools): a range writes the
  /// faces whose A it holds, and decides again those whose A lies in another. Returns the
  /// interior faces seen edge-on among those whose A lies in [begin, end).
  static std::int64_t ComputeCellStatesForView(const FaceAdjacency& adjacency,
    const double viewPoint[3], bool parallel, std::int64_t begin, std::int64_t end,
    std::uint8_t* faceOrder, CellState* cells);
  /// Kahn's sort from states filled by ComputeCellStates (consumed), plus `extra` relations
  /// (sorted and without repeats, as BoundaryFaceRaster::SortUnique leaves them; may be null
  /// when count is 0). Serial: without extra relations it runs the two ends' rounds one after
  /// the other, which gives the same order as two threads.
  void OrderCellStates(const TetMeshView& mesh, const FaceAdjacency& adjacency, CellState* cells,
    const CellRelation* extra, std::int64_t extraCount, const double viewPoint[3], bool parallel,
    std::vector<std::int64_t>& orderBackToFront);

  /// Without extra relations (every mode but ImageSpaceExact) the sort runs from both ends
  /// at once: from the back, Kahn's sort over the "goes first" relations from the cells that
  /// wait on none; from the front, the same over the reversed relations from the cells that
  /// none waits on, with the mode's seeding mirrored (MPVONC: the boundary cell whose nearest
  /// boundary face is nearest is placed first from the front, so drawn last). Every cell the back
  /// places has had all its predecessors placed by the back, every one the front places all its
  /// successors placed by the front; so the back's cells in their order, then the front's not also
  /// placed by the back in reverse order, is a visibility order, and each end may skip the cells
  /// the other has placed. The ends run in rounds of a bounded number of cells each; an end skips
  /// only cells the other placed in an earlier round, which makes the order the same whether
  /// the two run on two threads or one after the other, in either order: the same every time.
  /// OrderFromBothEnds runs the sort over states from ComputeCellStates (consumed) into
  /// orderBackToFront. runRound(releaseEnd) runs one round: it calls releaseEnd(Back) and
  /// releaseEnd(Front) once each, on two threads or one after the other in either order (the
  /// order comes out the same). If the ends leave cells (a cycle), the states are reset and the
  /// serial sort with its cycle breaks gives the order.
  enum End
  {
    Back,
    Front
  };
  bool SortsFromBothEnds(std::int64_t extraCount) const { return extraCount == 0; }
  template <typename RunRound>
  void OrderFromBothEnds(const TetMeshView& mesh, const FaceAdjacency& adjacency, CellState* cells,
    const double viewPoint[3], bool parallel, std::vector<std::int64_t>& orderBackToFront,
    RunRound&& runRound)
  {
    this->PrepareEnds(mesh, adjacency, viewPoint, parallel, orderBackToFront);
    auto releaseEnd = [this, &adjacency, cells](End end)
    { this->ReleaseFromEnd(adjacency, cells, end); };
    while (this->NextRound())
      runRound(releaseEnd);
    this->JoinEnds(mesh, adjacency, cells, viewPoint, parallel, orderBackToFront);
  }
  /// Of the last JoinEnds: the cells each end placed (a cell both placed counts twice), and the
  /// rounds.
  std::int64_t GetEndCount(End end) const { return this->Ends[end].Tail; }
  int GetNumberOfRounds() const { return this->Round + 1; }

  /// Scratch a caller may fill for OrderCellStates, kept between frames: the cell states
  /// (at least `count`), and the boundary rasterizer and its relations for ImageSpaceExact.
  CellState* CellStates(std::int64_t count);
  std::uint8_t* FaceOrderScratch(const FaceAdjacency& adjacency);
  BoundaryFaceRaster& Raster() { return this->BoundaryRaster; }
  std::vector<CellRelation>& ExtraRelations() { return this->Relations; }

  /// Of the last Sort or OrderCells.
  std::int64_t GetNumberOfCycleBreaks() const { return this->NumberOfCycleBreaks; }
  /// Of the last Sort (not OrderCells): interior faces that gave a relation, and those that did
  /// not.
  std::int64_t GetNumberOfOrderedFaces() const { return this->NumberOfOrderedFaces; }
  std::int64_t GetNumberOfEdgeOnFaces() const { return this->NumberOfEdgeOnFaces; }
  /// Of the last Sort or OrderCellStates: extra (boundary, image-space) relations used.
  std::int64_t GetNumberOfExtraRelations() const { return this->NumberOfExtraRelations; }

private:
  // The steps of OrderFromBothEnds.
  /// Sizes the order to the mesh (the back end writes its cells straight into it) and keeps
  /// the view for the seeding; the mesh and the order must stay until JoinEnds.
  void PrepareEnds(const TetMeshView& mesh, const FaceAdjacency& adjacency,
    const double viewPoint[3], bool parallel, std::vector<std::int64_t>& orderBackToFront);
  /// Starts the next round: false once neither end has cells left to place.
  bool NextRound();
  /// One round of one end over states from ComputeCellStates. The two ends of a round may run
  /// on two threads.
  void ReleaseFromEnd(const FaceAdjacency& adjacency, CellState* cells, End end);
  /// The order from the two ends, in the vector given to PrepareEnds. If they left cells (a
  /// cycle), the states are reset and the serial sort with its cycle breaks gives the order.
  void JoinEnds(const TetMeshView& mesh, const FaceAdjacency& adjacency, CellState* cells,
    const double viewPoint[3], bool parallel, std::vector<std::int64_t>& orderBackToFront);
  void CountFaces(std::int64_t edgeOn, const FaceAdjacency& adjacency);
  /// One round of one end, queueing (and so ordering) its cells in `queue`.
  template <bool FromBack, typename Id>
  void ReleaseCells(const FaceAdjacency& adjacency, CellState* cells, Id* queue);
  /// Kahn's sort from the back alone, with the mode's seeding, the extra relations and the cycle
  /// breaks.
  void OrderFromBack(const TetMeshView& mesh, const FaceAdjacency& adjacency, CellState* cells,
    const CellRelation* extra, std::int64_t extraCount, const double viewPoint[3], bool parallel,
    std::vector<std::int64_t>& orderBackToFront);

  Mode SortMode = MPVONC;
  std::int64_t NumberOfCycleBreaks = 0;
  std::int64_t NumberOfOrderedFaces = 0;
  std::int64_t NumberOfEdgeOnFaces = 0;
  std::int64_t NumberOfExtraRelations = 0;
  // Scratch kept between frames so a frame allocates nothing once warmed up.
  std::unique_ptr<CellState[]> Cells;
  std::vector<std::uint8_t> FaceOrders;
  std::int64_t CellCapacity = 0;
  // The two ends: the back queues its cells into the sort's output, the front into FrontQueue.
  struct EndState
  {
    std::int64_t Head = 0;
    std::int64_t Tail = 0;
    bool Seeded = false;
    std::vector<std::pair<double, std::int64_t>> Heap; // MPVONC's boundary cells by depth
  };
  EndState Ends[2];
  std::int64_t* BackOrder = nullptr;
  std::vector<std::int32_t> FrontQueue;
  TetMeshView EndMesh;
  double EndViewPoint[3] = { 0.0, 0.0, 0.0 };
  bool EndParallel = false;
  int Round = -1;
  std::int64_t RoundSize = 0;
  std::vector<std::int32_t> ExtraInDegree;
  std::vector<CellRelation> Relations;
  BoundaryFaceRaster BoundaryRaster;
  std::vector<std::int32_t> Ready;
  std::vector<std::pair<double, std::int64_t>> Heap;
  std::vector<std::pair<double, std::int64_t>> Remaining;
};

/// Interior faces whose relation (as ComputeFaceOrder decides it) `order` violates, plus
/// interior faces with a cell missing from `order`. 0 for a correct MPVO order.
std::int64_t CountOrderViolations(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  const double viewPoint[3], bool parallel, const std::vector<std::int64_t>& orderBackToFront);
}

#endif
