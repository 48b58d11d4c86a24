// uvrTetMeshVerifier: checks that a tet mesh is a conforming, positively oriented decomposition,
// and optionally that its boundary is exactly a given triangulated input boundary.
//
// Faces are matched by sorting (sorted id triple keys), so the result is deterministic and the cost
// is one sort of 4 keys per tet. Triangles are
// compared by their vertex ids, not their geometry: a T-junction or a face split differently by two
// neighbours is a crack even when no gap is visible. Orientation signs are exact (CGAL).
#ifndef uvrTetMeshVerifier_h
#define uvrTetMeshVerifier_h

#include "uvrTetMesh.h"

#include <cstdint>
#include <string>

namespace uvr
{
struct TetMeshReport
{
  std::int64_t NumberOfTets = 0;
  std::int64_t InvalidTets = 0; // an id out of range or repeated; skipped by all other checks
  std::int64_t DistinctTriangles = 0;
  std::int64_t InteriorTriangles = 0;    // used by exactly two tets
  std::int64_t BoundaryTriangles = 0;    // used by exactly one tet
  std::int64_t NonManifoldTriangles = 0; // used by more than two tets
  std::int64_t SameSideTriangles = 0;    // used twice, but both tets lie on the same side (overlap)
  bool BoundaryGiven = false;
  std::int64_t Cracks = 0; // used once, not on the given boundary (only if BoundaryGiven)
  std::int64_t UncoveredBoundary = 0; // given boundary triangles not used exactly once by the tets
  std::int64_t BoundaryMismatch = 0;  // Cracks + UncoveredBoundary
  std::int64_t InvertedTets = 0;      // det(p1-p0,p2-p0,p3-p0) < 0, exactly
  std::int64_t ZeroVolumeTets = 0;    // exactly coplanar
  double TotalVolume = 0;             // sum of signed volumes
  double AbsoluteVolume = 0; // sum of |volume|; exceeds |TotalVolume| when tets overlap by sign

  /// Every check passed (boundary checks only if a boundary was given).
  bool IsClean() const;
  /// One line naming every non-zero problem count, for test and log messages.
  std::string Summary() const;
};

class TetMeshVerifier
{
public:
  /// `boundaryTriangles`: optional, 3 ids per triangle, orientation ignored. Without it, triangles
  /// used once are only counted (BoundaryTriangles), since nothing tells a crack from the boundary.
  static TetMeshReport Verify(const TetMeshView& mesh,
    const std::int64_t* boundaryTriangles = nullptr, std::int64_t numberOfBoundaryTriangles = 0);
};
}

#endif
