#include "uvrExactPredicates.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <vector>

namespace uvr
{
namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

Point ToPoint(const double p[3])
{
  return Point(p[0], p[1], p[2]);
}

// Triangles (v,a,b) and (v,c,d) sharing only v: exact constructions tell "just v" from more.
bool MeetOnlyAt(const double* v, const double* a, const double* b, const double* c, const double* d)
{
  using EK = CGAL::Exact_predicates_exact_constructions_kernel;
  const auto P = [](const double* p) { return EK::Point_3(p[0], p[1], p[2]); };
  const EK::Triangle_3 t(P(v), P(a), P(b)), u(P(v), P(c), P(d));
  const auto result = CGAL::intersection(t, u);
  if (!result)
  {
    return true;
  }
  const EK::Point_3* point = boost::get<EK::Point_3>(&*result);
  return point && *point == P(v);
}
}

int Orient3D(const double a[3], const double b[3], const double c[3], const double d[3])
{
  // CGAL's orientation(p,q,r,s) is POSITIVE exactly when det(q-p, r-p, s-p) > 0
  // (checked against the unit tet in TestCellSplit).
  const CGAL::Orientation o = CGAL::orientation(ToPoint(a), ToPoint(b), ToPoint(c), ToPoint(d));
  return o == CGAL::POSITIVE ? 1 : (o == CGAL::NEGATIVE ? -1 : 0);
}

bool Collinear(const double a[3], const double b[3], const double c[3])
{
  return CGAL::collinear(ToPoint(a), ToPoint(b), ToPoint(c));
}

double SignedTetVolume(const double a[3], const double b[3], const double c[3], const double d[3])
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0])) /
    6.0;
}

bool TriangleSurfaceSelfIntersects(
  const double* points, const std::int64_t* triangles, std::int64_t n)
{
  const auto P = [&](std::int64_t t, int k) { return points + 3 * triangles[3 * t + k]; };
  std::vector<std::array<double, 6>> boxes(static_cast<std::size_t>(n));
  for (std::int64_t t = 0; t < n; ++t)
  {
    if (Collinear(P(t, 0), P(t, 1), P(t, 2)))
    {
      return true;
    }
    for (int d = 0; d < 3; ++d)
    {
      boxes[t][d] = std::min({ P(t, 0)[d], P(t, 1)[d], P(t, 2)[d] });
      boxes[t][d + 3] = std::max({ P(t, 0)[d], P(t, 1)[d], P(t, 2)[d] });
    }
  }
  for (std::int64_t s = 0; s < n; ++s)
  {
    for (std::int64_t t = s + 1; t < n; ++t)
    {
      bool apart = false;
      for (int d = 0; d < 3 && !apart; ++d)
      {
        apart = boxes[s][d + 3] < boxes[t][d] || boxes[t][d + 3] < boxes[s][d];
      }
      if (apart)
      {
        continue;
      }
      // Which vertices of t are shared with s, by id.
      int sharedS[3], sharedT[3], shared = 0;
      for (int i = 0; i < 3; ++i)
      {
        for (int j = 0; j < 3; ++j)
        {
          if (triangles[3 * s + i] == triangles[3 * t + j])
          {
            sharedS[shared] = i;
            sharedT[shared] = j;
            ++shared;
          }
        }
      }
      if (shared == 0)
      {
        const Kernel::Triangle_3 a(ToPoint(P(s, 0)), ToPoint(P(s, 1)), ToPoint(P(s, 2)));
        const Kernel::Triangle_3 b(ToPoint(P(t, 0)), ToPoint(P(t, 1)), ToPoint(P(t, 2)));
        if (CGAL::do_intersect(a, b))
        {
          return true;
        }
      }
      else if (shared == 1)
      {
        const int i = sharedS[0], j = sharedT[0];
        if (!MeetOnlyAt(
              P(s, i), P(s, (i + 1) % 3), P(s, (i + 2) % 3), P(t, (j + 1) % 3), P(t, (j + 2) % 3)))
        {
          return true;
        }
      }
      else if (shared == 2)
      {
        // Two planes meet in the shared edge's line only, so only folding flat onto each other
        // overlaps.
        const int oppositeS = 3 - sharedS[0] - sharedS[1], oppositeT = 3 - sharedT[0] - sharedT[1];
        const Point e0 = ToPoint(P(s, sharedS[0])), e1 = ToPoint(P(s, sharedS[1]));
        const Point c = ToPoint(P(s, oppositeS)), d = ToPoint(P(t, oppositeT));
        if (CGAL::orientation(e0, e1, c, d) == CGAL::COPLANAR &&
          CGAL::coplanar_orientation(e0, e1, c, d) == CGAL::POSITIVE)
        {
          return true;
        }
      }
      else
      {
        return true; // the same triangle twice
      }
    }
  }
  return false;
}
}
