// uvrFaceAdjacency: the face-to-face connectivity of a tetrahedral mesh, built once per mesh,
// with the plane of every interior face (what the MPVO visibility sort tests each frame).
//
// Faces are matched by their sorted point ids (a counting sort on the smallest id, then a sort
// of each small bucket), so the result is deterministic and needs no hash map.
// Limits and conventions:
// - A triangle used by more than two tets is non-manifold: it is counted, and every use of it is
//   treated as a boundary face (Neighbor() == -1).
// - Tets with a repeated or out-of-range point id, or a non-finite coordinate, take no part in the
// adjacency (all four
//   neighbours are -1). Tets of (numerically) zero volume with distinct ids do take part.
// - Seams: boundary faces whose three point coordinates coincide exactly with those of another
//   boundary face (duplicate, unmerged points: the seam of an O-grid, blocks glued without merging)
//   are joined as if their points were merged. When there are any, boundary points with equal
//   coordinates get one id (the smallest), the tets are renumbered with it (JoinedTets) and the
//   adjacency is built again on those: a seam face used twice becomes interior, for the sort and
//   the walk alike. The mesh's own ids stay untouched; a walk over the mesh must use
//   Topology(mesh).
// - Tets of either orientation are accepted; nothing depends on the winding of a face.
#ifndef uvrFaceAdjacency_h
#define uvrFaceAdjacency_h

#include "uvrTetMesh.h"

#include <cstdint>
#include <vector>

namespace uvr
{
/// The plane of an interior face: unit Normal pointing from the face's cell A into its cell B,
/// Offset = Normal . (any point of the face). A zero Normal marks a face whose side cannot be
/// decided (zero area, or both cells flat); the sort adds no order relation across it.
struct FacePlane
{
  double Normal[3];
  double Offset;
};

class FaceAdjacency
{
public:
  enum TetStatus : std::uint8_t
  {
    TetValid = 0,
    TetFlat = 1,        ///< distinct ids, volume numerically zero; still connected
    TetRepeatedIds = 2, ///< a point id used twice; not connected
    TetInvalid = 3 ///< an id outside [0, NumberOfPoints) or a non-finite coordinate; not connected
  };

  /// Rebuilds everything from the mesh. The view's arrays must stay alive only during the call.
  void Build(const TetMeshView& mesh);

  /// The mesh with its seams joined: the same points, the tets renumbered with JoinedTets() when
  /// Build joined seams, else `mesh` itself. What a cell walk must step through (its face matching
  /// is by point id); the mesh's own ids still index its point data.
  TetMeshView Topology(const TetMeshView& mesh) const
  {
    TetMeshView joined = mesh;
    if (!this->Joined.empty() &&
      static_cast<std::int64_t>(this->Joined.size()) == 4 * mesh.NumberOfTets)
      joined.Tets = this->Joined.data();
    return joined;
  }
  /// 4 ids per tet with coincident boundary points renumbered to one; empty when no seam was
  /// joined.
  const std::vector<std::int64_t>& JoinedTets() const { return this->Joined; }

  /// The tet across local face `face` (opposite local vertex `face`, vertices
  /// kTetFaceVertices[face]) of `tet`, or -1 for a boundary face.
  std::int64_t Neighbor(std::int64_t tet, int face) const
  {
    return this->NeighborIds[4 * tet + face];
  }
  /// 4 entries per tet, as Neighbor().
  const std::vector<std::int64_t>& Neighbors() const { return this->NeighborIds; }

  /// Neighbors() in 32 bits, for the per-frame sort (Build throws std::length_error past
  /// 2^31 tets).
  const std::vector<std::int32_t>& Neighbors32() const { return this->CompactNeighbors; }
  /// Per tet face (4 per tet): -1 for a boundary face, else 2 * interiorFace + side, where
  /// side is 0 when the tet is the face's cell A and 1 when it is cell B. 32-bit because the
  /// sort streams it every frame; Build throws std::length_error past 2^30 interior faces.
  const std::vector<std::int32_t>& TetFaceToInteriorFace() const { return this->FaceRefs; }
  /// 2 per interior face: cell A, cell B, with A < B. Faces are numbered in the order of
  /// their cell A.
  const std::vector<std::int64_t>& InteriorFaceCells() const { return this->FaceCells; }
  const std::vector<FacePlane>& InteriorFacePlanes() const { return this->Planes; }
  /// Per interior face, k such that 2^k bounds the relative error of its normal's direction
  /// (about max|point| * (|e1| + |e2|) / |e1 x e2|); see uvrMPVOSort.h for its use.
  const std::vector<std::uint8_t>& InteriorFaceErrorExponents() const
  {
    return this->ErrorExponents;
  }
  /// 4 * tet + face for every boundary face of a connected tet (non-manifold uses included), in
  /// increasing order: what the image-space exact sort rasterizes each frame, without a scan
  /// of all the tets.
  const std::vector<std::int64_t>& BoundaryTetFaces() const { return this->BoundaryFaces; }
  /// One TetStatus per tet.
  const std::vector<std::uint8_t>& TetStatuses() const { return this->Status; }

