// uvrNativeCellWalk: Garrity's ray caster through the mesh's own cells (tetrahedra, voxels,
// hexahedra, wedges, pyramids, mixed), without splitting them into tetrahedra, with each cell's
// own interpolation (VTK's isoparametric functions).
//
// Faces: triangles and quadrilaterals, matched between cells by their point ids (a quadrilateral
// by its four). A quadrilateral is the bilinear patch through its corners, taken in a canonical
// order (from its smallest point id, towards the smaller of that point's two neighbours), so that
// the two cells that share it intersect a ray with the same arithmetic on the same numbers: a ray
// leaves one cell and enters the next at the identical t, with no gap and no overlap. An unshared
// quadrilateral whose four points two unshared triangles cover from its other side (blocks glued
// without merging their faces: a hexahedron on two wedges' or tetrahedra's triangles) is glued to
// them: a ray that leaves by one goes on in the face across that it crosses (found again from
// that face's corners, at the same t), instead of leaving the mesh and entering it again. Seams
// (boundary faces whose corners' coordinates equal another boundary face's: O-grids, blocks
// glued without merging their points) are matched as if their points were merged, by the
// smallest id of each point's coordinates, which also gives both sides their canonical order;
// each side keeps its own points and scalars (a field may jump across a seam).
// The walk: boundary faces are binned in screen space; each ray takes the boundary crossings in
// its bin that enter the mesh, in order, and walks from each. A crossing is handed from a cell to
// its neighbour as it is (t and the face's canonical coordinates), so the next cell starts at the
// identical point; into an affine cell it goes as the ray's point at t, which the cell maps with
// its inverse (the same point to rounding, and cheaper). An affine cell (tetrahedra, voxels,
// parallelepipeds, prisms with parallel triangles, and pyramids on a parallelogram, in their
// collapsed coordinates ((1 - t) r, (1 - t) s, t)) is convex: the ray leaves it where the first of
// its face functions (affine in those coordinates, so in the ray's t) reaches 0, from the entry's
// parametric point and the inverse Jacobian kept per cell, without a face test. In a curved cell
// the walk takes, among its faces other than the one it came in by, the nearest crossing beyond the
// entry (a crossing at the entry itself only when the ray merely touches the cell, at an edge or a
// vertex it passes through, so the walk turns about that edge into the cell the ray goes on in).
// Integration: along a segment in a cell the scalar is the cell's interpolant at the points of the
// ray. In an affine cell (but a pyramid) the parametric path is the straight line between the
// ends' parametric coordinates, and the interpolant along it a cubic (NativeScalarAlongPath). In a
// pyramid on a parallelogram the collapsed coordinates are linear along the segment and the
// interpolant is a linear part plus k ab / (1 - t), whose second derivative has a closed form.
// In a curved cell the path is the parabola through the ends and the middle, the segment halved
// (to a depth of 4) while the middle bows more than kBowLimit from the straight line; along it
// the interpolant is a polynomial of degree at most 6. The segment is cut into n equal pieces, n
// the least for which h^2 / 8 times a bound of the second derivative (SecondDerivativeBound) is
// within Tolerance (times the scalar range): each piece's chord then stays within Tolerance of
// the scalar all along it, and is integrated exactly (uvrRayIntegration: split at the transfer
// function's nodes). In affine cells and pyramids on a parallelogram that bound is on the
// interpolant itself. In curved cells the pieces' ends are the interpolant's values at the ray's
// points (Newton's method from the parabola's point), and the parabola stands in for the path
// only in the choice of n (its error is of the order of the map's third derivative across the
// segment, which the halving keeps small).
// Parametric points: on a face from its canonical coordinates (exact, a pyramid's triangles
// included); inside a curved cell by Newton's method with its centre's inverse Jacobian (the
// middle of a segment: one step, which only shapes the parabola), converged at 1e-9 of its size.
// Blend modes as uvr::CellWalkRayCaster (each linear piece is a segment); no shading.
// Memory: per cell a record of 120 bytes (an inverse Jacobian, 6 neighbour slots, 6 face orders,
// its scalar range and three flags) and 8 point ids; coordinates and scalar per point: about 150
// bytes a cell and 32 a point.
// Speed: no projection or face test in affine cells, whose step (AffineStep) is compiled per
// type; in curved ones the corners are projected onto the ray's frame (the same numbers from
// every cell that has the corner), so that each face test is two-dimensional (a test of the
// corners' sides rejects most); the pieces are values of a closed form, and in an affine cell or
// a pyramid on a parallelogram need no sample; a curved segment that a cheap curvature bound
// (PathCurvatureBound) already allows as one chord needs only its ends' values.
// Limits: linear cells only (polyhedra and higher-order cells are split by the VTK layer); at most
// 2^31 - 1 points and 2^28 - 1 cells.
#ifndef uvrNativeCellWalk_h
#define uvrNativeCellWalk_h

