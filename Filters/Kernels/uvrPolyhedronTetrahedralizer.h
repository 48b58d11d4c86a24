// uvrPolyhedronTetrahedralizer: crack-free tetrahedralization of one closed polyhedron with TetGen,
// for VTK_POLYHEDRON cells and for linear cells whose table split fails
// (CellSplitReport::SelfIntersecting).
//
// Each polygon face is triangulated by a rule that depends only on the face (its ids and points),
// so a face shared with a neighbour is triangulated identically from both sides:
//   triangles as given; quadrilaterals along the diagonal through the smallest global id (exactly
//   uvr::CellSplitter's rule); larger polygons as a fan from the smallest id when that fan is valid
//   (always for convex faces, hence identical to CellSplitter's prism caps), otherwise by ear
//   clipping that always takes the valid ear with the smallest sorted id triple (non-convex faces).
// The closed triangle surface is then tetrahedralized by TetGen with "pYQ": no point is added on
// the boundary, interior Steiner points may be. The result is checked before it is appended: every
// tet positive, the tets' boundary equal to the input triangles, no face used by more than two
// tets.
//
// Before TetGen runs, the surface must be closed and manifold (every edge used twice) and free of
// self-intersections and zero-area triangles (exact test, O(triangles^2)): TetGen 1.5 double-frees
// its mesh on its own error paths, so those inputs are refused here instead.
// Limits: TetGen is not reentrant, so calls are serialized by a mutex. Interior Steiner points get
// equal interpolation weights over the polyhedron's nodes (an approximation, like the centre point
// of CellSplitter). On any failure (TetGen error code, exception, check failed) nothing is
// appended.
#ifndef uvrPolyhedronTetrahedralizer_h
#define uvrPolyhedronTetrahedralizer_h

#include "uvrCellSplit.h"

#include <cstdint>
#include <string>
#include <vector>

namespace uvr
{
struct PolyhedronReport
{
  bool Ok = false;
  std::string Error; // why not Ok
  int TetGenCode =
    0; // the int TetGen threw (1 memory, 2 internal, 3 self-intersection, ...), 0 if none
  int TetsAppended = 0;
  int SteinerPointsAdded = 0;
  int InvertedFixed = 0; // tets TetGen listed negatively, re-oriented
};

class PolyhedronTetrahedralizer
{
public:
  /// Face i is faceIds[faceOffsets[i] .. faceOffsets[i+1]) (global ids); the faces must close a
  /// surface; their orientation is free. `points`: 3 doubles per global id.
  /// Appends tets (4 ids each) and Steiner points with CellSplitter's convention: id -1-k refers to
  /// steiner[k], counted over the whole vector.
  PolyhedronReport Tetrahedralize(const std::int64_t* faceIds, const std::int64_t* faceOffsets,
    std::int64_t numberOfFaces, const double* points, std::vector<std::int64_t>& tets,
    std::vector<SteinerPoint>& steiner) const;

  /// The fallback for a linear cell (ids in VTK order): its faces by CellSplitter::GetFaces.
  PolyhedronReport TetrahedralizeCell(LinearCellType type, const std::int64_t* ids,
    const double* points, std::vector<std::int64_t>& tets,
    std::vector<SteinerPoint>& steiner) const;

  /// Appends the triangles of one face by the rule above, keeping the face's orientation.
  static void TriangulateFace(
    const std::int64_t* face, int n, const double* points, std::vector<std::int64_t>& triangles);
};
}

#endif