  std::int64_t GetNumberOfTets() const { return this->NumberOfTets; }
  std::int64_t GetNumberOfInteriorFaces() const
  {
    return static_cast<std::int64_t>(this->Planes.size());
  }
  /// Tet faces with no neighbour, non-manifold uses included, faces of unconnected tets excluded.
  std::int64_t GetNumberOfBoundaryFaces() const { return this->NumberOfBoundaryFaces; }
  /// Distinct triangles used by more than two tets.
  std::int64_t GetNumberOfNonManifoldFaces() const { return this->NumberOfNonManifoldFaces; }
  /// Tets with status other than TetValid.
  std::int64_t GetNumberOfDegenerateTets() const { return this->NumberOfDegenerateTets; }
  /// Boundary faces of the mesh as given (not non-manifold uses) whose point coordinates equal
  /// those of at least one other boundary face: two tets glued geometrically but not by ids
  /// count 2.
  std::int64_t GetNumberOfDuplicateBoundaryFaces() const
  {
    return this->NumberOfDuplicateBoundaryFaces;
  }
  bool HasDuplicatePoints() const { return this->NumberOfDuplicateBoundaryFaces > 0; }
  /// Of those, the faces the join made interior (two per joined triangle).
  std::int64_t GetNumberOfJoinedSeamFaces() const { return this->NumberOfJoinedSeamFaces; }
  /// Coincident boundary faces left after the join: more than two on one triangle (non-manifold).
  std::int64_t GetNumberOfUnjoinedDuplicateFaces() const
  {
    return this->NumberOfDuplicateBoundaryFaces - this->NumberOfJoinedSeamFaces;
  }
  /// Interior faces whose two cells lie on the same side of the face (a folded or overlapping
  /// mesh).
  std::int64_t GetNumberOfFoldedFaces() const { return this->NumberOfFoldedFaces; }

  /// Scale of the mesh, for the tolerances of the sort: max |p| over the points, and a sphere
  /// (centre of the bounding box, half its diagonal) containing every point.
  double GetMaxPointNorm() const { return this->MaxPointNorm; }
  const double* GetBoundsCenter() const { return this->Center; }
  double GetBoundsRadius() const { return this->Radius; }

private:
  void BuildTopology(const TetMeshView& mesh);
  /// Fills Joined: the tets with the boundary points of equal coordinates renumbered to the
  /// smallest id.
  void JoinSeams(const TetMeshView& mesh);
  template <typename Record>
  void MatchFaces(const TetMeshView& mesh, const std::vector<std::int64_t>& sortedFaceIds);
  void AddInteriorFace(
    const TetMeshView& mesh, const std::int64_t ids[3], std::int64_t tfA, std::int64_t tfB);
  void NumberFacesByTet();
  void CountDuplicateBoundaryFaces(const TetMeshView& mesh);
  /// SeamPointMap from the boundary faces: each boundary point of equal coordinates to the
  /// smallest id among them, every other point to itself; empty when no two coincide.
  void MapCoincidentBoundaryPoints(const TetMeshView& mesh);

  std::int64_t NumberOfTets = 0;
  std::vector<std::int64_t> NeighborIds;
  std::vector<std::int32_t> CompactNeighbors;
  std::vector<std::int32_t> FaceRefs;
  std::vector<std::int64_t> FaceCells;
  std::vector<FacePlane> Planes;
  std::vector<std::uint8_t> ErrorExponents;
  std::vector<std::uint8_t> Status;
  std::vector<std::int64_t> BoundaryFaces;
  std::vector<std::int64_t> Joined;
  std::int64_t NumberOfBoundaryFaces = 0;
  std::int64_t NumberOfJoinedSeamFaces = 0;
  std::int64_t NumberOfNonManifoldFaces = 0;
  std::int64_t NumberOfDegenerateTets = 0;
  std::int64_t NumberOfDuplicateBoundaryFaces = 0;
  std::vector<std::int64_t> SeamPointMap;
  std::int64_t NumberOfFoldedFaces = 0;
  double MaxPointNorm = 0.0;
  double Center[3] = { 0.0, 0.0, 0.0 };
  double Radius = 0.0;
};
}

#endif
