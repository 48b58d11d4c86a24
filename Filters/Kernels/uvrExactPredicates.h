// uvrExactPredicates: exact geometric signs for the decomposition kernels.
// Backed by CGAL's filtered exact predicates so that "zero" means exactly coplanar or collinear,
// never "small"; the inputs are taken as exact doubles.
#ifndef uvrExactPredicates_h
#define uvrExactPredicates_h

#include <cstdint>

namespace uvr
{
/// Sign of det(b-a, c-a, d-a): +1 for a positively oriented tet (uvrTetMesh.h convention),
/// -1 for an inverted one, 0 when the four points are exactly coplanar.
int Orient3D(const double a[3], const double b[3], const double c[3], const double d[3]);

/// True when the three points are exactly collinear (a zero-area triangle, coincident points
/// included).
bool Collinear(const double a[3], const double b[3], const double c[3]);

/// det(b-a, c-a, d-a) / 6 in plain floating point, for volume sums (not for signs).
double SignedTetVolume(const double a[3], const double b[3], const double c[3], const double d[3]);

/// True when two triangles of the surface (3 point ids each) meet anywhere other than in the
/// vertices or the edge they share by id, or when a triangle has zero area. Exact; O(n^2) after a
/// bounding-box test, meant for the surface of one cell or polyhedron.
bool TriangleSurfaceSelfIntersects(
  const double* points, const std::int64_t* triangles, std::int64_t n);
}

#endif