#include "uvrCellWalkRayCaster.h"
#include "uvrLinearCells.h"
#include "uvrRayBlend.h"
#include "uvrRayIntegration.h"
#include "uvrSampleView.h"
#include "uvrScreenBins.h"
#include "uvrTransferFunction.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace uvr
{
/// Whether `vtkType` (a VTK cell type) is one the native walk takes.
bool IsNativeCellType(int vtkType);

/// VTK's interpolation functions (vtkCell::InterpolateFunctions) of the type at parametric
/// coordinates r; weights: NumberOfCellNodes values. derivatives (optional): 3 x size, d/dr row,
/// then d/ds, then d/dt.
void NativeShapeFunctions(
  LinearCellType type, const double r[3], double* weights, double* derivatives = nullptr);

/// The parametric coordinates of x in the cell of the given points (NumberOfCellNodes of them, 3
/// doubles each, VTK's order): Newton's method from the guess in r. False when it does not
/// converge (a degenerate cell); r then holds the last iterate.
bool NativeParametricCoordinates(
  LinearCellType type, const double* const* points, const double x[3], double r[3]);

/// The interpolant of a cell of the type with the given corner scalars along the parametric path
/// r_a(x) = path[a][0] + path[a][1] x + path[a][2] x^2, as poly[0] + poly[1] x + ... + poly[6] x^6.
void NativeScalarAlongPath(
  LinearCellType type, const double* cornerScalars, const double path[3][3], double poly[7]);

/// A bound of |p''| on [0, 1] for p = poly[0] + ... + poly[6] x^6: exact for a cubic.
double SecondDerivativeBound(const double poly[7]);

/// A bound of the second derivative's magnitude on [0, 1] of the interpolant along the path (as
/// in NativeScalarAlongPath), from the interpolant's coefficients and the path's alone: looser
/// than SecondDerivativeBound of the path polynomial, and far cheaper.
double PathCurvatureBound(
  LinearCellType type, const double* cornerScalars, const double path[3][3]);

/// How far (in parametric units, per coordinate) a curved cell's path may bow at a segment's
/// middle before the segment is halved.
constexpr double kBowLimit = 1.0 / 32.0;

/// A borrowed mesh in VTK's layout: Types[c], and the point ids of cell c at
/// Connectivity[Offsets[c]] .. Connectivity[Offsets[c + 1]).
struct NativeMeshView
{
  std::int64_t NumberOfPoints = 0;
  const double* Points = nullptr; ///< 3 per point
  std::int64_t NumberOfCells = 0;
  const std::uint8_t* Types = nullptr;
  const std::int64_t* Offsets = nullptr; ///< NumberOfCells + 1
  const std::int64_t* Connectivity = nullptr;
};

class NativeCellWalk
{
public:
  /// Packs the mesh and matches its faces, and forgets the scalars (set them next). Returns an
  /// error message (empty on success): a cell type
  /// the walk does not take, a point id out of range, a mesh beyond the limits.
  std::string SetMesh(const NativeMeshView& mesh);
  /// One scalar per point, copied; nullptr: none (everything transparent).
  void SetPointScalars(const double* scalars);
  /// One scalar per cell, constant in it; overrides the point scalars. Copied.
  void SetCellScalars(const double* scalars);
  void SetTransferFunction(const TransferFunction& tf);
  void SetBlend(const BlendSettings& blend) { this->Blend = blend; }
  void SetIntegrationMode(IntegrationMode mode) { this->Mode = mode; }
  void SetBackground(double r, double g, double b);
  void SetTerminationAlpha(double a) { this->TerminationAlpha = a; }
  /// The piecewise-linear replacement's tolerance, a fraction of the scalar range (default 1e-3).
  void SetTolerance(double tolerance) { this->Tolerance = tolerance; }
  /// Per-pixel far limits, as uvr::CellWalkRayCaster::SetPixelFarLimits. Not copied.
  void SetPixelFarLimits(const float* distancesOrNull) { this->FarLimits = distancesOrNull; }
  /// Once per frame: the rays and the boundary faces' bins. False for a singular view.
  bool SetView(const SampleView& view);
  /// As uvr::CellWalkRayCaster::DistanceOfDepth.
  double DistanceOfDepth(int i, int j, double z) const;
  int GetWidth() const { return this->Width; }
  int GetHeight() const { return this->Height; }

  /// Renders pixels i in [x0, x1), j in [y0, y1) (see uvr::CellWalkRayCaster::RenderRows for the
  /// layout); changes no member, so threads may render disjoint tiles concurrently.
  RayCastStats RenderTile(int x0, int x1, int y0, int y1, float* image) const;
  /// One pixel's premultiplied volume RGBA.
  RGBA CastPixel(int i, int j, RayCastStats* stats = nullptr) const;

  std::int64_t GetNumberOfCells() const { return static_cast<std::int64_t>(this->Cells.size()); }
  std::size_t GetNumberOfBoundaryFaces() const { return this->BoundaryFaces.size(); }
  /// Faces shared by more than two cells (kept as boundary faces).
  std::int64_t GetNumberOfNonManifoldFaces() const { return this->NonManifoldFaces; }
  /// Unshared quadrilaterals linked to the two unshared triangles that cover them from the other
  /// side (blocks glued without merging their faces: walked through, not re-entered).
  std::size_t GetNumberOfGluedFaces() const { return this->FaceLinks.size() / 3; }
  /// Faces on the two sides of unmerged seams (points of equal coordinates, not shared), matched
  /// as if their points were merged: two a seam face.
  std::int64_t GetNumberOfJoinedSeamFaces() const { return this->JoinedSeamFaces; }
  /// Bytes of the walk's state: packed cells, points, neighbours, boundary faces and bins.
  std::size_t GetMemoryBytes() const;

private:
  struct WalkRay;
  struct Hit;
  /// Pixel (i, j)'s ray; false outside the view.
  void MakeRay(int i, int j, WalkRay& ray) const;
  template <class Sink>
  void Walk(const WalkRay& ray, RayCastStats& stats, Sink& sink) const;
  /// A crossing of a face: the ray's t and the face's own coordinates there, in its canonical
  /// order (the same from both cells that share it); U and V NaN where it is handed to an affine
  /// cell as the ray's point at T.
  struct FaceHit
  {
    double T;
    double U;
    double V;
  };
  /// One end of a cell segment: t, the parametric coordinates (a guess unless Exact).
  struct SegmentEnd
  {
    double T = 0.0;
    double R[3] = { 0.0, 0.0, 0.0 };
    bool Exact = false;
  };
  /// A cell's corners seen from the ray: per local corner its two coordinates across the ray and
  /// its distance along it.
  struct CellProjection
  {
    double Q[8][3];
    /// Per corner, on which sides of the ray it lies beyond the ray's margin (1: +E1, 2: +E2,
    /// 4: -E1, 8: -E2): a face whose corners share a side is not crossed.
    unsigned Sides[8];
  };
  void ProjectCorner(
    const WalkRay& ray, std::int64_t cell, int k, CellProjection& projection) const;
  void ProjectCell(const WalkRay& ray, std::int64_t cell, CellProjection& projection) const;
  /// The crossings of the ray with local face `face` of `cell` (at most 2), in increasing t, from
  /// the projection of (at least) the face's corners.
  int IntersectFace(
    const CellProjection& projection, std::int64_t cell, int face, FaceHit hits[2]) const;
  /// IntersectFace of a face of N corners in the canonical order `order` (3 bits a corner).
  template <int N>
  static int IntersectCorners(
    const CellProjection& projection, std::uint16_t order, FaceHit hits[2]);
  /// The curved step's face tests in a cell of type T entered by `face`: the corners projected,
  /// then consider(f, hits, count) for each face but `face` that the ray may cross.
  template <LinearCellType T, class Consider>
  void CurvedCrossings(const WalkRay& ray, std::int64_t cell, int face, CellProjection& projection,
    Consider& consider) const;
  /// Whether the walk steps cell c as affine (AffineStep: an affine cell with an inverse), and so
  /// enters it at the ray's point rather than at the face's coordinates.
  bool TakesRayPoint(std::size_t c) const;
  /// Cell c's parametric point (a pyramid's: collapsed) of the ray's point at t, by its inverse.
  void RayPointParametric(const WalkRay& ray, std::size_t c, double t, double r[3]) const;
  /// The crossing of face slot % 8 of cell slot / 8 nearest to t, if nearer than `gap` (which it
  /// then updates): true when `nearest` was replaced.
  bool NearestCrossing(
    const WalkRay& ray, std::int64_t slot, double t, double& gap, FaceHit& nearest) const;
  /// The face coordinates of a crossing handed over as the ray's point (U, V NaN), where a cell
  /// that needs them (a curved one, or an affine one whose step found no exit) is entered.
  void RecoverFaceCoordinates(const WalkRay& ray, std::int64_t cell, int face, FaceHit& in) const;
  /// IntersectFace of face slot % 8 of cell slot / 8, its corners projected first.
  int CrossFace(
    const WalkRay& ray, std::int64_t slot, CellProjection& projection, FaceHit hits[2]) const;
  /// The cell's parametric coordinates of the face point (u, v); false where that is only a guess
  /// (a pyramid's triangles).
  template <LinearCellType T>
  bool FaceParametric(std::int64_t cell, int face, double u, double v, double r[3]) const;
  /// The normal of local face `face` of `cell` (Newell's, over its corners) turned away from the
  /// cell's centroid: a ray against it enters the cell there.
  void OutwardNormal(std::int64_t cell, int face, double out[3]) const;
  /// Per boundary point that shares its exact coordinates with a smaller id, that id (pairs
  /// sorted by the first).
  using PointJoin = std::vector<std::pair<std::int32_t, std::int32_t>>;
  /// Matches the boundary faces again with the points of exactly equal coordinates joined (the
  /// two sides of unmerged seams), and drops those it matches from the boundary faces; returns
  /// the join.
  PointJoin JoinSeams();
  /// A face by its sorted point ids (a triangle's fourth is -1), for matching.
  struct FaceKey
  {
    std::array<std::int32_t, 4> Ids;
    std::int64_t Slot; ///< 8 * cell + face
    static bool Before(const FaceKey& a, const FaceKey& b)
    {
      return a.Ids < b.Ids || (a.Ids == b.Ids && a.Slot < b.Slot);
    }
  };
  /// The boundary faces by their ids joined through `join`, sorted by FaceKey::Before.
  std::vector<FaceKey> BoundaryKeys(const PointJoin& join) const;
  /// Links the unshared quadrilaterals among the boundary faces to the two unshared triangles
  /// that cover them from the other side (their points matched through `join`: blocks glued
  /// without merging too), and drops them from the boundary faces.
  void LinkGluedFaces(const PointJoin& join);
  /// The point ids of face slot % 8 of cell slot / 8 in its canonical order; returns how many.
  int CanonicalIds(std::int64_t slot, std::int32_t ids[4]) const;
  /// Across a linked face (FaceLinks[link]), left at `out`: the cell, face and crossing where
  /// the ray goes on; false where it crosses none of them (rounding at a grazing angle).
  bool CrossLink(const WalkRay& ray, std::int32_t link, const FaceHit& out, std::int64_t& cell,
    int& face, FaceHit& in) const;
  /// A cell's corners and corner scalars gathered for its samples, and its centre's inverse
  /// Jacobian (row-major; nullptr when singular) for Newton's method.
  struct CellSamples
  {
    const double* P[8];
    double S[8];
    const double* Inverse;
    bool Collapsed;        ///< a pyramid whose Inverse is that of its affine collapsed coordinates
    mutable double Extent; ///< the cell's size (for Newton's residual), once needed; -1 before
  };
  /// The corners' scalars; their points too unless `points` is false (the cell of type T).
  template <LinearCellType T>
  void PrepareSamples(std::int64_t cell, CellSamples& samples, bool points = true) const;
  /// The scalar at t of the ray in the cell; r carries the parametric guess and result (taken as
  /// it is when exact).
  template <LinearCellType T>
  double SampleScalar(
    const CellSamples& samples, const WalkRay& ray, double t, double r[3], bool exact) const;
  /// A step through an affine cell of type T (a pyramid: on a parallelogram) with a centre
  /// inverse, entered at `in`
  /// by `face`: its exit (from its face functions) and, when `integrate`, its segment handed to
  /// the sink. Returns 1 when the sink stops the ray, 0 otherwise, -1 when the ray has no exit
  /// (rounding at an edge; the face tests then decide).
  template <LinearCellType T, class Sink>
  int AffineStep(const WalkRay& ray, std::size_t c, int face, const FaceHit& in, bool integrate,
    FaceHit& out, int& exitFace, Sink& sink) const;
  /// The part [t0, t1] of a segment, from parametric point r0 to r1, handed to the sink as the
  /// chords of the interpolant along its path (see the integration above); true when the sink
  /// stops the ray.
  template <LinearCellType T, class Sink>
  bool IntegratePath(const CellSamples& samples, const WalkRay& ray, double t0, double t1,
    const double r0[3], const double r1[3], bool affine, int depth, Sink& sink) const;
  /// The part [a, b] of the segment through the cell from `in` (by `face`) to `out` (by
  /// `exitFace`) handed to the sink as linear pieces; true when the sink stops the ray.
  template <class Sink>
  bool Integrate(const WalkRay& ray, std::int64_t cell, int face, const FaceHit& in, int exitFace,
    const FaceHit& out, double a, double b, Sink& sink) const;
  /// Integrate for a cell of type T (its shape functions and corner counts known when compiling).
  template <LinearCellType T, class Sink>
  bool IntegrateCell(const WalkRay& ray, std::int64_t cell, int face, const FaceHit& in,
    int exitFace, const FaceHit& out, double a, double b, Sink& sink) const;
  void UpdateVisibility();

  /// What a step through a cell reads, in one record (the corners' ids, which
  /// only curved cells and the scalars need, are apart).
  struct CellRecord
  {
    /// The inverse of the Jacobian at the parametric centre, row-major (an affine cell's
    /// everywhere); NaN where singular.
    std::array<double, 9> Inverse;
    /// 8 * cell + face; -1: boundary; -2 - k: linked to the faces of FaceLinks[k].
    std::array<std::int32_t, 6> Neighbors;
    std::array<std::uint16_t, 6> FaceOrders; ///< the canonical corner order, 3 bits each
    float Range = 0.0f;                      ///< the spread of its corners' scalars
    LinearCellType Type = LinearCellType::Tetra;
    /// 0, curved; 1, its isoparametric map is affine; 2, a pyramid with a parallelogram base
    /// (its collapsed coordinates are affine).
    unsigned char Affine = 0;
    /// 0: not finite; 1: some opacity over its scalar range; 2: finite and transparent.
    unsigned char Visible = 0;
  };
  std::vector<CellRecord> Cells;
  std::vector<std::array<std::int32_t, 8>> CellPoints; ///< VTK's order (voxels as hexahedra)
  std::vector<double> Points;                          ///< 3 per point
  std::vector<double> PointScalars;
  std::vector<double> CellScalarValues;
  std::vector<std::int64_t> BoundaryFaces; ///< 8 * cell + face
  std::vector<signed char> BoundaryTurns;  ///< per boundary face: see SetMesh
  /// A glued face: the slots across it (a quadrilateral's two triangles, or a triangle's
  /// quadrilateral and -1); per triangle, the quadrilateral's corners at its own (positions in
  /// their canonical orders, 2 bits each); whether the quadrilateral is a parallelogram.
  struct FaceLink
  {
    std::array<std::int32_t, 2> Across;
    std::array<std::uint8_t, 2> Corners;
    bool Parallelogram;
  };
  std::vector<FaceLink> FaceLinks;
  std::int64_t NonManifoldFaces = 0;
  std::int64_t JoinedSeamFaces = 0;
  double CoordinateScale = 0.0;
  double ScalarSpan = 1.0; ///< of the scalars' finite range, for Tolerance

  TransferFunction TF;
  TransferFunction AbsorptionTF;
  BlendSettings Blend;
  IntegrationMode Mode = IntegrationMode::Exact;
  double Background[3] = { 0.0, 0.0, 0.0 };
  double TerminationAlpha = 0.995;
  double Tolerance = 1e-3;
  const float* FarLimits = nullptr;

  std::optional<PixelRays> Rays;
  int Width = 0;
  int Height = 0;
  ScreenBins Bins; ///< the boundary faces by pixel footprint
};
}

#endif
