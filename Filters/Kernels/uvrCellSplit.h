// uvrCellSplit: crack-free split of one linear VTK cell into positively oriented tetrahedra.
//
// Conformity (Dompierre, Labbe, Vallet, Camarero 1999): every polygon face is triangulated as a fan
// from its vertex with the smallest GLOBAL point id; for a quadrilateral that is the diagonal
// through that vertex. The rule depends only on the face, so two neighbours always triangulate a
// shared face identically, whatever their own orientation or local numbering.
//
// With the boundary fixed, the interior is split without new points whenever possible: for the hex
// the 5-tet split when the six diagonals form an inscribed tet, otherwise the cone ("pulling") from
// a vertex whose incident faces are all fanned from it. Under the rule, the cell's smallest-id
// vertex always qualifies, so convex cells of every supported type never need a Steiner point (the
// cyclic Schoenhardt wedge cannot arise from the rule; it can only be reached through
// SplitTriangulatedCell). When no Steiner-free candidate is valid, one Steiner point at the
// centroid is added and every boundary triangle is coned to it.
//
// Validity of a candidate is decided with exact orientation signs: no tets of opposite signs, and
// no "flat" tet (zero volume although its four faces have non-zero area), whose removal would open
// a crack. Zero-volume tets with a zero-area face (coincident or collinear nodes of a collapsed
// cell) are dropped and counted: they cover no volume and their faces are degenerate. Limits: cells
// are assumed to have all their nodes on the boundary (true for all listed types); non-convex cells
// may have no valid candidate: then the least bad split is returned with SelfIntersecting set, and
// the caller should fall back to uvr::PolyhedronTetrahedralizer::TetrahedralizeCell.
#ifndef uvrCellSplit_h
#define uvrCellSplit_h

#include "uvrLinearCells.h"

#include <cstdint>
#include <vector>

namespace uvr
{
/// True for the numeric VTK types listed in LinearCellType.
bool IsSplittableCellType(int vtkCellType);

/// A point added inside a cell: its position and the interpolation weights over the cell's nodes
/// (equal weights), so the caller can interpolate point data.
struct SteinerPoint
{
  double Position[3] = { 0, 0, 0 };
  std::vector<std::int64_t> PointIds; // global ids of the cell's nodes
  std::vector<double> Weights;        // same length, sums to 1
};

struct CellSplitReport
{
  bool Ok = true;                // false: unsupported type or null input; nothing appended
  int TetsAppended = 0;          // tets written by this call
  int InvertedFixed = 0;         // tets whose table order was negative and got two ids swapped
  int ZeroVolumeDropped = 0;     // zero-volume tets left out (see policy above)
  int SteinerPointsAdded = 0;    // 0 or 1
  bool Mirrored = false;         // every tet was negative: the whole node order is mirrored
  bool SelfIntersecting = false; // no valid split found: tets of both signs or a flat tet remained
};

class CellSplitter
{
public:
  /// Splits one cell. `ids` holds its NumberOfCellNodes(type) global point ids in VTK order;
  /// `points` the global coordinates, 3 doubles per global id.
  /// Appends 4 ids per tet to `tets`. An id >= 0 is a global point id; an id < 0 encodes
  /// -1-k and refers to steiner[k], where `steiner` is appended to (so k counts over the whole
  /// vector, and the caller may accumulate Steiner points over many calls and renumber them at the
  /// end).
  CellSplitReport Split(LinearCellType type, const std::int64_t* ids, const double* points,
    std::vector<std::int64_t>& tets, std::vector<SteinerPoint>& steiner) const;

  /// Lower level: the cell is given by `n` (<= 12) global ids and a closed, outward-oriented
  /// triangulation of its boundary in local indices (3 per triangle, at most 24 triangles).
  /// Used by Split; public so that callers with their own face triangulation (or tests of the
  /// Steiner path) can reuse the interior split. `hexFiveTet` enables the 5-tet candidate and
  /// requires the 8 nodes to be in VTK hexahedron order.
  CellSplitReport SplitTriangulatedCell(const std::int64_t* ids, int n, const int* localTriangles,
    int numberOfTriangles, const double* points, std::vector<std::int64_t>& tets,
    std::vector<SteinerPoint>& steiner, bool hexFiveTet = false) const;

  /// The cell's polygon faces in local node indices, outward by the right-hand rule for a
  /// positively oriented cell: `faceOffsets` gets numberOfFaces+1 entries into `faceNodes`.
  /// Voxels are reported in their own (voxel) node order. Returns false for unsupported types.
  static bool GetFaces(
    LinearCellType type, std::vector<int>& faceNodes, std::vector<int>& faceOffsets);
  /// The same lists, built once for every type: for callers that run per cell. False (and null
  /// pointers) for unsupported types.
  static bool FaceTable(
    LinearCellType type, const std::vector<int>*& faceNodes, const std::vector<int>*& faceOffsets);

  /// Appends the cell's boundary triangles by the conformity rule, as global ids (3 per triangle).
  static bool AppendBoundaryTriangles(
    LinearCellType type, const std::int64_t* ids, std::vector<std::int64_t>& triangles);

  /// Triangulates one polygon (`n` global ids, any orientation kept) as a fan from its smallest id.
  static void AppendFanTriangulation(
    const std::int64_t* polygon, int n, std::vector<std::int64_t>& triangles);
};
}

#endif
