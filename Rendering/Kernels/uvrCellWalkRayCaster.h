// uvrCellWalkRayCaster: ray casting of a tetrahedral mesh by walking from cell to cell along each
// ray (Garrity 1990), with exact segment integration (uvrRayIntegration).
//
// Per frame, the boundary faces are binned into a screen-space grid of their projected bounding
// boxes. Each pixel's ray (as a full line, also behind the eye) is tested against the faces in its
// bin; every boundary crossing that enters the mesh starts a walk, in order of distance, so rays
// that leave and re-enter a non-convex mesh are exact. Only the part of the line between the near
// and far clipping planes is integrated, which is also how an eye inside the mesh (or a near plane
// cutting it) is handled: the walk starts where the line enters the mesh behind the eye; no point
// location is needed.
//
// Robustness: for one ray all point coordinates are projected once onto the plane orthogonal to it;
// a face is crossed when the ray's point lies inside its projected triangle, decided by the signs
// of the three edge orientations (the Pluecker sidedness of ray and edge). A zero sign is resolved
// by simulation of simplicity on the point ids, so a ray exactly through a vertex or an edge
// crosses exactly one of the faces around it, from both cells alike: the walk neither stops nor
// skips cells. Tet orientation does not matter (all-negative meshes such as SPX render the same).
// A step: the walk carries the face it entered by (its projected points and edge determinants),
// projects the tet's fourth point and takes the three edge signs from it to the face's points;
// those pick the exit among the three faces through it (at most one qualifies), without branches.
// Opaque geometry: SetPixelFarLimits gives every pixel's ray a far end of its own (where an opaque
// surface stops it); the walk integrates up to it exactly (the last segment is cut there).
// Non-finite scalars (NaN) make the tets that use them transparent.
// Memory: SetMesh packs each tet's point ids (sorted, so two tets list a shared face alike) and its
// neighbours (with the neighbour's local face) into one 32-byte record and each point's coordinates
// and scalar into another, so a step of the walk touches two cache lines at most, not four arrays,
// and searches nothing; RenderTile renders square tiles, whose neighbouring rays walk the same
// cells while they are still in cache. Limits: zero-volume tets pass with zero length; a walk is
// cut after NumberOfTets + 16 steps (counted in RayCastStats::GuardHits); at most 2^31 - 1 points
// and 2^29 - 1 tets (SetMesh leaves the mesh empty beyond); the cell scalars (SetCellScalars) are
// not copied and must outlive the caster's use of them.
#ifndef uvrCellWalkRayCaster_h
#define uvrCellWalkRayCaster_h

