#include "uvrTetProjection.h"

#include <cmath>

namespace uvr
{
namespace
{
constexpr double kSnapLimit = 1073741824.0; // 2^30

std::int64_t OrientValue(const std::int64_t a[2], const std::int64_t b[2], const std::int64_t c[2])
{
  // |differences| < 2^31, so each product < 2^62 and their difference fits in 64 bits.
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

int Sign(std::int64_t v)
{
  return (v > 0) - (v < 0);
}

ProjectedTriangleVertex Silhouette(const ProjectedTetVertex& v, const std::int64_t q[2])
{
  ProjectedTriangleVertex o;
  o.X = q[0] / kSnapResolution;
  o.Y = q[1] / kSnapResolution;
  o.FrontDepth = o.BackDepth = v.Depth;
  o.FrontScalar = o.BackScalar = v.Scalar;
  o.FrontW = o.BackW = v.W;
  return o;
}

// The thick vertex from its two ends (depth, scalar, w), ordered by depth.
ProjectedTriangleVertex Thick(
  double x, double y, double d0, double s0, double w0, double d1, double s1, double w1)
{
  ProjectedTriangleVertex o;
  o.X = x;
  o.Y = y;
  if (d1 < d0)
  {
    o.FrontDepth = d1, o.FrontScalar = s1, o.FrontW = w1;
    o.BackDepth = d0, o.BackScalar = s0, o.BackW = w0;
  }
  else
  {
    o.FrontDepth = d0, o.FrontScalar = s0, o.FrontW = w0;
    o.BackDepth = d1, o.BackScalar = s1, o.BackW = w1;
  }
  return o;
}

// The 3D point of edge (a, b) that projects at screen parameter alpha along the projected edge.
void PointOnEdge(const ProjectedTetVertex& a, const ProjectedTetVertex& b, double alpha,
  double& depth, double& scalar, double& w)
{
  // Clip coordinates are affine in 3D; screen = clip.xy / w, so the 3D parameter is
  // t = alpha w_a / ((1 - alpha) w_b + alpha w_a).
  const double den = (1.0 - alpha) * b.W + alpha * a.W;
  const double t = den > 0.0 ? alpha * a.W / den : alpha;
  depth = a.Depth + t * (b.Depth - a.Depth);
  scalar = a.Scalar + t * (b.Scalar - a.Scalar);
  w = a.W + t * (b.W - a.W);
}
}

int Orient2D(const std::int64_t a[2], const std::int64_t b[2], const std::int64_t c[2])
{
  return Sign(OrientValue(a, b, c));
}

void ProjectTetrahedron(const ProjectedTetVertex v[4], TetProjection& out)
{
  out.Kind = TetProjection::Empty;
  out.NumberOfTriangles = 0;
  out.ThickVertex = -1;

  std::int64_t q[4][2];
  for (int i = 0; i < 4; ++i)
  {
    const double x = v[i].X * kSnapResolution;
    const double y = v[i].Y * kSnapResolution;
    if (!(std::abs(x) < kSnapLimit && std::abs(y) < kSnapLimit) || !(v[i].W > 0.0))
    {
      return;
    }
    q[i][0] = static_cast<std::int64_t>(std::llround(x));
    q[i][1] = static_cast<std::int64_t>(std::llround(y));
  }

  // Class 1 (and its degenerate forms): vertex p in the closed triangle of the others.
  constexpr int others[4][3] = { { 1, 2, 3 }, { 0, 2, 3 }, { 0, 1, 3 }, { 0, 1, 2 } };
  for (int p = 0; p < 4; ++p)
  {
    int ia = others[p][0], ib = others[p][1], ic = others[p][2];
    std::int64_t d = OrientValue(q[ia], q[ib], q[ic]);
    if (d == 0)
    {
      continue;
    }
    if (d < 0)
    {
      // Counter-clockwise (a, b, c) makes every output triangle counter-clockwise.
      const int t = ib;
      ib = ic;
      ic = t;
      d = -d;
    }
    const std::int64_t oab = OrientValue(q[ia], q[ib], q[p]); // area of (p, a, b)
    const std::int64_t obc = OrientValue(q[ib], q[ic], q[p]);
    const std::int64_t oca = OrientValue(q[ic], q[ia], q[p]);
    if (oab < 0 || obc < 0 || oca < 0)
    {
      continue;
    }
    // Screen barycentrics of p in (a, b, c); the 3D point of face abc behind/in front of p has
    // barycentrics proportional to lambda_i / w_i.
    const double la = static_cast<double>(obc) / static_cast<double>(d);
    const double lb = static_cast<double>(oca) / static_cast<double>(d);
    const double lc = static_cast<double>(oab) / static_cast<double>(d);
    const double ma = la / v[ia].W, mb = lb / v[ib].W, mc = lc / v[ic].W;
    const double sum = ma + mb + mc;
    const double depth = (ma * v[ia].Depth + mb * v[ib].Depth + mc * v[ic].Depth) / sum;
    const double scalar = (ma * v[ia].Scalar + mb * v[ib].Scalar + mc * v[ic].Scalar) / sum;
    const double w = 1.0 / sum;
    const ProjectedTriangleVertex thick = Thick(q[p][0] / kSnapResolution,
      q[p][1] / kSnapResolution, v[p].Depth, v[p].Scalar, v[p].W, depth, scalar, w);
    const ProjectedTriangleVertex sa = Silhouette(v[ia], q[ia]);
    const ProjectedTriangleVertex sb = Silhouette(v[ib], q[ib]);
    const ProjectedTriangleVertex sc = Silhouette(v[ic], q[ic]);
    const ProjectedTriangleVertex* fans[3][2] = { { &sa, &sb }, { &sb, &sc }, { &sc, &sa } };
    const int fanCorners[3][2] = { { ia, ib }, { ib, ic }, { ic, ia } };
    const std::int64_t areas[3] = { oab, obc, oca };
    int n = 0;
    for (int k = 0; k < 3; ++k)
    {
      if (areas[k] > 0)
      {
        out.Vertices[3 * n] = thick;
        out.Vertices[3 * n + 1] = *fans[k][0];
        out.Vertices[3 * n + 2] = *fans[k][1];
        out.Corners[3 * n] = 4;
        out.Corners[3 * n + 1] = static_cast<std::uint8_t>(fanCorners[k][0]);
        out.Corners[3 * n + 2] = static_cast<std::uint8_t>(fanCorners[k][1]);
        ++n;
      }
    }
    out.Thick = thick;
    out.Kind = TetProjection::Class1;
    out.NumberOfTriangles = n;
    out.ThickVertex = p;
    return;
  }

  // Class 2: the projections are in strictly convex position; find the crossing diagonals.
  constexpr int pairs[3][4] = { { 0, 1, 2, 3 }, { 0, 2, 1, 3 }, { 0, 3, 1, 2 } };
  for (const auto& pr : pairs)
  {
    const int a = pr[0], b = pr[1];
    int c = pr[2], d = pr[3];
    const std::int64_t abc = OrientValue(q[a], q[b], q[c]);
    const std::int64_t abd = OrientValue(q[a], q[b], q[d]);
    const std::int64_t cda = OrientValue(q[c], q[d], q[a]);
    const std::int64_t cdb = OrientValue(q[c], q[d], q[b]);
    if (!(Sign(abc) * Sign(abd) < 0 && Sign(cda) * Sign(cdb) < 0))
    {
      continue;
    }
    const double alpha =
      static_cast<double>(cda) / (static_cast<double>(cda) - static_cast<double>(cdb));
    const double beta =
      static_cast<double>(abc) / (static_cast<double>(abc) - static_cast<double>(abd));
    const double x = (q[a][0] + alpha * (q[b][0] - q[a][0])) / kSnapResolution;
    const double y = (q[a][1] + alpha * (q[b][1] - q[a][1])) / kSnapResolution;
    double d0, s0, w0, d1, s1, w1;
    PointOnEdge(v[a], v[b], alpha, d0, s0, w0);
    PointOnEdge(v[c], v[d], beta, d1, s1, w1);
    const ProjectedTriangleVertex thick = Thick(x, y, d0, s0, w0, d1, s1, w1);
    // Hull order a, c, b, d; counter-clockwise when (a, c, b) is.
    if (OrientValue(q[a], q[c], q[b]) < 0)
    {
      const int t = c;
      c = d;
      d = t;
    }
    const int ring[4] = { a, c, b, d };
    out.Thick = thick;
    for (int k = 0; k < 4; ++k)
    {
      out.Corners[3 * k] = 4;
      out.Corners[3 * k + 1] = static_cast<std::uint8_t>(ring[k]);
      out.Corners[3 * k + 2] = static_cast<std::uint8_t>(ring[(k + 1) % 4]);
      out.Vertices[3 * k] = thick;
      out.Vertices[3 * k + 1] = Silhouette(v[ring[k]], q[ring[k]]);
      out.Vertices[3 * k + 2] = Silhouette(v[ring[(k + 1) % 4]], q[ring[(k + 1) % 4]]);
    }
    out.Kind = TetProjection::Class2;
    out.NumberOfTriangles = 4;
    return;
  }
  // Zero projected area (all four projections collinear, or coincident).
}
}
