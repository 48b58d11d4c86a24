// uvrImageSpaceOrder: the relations between cells that see each other across empty space,
// at the rays of a sample grid, in the spirit of Cook, Max, Silva and Williams' SXMPVO
// (image-space visibility ordering, TVCG 2004). MPVO orders the cells along a ray only while
// the ray stays inside the mesh; where it leaves through a boundary face of cell A and comes
// back in through a boundary face of cell B farther on, nothing relates A and B. Here every
// boundary face is tested against the rays of the sample grid whose pixels its projection may
// cover (the pixel centres in the box of its projected vertices, then an exact ray-triangle
// test in model coordinates, so the ray check and the relations agree on every crossing); per pixel
// the crossings are sorted by distance along the ray, and every exit of the mesh followed by the
// next entry adds "B before A" (back to front). With the MPVO face relations this orders every pair
// of consecutive cells along every sample ray, so a topological sort of the union is exact for
// every ray through a pixel centre (as long as the relations are acyclic); between the rays it is
// MPVO's guess. Limits: faces of flat or invalid tets (uvrFaceAdjacency.h) are not rasterized; a
// ray that only grazes an edge shared by two boundary faces may count both (both relations are
// right along that ray).
#ifndef uvrImageSpaceOrder_h
#define uvrImageSpaceOrder_h

#include "uvrFaceAdjacency.h"
#include "uvrSampleView.h"
#include "uvrTetMesh.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace uvr
{
/// Draw cell First before cell Later (First is farther along some ray).
struct CellRelation
{
  std::int32_t First;
  std::int32_t Later;
  bool operator<(const CellRelation& o) const
  {
    return this->First != o.First ? this->First < o.First : this->Later < o.Later;
  }
  bool operator==(const CellRelation& o) const
  {
    return this->First == o.First && this->Later == o.Later;
  }
};

class BoundaryFaceRaster
{
public:
  /// Per-thread scratch of Rasterize.
  struct Scratch
  {
    struct Crossing
    {
      double T;
      std::int32_t Pixel; ///< within the row band
      std::int32_t Cell;
      bool Exit;
    };
    std::vector<Crossing> Crossings, Sorted;
    std::vector<Ray> Rays;
    std::vector<std::int32_t> Counts;
  };

  /// Lists the boundary faces of the mesh with their pixel bounding boxes for this view.
  /// Serial, linear in the tets. Throws what PixelRays throws.
  void Prepare(const TetMeshView& mesh, const FaceAdjacency& adjacency, const SampleView& view);
  /// Appends to `out` the relations found on pixel rows [rowBegin, rowEnd) (unsorted, with
  /// repeats). Touches only `out` and `scratch`: row ranges may run concurrently.
  void Rasterize(int rowBegin, int rowEnd, Scratch& scratch, std::vector<CellRelation>& out) const;
  /// Sorts and removes repeats: the result does not depend on how rows were split.
  static void SortUnique(std::vector<CellRelation>& relations);
  /// Prepare, every row, SortUnique: the serial whole.
  void ComputeRelations(const TetMeshView& mesh, const FaceAdjacency& adjacency,
    const SampleView& view, std::vector<CellRelation>& relations);

  int GetHeight() const { return this->Rays ? this->Rays->View().Height : 0; }
  std::int64_t GetNumberOfBoundaryFaces() const
  {
    return static_cast<std::int64_t>(this->Faces.size());
  }

  BoundaryFaceRaster();
  BoundaryFaceRaster(const BoundaryFaceRaster&) = delete;
  BoundaryFaceRaster& operator=(const BoundaryFaceRaster&) = delete;
  ~BoundaryFaceRaster();

private:
  struct Face
  {
    double P0[3], E1[3], E2[3]; ///< vertex 0 and the edges to vertices 1 and 2
    double Outward[3];          ///< normal pointing out of the cell
    std::int32_t Cell;
    std::int32_t X0, X1, Y0, Y1; ///< pixel bounding box, inclusive
  };
  std::vector<Face> Faces;
  std::unique_ptr<PixelRays> Rays;
};
}

#endif
