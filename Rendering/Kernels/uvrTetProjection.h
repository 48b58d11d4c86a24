// uvrTetProjection: Shirley and Tuchman's projected tetrahedra (VVS 1990): one tetrahedron's
// silhouette as 1 to 4 screen triangles whose vertices carry the ray segment through the tet.
//
// Input: the 4 projected vertices, each with its screen position (X, Y), its homogeneous
// weight W (the clip-space w: 1 for a parallel projection, the view depth for a perspective
// one; > 0), its view depth (distance along the viewing axis) and its scalar.
// Output: triangles fanned about one "thick" vertex. Each output vertex carries the entry
// (front) and exit (back) depth and scalar of the ray through it; silhouette vertices have
// zero thickness, the thick vertex has both ends. Every attribute is linear in 3D over each
// output triangle's front and back surfaces, so a caller that interpolates them
// perspective-correctly (with the front and back surfaces' own W) gets exact segments.
//
// Classes (decided with exact orientation predicates on the positions snapped to a grid of
// 1/kSnapResolution units, so the decision is consistent and never contradicts itself):
// - class 1: one vertex inside the triangle of the other three: 3 triangles about it, its
//   other end on the opposite face;
// - class 2: two projected edges cross: 4 triangles about the crossing, whose ends lie on
//   the two edges;
// - degenerate: a vertex on an edge of the others' triangle gives 2 triangles, two
//   coincident projections 1; a tet seen edge-on (projected area zero) gives none.
// Positions are meant in pixels (snapping to 1/256 pixel is invisible); |X|, |Y| must stay
// below 2^30 / kSnapResolution, else the tet is rejected (0 triangles).
// vtkMPVOProjectedTetrahedraMapper's geometry shader (ProjectionMethod SHIRLEY_TUCHMAN) applies
// the same rules on the GPU, in doubles; this kernel is where they are unit-tested.
#ifndef uvrTetProjection_h
#define uvrTetProjection_h

#include <cstdint>

namespace uvr
{
struct ProjectedTetVertex
{
  double X = 0.0;
  double Y = 0.0;
  double W = 1.0;     ///< clip-space w, > 0
  double Depth = 0.0; ///< view depth (any affine function of 3D position works)
  double Scalar = 0.0;
};

struct ProjectedTriangleVertex
{
  double X = 0.0;
  double Y = 0.0;
  double FrontDepth = 0.0;
  double BackDepth = 0.0;
  double FrontScalar = 0.0;
  double BackScalar = 0.0;
  double FrontW =
    1.0; ///< clip-space w of the front and back points (for perspective-correct interpolation)
  double BackW = 1.0;
};

struct TetProjection
{
  enum Class : std::uint8_t
  {
    Empty = 0,  ///< zero projected area (or rejected): no triangles
    Class1 = 1, ///< a vertex inside (or on the boundary of) the others' triangle
    Class2 = 2  ///< two projected edges cross
  };
  Class Kind = Empty;
  int NumberOfTriangles = 0;
  /// Local vertex (0-3) that is thick in class 1; -1 in class 2 (the crossing) or Empty.
  int ThickVertex = -1;
  /// Triangles: Vertices[3 t + k]; the first vertex of each triangle is the thick one.
  /// All triangles wind the same way on screen.
  ProjectedTriangleVertex Vertices[12];
  /// Which vertex each of Vertices[] is: 0-3 a tet vertex at its own depth (a silhouette
  /// vertex), 4 the thick vertex. Lets a caller share 5 vertices per tet through an index buffer.
  std::uint8_t Corners[12];
  /// The thick vertex (the same as every Vertices[3 t]).
  ProjectedTriangleVertex Thick;
};

constexpr double kSnapResolution = 256.0;

/// Classifies and splits one projected tetrahedron.
void ProjectTetrahedron(const ProjectedTetVertex v[4], TetProjection& out);

/// Exact sign (-1, 0, 1) of the orientation of a, b, c (counter-clockwise positive) on
/// integer coordinates with |value| < 2^30.
int Orient2D(const std::int64_t a[2], const std::int64_t b[2], const std::int64_t c[2]);
}

#endif