#include "uvrRayBlend.h"
#include "uvrRayIntegration.h"
#include "uvrSampleView.h"
#include "uvrScreenBins.h"
#include "uvrShading.h"
#include "uvrTetMesh.h"
#include "uvrTransferFunction.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace uvr
{
/// Counters summed over the rays of a RenderRows call.
struct RayCastStats
{
  std::int64_t Rays = 0;
  std::int64_t Steps = 0;     ///< tets walked through
  std::int64_t Entries = 0;   ///< walks started at a boundary face
  std::int64_t GuardHits = 0; ///< walks cut by the step limit
  std::int64_t DeadEnds = 0;  ///< tets with no exit face found (must stay 0 on valid meshes)
  std::int64_t EarlyTerminations = 0;

  void Add(const RayCastStats& o)
  {
    this->Rays += o.Rays;
    this->Steps += o.Steps;
    this->Entries += o.Entries;
    this->GuardHits += o.GuardHits;
    this->DeadEnds += o.DeadEnds;
    this->EarlyTerminations += o.EarlyTerminations;
  }
};

class CellWalkRayCaster
{
public:
  /// neighbors: 4 per tet, -1 on the boundary (uvr::FaceAdjacency::Neighbors()); scalars: one per
  /// point. joinedTets (optional): the tets with their seams joined
  /// (uvr::FaceAdjacency::JoinedTets(), for which `neighbors` was built); a corner takes its joined
  /// id where its scalar equals the joined point's, so a continuous field crosses the seam as if
  /// merged and a jump across it is kept. Packs the mesh, its neighbours and the scalars (O(points
  /// + tets)) and collects the boundary faces; none of the arrays is read after this call.
  void SetMesh(const TetMeshView& mesh, const std::vector<std::int64_t>& neighbors,
    const double* pointScalars, const std::int64_t* joinedTets = nullptr);
  /// New point scalars (one per point, nullptr for none) for the mesh of the last SetMesh:
  /// O(points), the rest of the packed mesh stays (O(tets) when seams were joined: the joins follow
  /// the scalars). Copied.
  void SetPointScalars(const double* pointScalars);
  /// One scalar per tet, constant inside it (cell data); overrides the point scalars. Not copied.
  void SetCellScalars(const double* cellScalars)
  {
    this->GradientsCurrent = this->GradientsCurrent && cellScalars == this->CellScalars;
    this->CellScalars = cellScalars;
  }
  /// Optional, one flag per tet: 0 marks a tet whose segments the transfer function makes fully
  /// transparent (zero attenuation over its scalar range), whose integration the walk then skips:
  /// the same image, for less work. nullptr (the default): every tet is integrated. Not copied.
  void SetTetVisibility(const unsigned char* visibleOrNull) { this->TetVisibility = visibleOrNull; }
  void SetTransferFunction(const TransferFunction& tf)
  {
    this->TF = tf;
    this->AbsorptionTF = AbsorptionOnly(tf);
  }
  /// How the segments along a ray make its pixel (uvrRayBlend.h); Composite by default. Modes
  /// other than Composite and Absorption ignore SetTetVisibility (opacity does not select what
  /// they see) and never terminate early.
  void SetBlend(const BlendSettings& blend) { this->Blend = blend; }
  /// Lighting and gradient opacity for the composite modes (uvrShading.h); off by default. Set it
  /// after the mesh and the scalars: the tets' gradients are computed here (O(tets)) when they
  /// changed since. Cell scalars have no gradient inside a tet: ambient light only.
  void SetShading(const ShadingSettings& shading);
  const BlendSettings& GetBlend() const { return this->Blend; }
  void SetIntegrationMode(IntegrationMode mode) { this->Mode = mode; }
  void SetBackground(double r, double g, double b);
  /// A ray stops once its opacity reaches this (default 0.995).
  void SetTerminationAlpha(double a) { this->TerminationAlpha = a; }

  /// Optional per-pixel far limits: Width * Height values (row 0 at the bottom, of the view's
  /// grid), each the distance along that pixel's ray from the near clipping plane at which an
  /// opaque surface stops it (see DistanceOfDepth). Values beyond the far clipping plane, +inf and
  /// NaN do not limit; values at or before 0 leave the pixel empty. nullptr (the default): no
  /// limits. Not copied: the array must stay alive while rendering.
  void SetPixelFarLimits(const float* distancesOrNull) { this->FarLimits = distancesOrNull; }
  const float* GetPixelFarLimits() const { return this->FarLimits; }

  /// The far-limit distance of pixel (i, j) at NDC depth z (-1 at the near plane, +1 at the far
  /// plane): the conversion of a depth buffer into far limits. Needs SetView.
  double DistanceOfDepth(int i, int j, double z) const;

  /// Once per frame: sets up the rays and bins the boundary faces. The view's ModelToNDC maps the
  /// coordinates of the mesh's points; pixel (i, j)'s ray is the line of its centre between the
  /// near and far clipping planes (NDC z = -1 and +1), so any projection VTK builds, off-axis and
  /// sheared ones included, is followed exactly. A coarser grid of the same matrix samples the
  /// same view with fewer rays. False (and nothing renders) for a singular matrix or an empty
  /// grid.
  bool SetView(const SampleView& view);
  int GetWidth() const { return this->Width; }
  int GetHeight() const { return this->Height; }
  std::size_t GetNumberOfBoundaryFaces() const { return this->BoundaryFaces.size(); }
  /// Bytes of the packed mesh, the gradients, the boundary faces and their bins.
  std::size_t GetMemoryBytes() const;

  /// Renders rows [rowBegin, rowEnd) (row 0 at the bottom). image: 4 floats per pixel, Width *
  /// Height pixels, RGB = volume composited over the background, A = volume opacity. volume (may be
  /// null): the premultiplied volume RGBA before the background. Writes only those rows and changes
  /// no member: threads may render disjoint row ranges concurrently.
  RayCastStats RenderRows(int rowBegin, int rowEnd, float* image, float* volume = nullptr) const;
  /// Renders the pixels i in [x0, x1), j in [y0, y1) into image (and volume), laid out as for
  /// RenderRows. Writes only those pixels and changes no member: threads may render disjoint tiles
  /// concurrently.
  RayCastStats RenderTile(
    int x0, int x1, int y0, int y1, float* image, float* volume = nullptr) const;
  /// Serial driver: resizes the buffers and renders every row.
  RayCastStats Render(std::vector<float>& image, std::vector<float>* volume = nullptr) const;
  /// One pixel's premultiplied volume RGBA.
  RGBA CastPixel(int i, int j, RayCastStats* stats = nullptr) const;

private:
  struct BoundaryFace
  {
    std::int64_t Tet;
    int Face;
  };
  struct Ray;
  struct Entry;
  struct Vertex;
  /// Pixel (i, j)'s ray between the clipping planes, before any far limit.
  void MakeClippedRay(int i, int j, Ray& ray) const;
  void MakeRay(int i, int j, Ray& ray) const;
  RGBA Cast(const Ray& ray, RayCastStats& stats, std::vector<Entry>& entries) const;
  /// Walks the ray and hands each integrated segment (scalar at its ends, length) to the sink:
  /// sink.Add returns true to stop the walk, sink.Finish ends it.
  template <class Sink>
  void Walk(const Ray& ray, RayCastStats& stats, std::vector<Entry>& entries, Sink& sink,
    bool skipInvisible) const;
  void ProjectPoint(const Ray& ray, std::int32_t id, Vertex& v) const;
  void ProjectTet(const Ray& ray, std::int64_t tet, Vertex* v) const;
  /// The points of local face `face` of `tet`, in kTetFaceVertices order.
  void ProjectFace(const Ray& ray, std::int64_t tet, int face, Vertex* v) const;
  bool ClassifyEntry(const Ray& ray, std::int64_t tet, int face, double tFace) const;
  void CopyPointScalars(const double* pointScalars);
  /// Packs the tets from their own ids, their joined ids (nullptr: none) and their neighbours, with
  /// the joins the current point scalars allow, and collects the boundary faces.
  void PackTets(
    const std::int64_t* ownIds, const std::int64_t* joinedIds, const std::int64_t* neighbors);

  /// One tet of the walk, half a cache line: its point ids in increasing order (local face f
  /// opposite point f), and across each face 4 * neighbour + the neighbour's local face there (-1:
  /// boundary).
  struct alignas(32) PackedTet
  {
    std::int32_t Points[4];
    std::int32_t Neighbors[4];
  };
  /// A point's coordinates and its scalar (0 without point scalars).
  struct alignas(32) PackedPoint
  {
    double X[3];
    double S;
  };

  std::vector<PackedTet> Tets;
  std::vector<PackedPoint> PointRecords;
  double CoordinateScale =
    0.0; ///< max |x| + |y| + |z| over the points: the scale of rounding errors
  // Only for a mesh with joined seams: its own and joined ids and its neighbours (4 per tet each).
  std::vector<std::int64_t> OwnIds;
  std::vector<std::int64_t> JoinedIds;
  std::vector<std::int64_t> AdjacentTets;
  const double* CellScalars = nullptr;
  const unsigned char* TetVisibility = nullptr;
  TransferFunction TF;
  TransferFunction AbsorptionTF; ///< TF with its colours zero
  BlendSettings Blend;
  ShadingSettings Shading;
  std::vector<double> Gradients; ///< 3 per tet, when shading asked for them
  bool GradientsCurrent = false;
  IntegrationMode Mode = IntegrationMode::Exact;
  double Background[3] = { 0.0, 0.0, 0.0 };
  double TerminationAlpha = 0.995;
  std::vector<BoundaryFace> BoundaryFaces;
  const float* FarLimits = nullptr;

  // Per frame.
  int Width = 0;
  int Height = 0;
  std::optional<PixelRays> Rays;
  double Right[3] = { 1, 0,
    0 };           ///< the view's horizontal direction: the rays' frames start from it
  ScreenBins Bins; ///< the boundary faces by pixel footprint
};
}

#endif
