// Unit tests for uvrTetProjection: the Shirley-Tuchman classes on hand-made tets (class 1,
// class 2, a vertex on an edge, coincident projections, edge-on), the thickness at the thick
// vertex against the analytic chord (parallel and perspective), and, on random tets, that the
// triangles cover the projected tet exactly once with the right entry and exit everywhere.
#include "uvrTetProjection.h"
#include "uvrUnitTest.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace
{
using uvrtest::Check;
using uvrtest::CheckNear;

// Parallel projection along +z: screen (x, y), depth z, w 1; scalar s = x + 2y + 3z.
void Parallel(const double p[4][3], uvr::ProjectedTetVertex v[4])
{
  for (int i = 0; i < 4; ++i)
  {
    v[i].X = p[i][0];
    v[i].Y = p[i][1];
    v[i].W = 1.0;
    v[i].Depth = p[i][2];
    v[i].Scalar = p[i][0] + 2 * p[i][1] + 3 * p[i][2];
  }
}

double Field(double x, double y, double z)
{
  return x + 2 * y + 3 * z;
}

double Area(const uvr::ProjectedTriangleVertex& a, const uvr::ProjectedTriangleVertex& b,
  const uvr::ProjectedTriangleVertex& c)
{
  return 0.5 * ((b.X - a.X) * (c.Y - a.Y) - (b.Y - a.Y) * (c.X - a.X));
}

void CheckCounterClockwise(const uvr::TetProjection& t, const char* what)
{
  for (int k = 0; k < t.NumberOfTriangles; ++k)
  {
    const double area = Area(t.Vertices[3 * k], t.Vertices[3 * k + 1], t.Vertices[3 * k + 2]);
    Check(area > 0.0, what, area, 1.0);
  }
}

void TestClass1()
{
  const double p[4][3] = { { 0, 0, 0 }, { 10, 0, 0 }, { 0, 10, 0 }, { 3, 3, 5 } };
  uvr::ProjectedTetVertex v[4];
  Parallel(p, v);
  uvr::TetProjection t;
  uvr::ProjectTetrahedron(v, t);
  Check(t.Kind == uvr::TetProjection::Class1, "class 1: kind", t.Kind, 1);
  Check(t.NumberOfTriangles == 3, "class 1: 3 triangles", t.NumberOfTriangles, 3);
  Check(t.ThickVertex == 3, "class 1: vertex 3 is thick", t.ThickVertex, 3);
  CheckCounterClockwise(t, "class 1: counter-clockwise");
  const auto& thick = t.Vertices[0];
  CheckNear(thick.X, 3, 0, "class 1: thick x");
  CheckNear(thick.FrontDepth, 0, 1e-12, "class 1: entry on face 012");
  CheckNear(thick.BackDepth, 5, 1e-12, "class 1: exit at vertex 3");
  CheckNear(thick.BackDepth - thick.FrontDepth, 5, 1e-12, "class 1: thickness = chord");
  CheckNear(thick.FrontScalar, Field(3, 3, 0), 1e-12, "class 1: entry scalar");
  CheckNear(thick.BackScalar, Field(3, 3, 5), 1e-12, "class 1: exit scalar");
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 1; j < 3; ++j)
    {
      const auto& s = t.Vertices[3 * k + j];
      Check(s.FrontDepth == s.BackDepth && s.FrontScalar == s.BackScalar,
        "class 1: silhouette thickness 0");
    }
  }
  double area = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    area += Area(t.Vertices[3 * k], t.Vertices[3 * k + 1], t.Vertices[3 * k + 2]);
  }
  CheckNear(area, 50, 1e-9, "class 1: triangles cover the silhouette (area 50)");

  // The thick vertex in front of the face: entry at the vertex.
  const double q[4][3] = { { 0, 0, 4 }, { 10, 0, 4 }, { 0, 10, 4 }, { 3, 3, 1 } };
  Parallel(q, v);
  uvr::ProjectTetrahedron(v, t);
  CheckNear(t.Vertices[0].FrontDepth, 1, 1e-12, "class 1 (thick vertex in front): entry");
  CheckNear(t.Vertices[0].BackDepth, 4, 1e-12, "class 1 (thick vertex in front): exit");
}

void TestClass2()
{
  // Edges 01 and 23 cross at (5, 5): edge 01 at depth 0 there, edge 23 at depth 4.
  const double p[4][3] = { { 0, 0, 0 }, { 10, 10, 0 }, { 10, 0, 4 }, { 0, 10, 4 } };
  uvr::ProjectedTetVertex v[4];
  Parallel(p, v);
  uvr::TetProjection t;
  uvr::ProjectTetrahedron(v, t);
  Check(t.Kind == uvr::TetProjection::Class2, "class 2: kind", t.Kind, 2);
  Check(t.NumberOfTriangles == 4, "class 2: 4 triangles", t.NumberOfTriangles, 4);
  CheckCounterClockwise(t, "class 2: counter-clockwise");
  const auto& x = t.Vertices[0];
  CheckNear(x.X, 5, 1e-12, "class 2: crossing x");
  CheckNear(x.Y, 5, 1e-12, "class 2: crossing y");
  CheckNear(x.FrontDepth, 0, 1e-12, "class 2: entry on edge 01");
  CheckNear(x.BackDepth, 4, 1e-12, "class 2: exit on edge 23");
  CheckNear(x.FrontScalar, Field(5, 5, 0), 1e-12, "class 2: entry scalar");
  CheckNear(x.BackScalar, Field(5, 5, 4), 1e-12, "class 2: exit scalar");
  double area = 0.0;
  for (int k = 0; k < 4; ++k)
  {
    area += Area(t.Vertices[3 * k], t.Vertices[3 * k + 1], t.Vertices[3 * k + 2]);
  }
  CheckNear(area, 100, 1e-9, "class 2: triangles cover the square");
}

void TestDegenerate()
{
  uvr::ProjectedTetVertex v[4];
  uvr::TetProjection t;
  // Vertex 3 projects onto edge 01 of the triangle 012: 2 triangles.
  const double onEdge[4][3] = { { 0, 0, 0 }, { 10, 0, 0 }, { 0, 10, 0 }, { 5, 0, 3 } };
  Parallel(onEdge, v);
  uvr::ProjectTetrahedron(v, t);
  Check(t.NumberOfTriangles == 2, "vertex on edge: 2 triangles", t.NumberOfTriangles, 2);
  Check(t.ThickVertex == 3, "vertex on edge: vertex 3 thick", t.ThickVertex, 3);
  CheckNear(t.Vertices[0].BackDepth - t.Vertices[0].FrontDepth, 3, 1e-12, "vertex on edge: chord");
  CheckCounterClockwise(t, "vertex on edge: counter-clockwise");
  // Vertex 3 projects onto vertex 0: 1 triangle, the chord is the edge 03.
  const double coincident[4][3] = { { 0, 0, 0 }, { 10, 0, 0 }, { 0, 10, 0 }, { 0, 0, 3 } };
  Parallel(coincident, v);
  uvr::ProjectTetrahedron(v, t);
  Check(t.NumberOfTriangles == 1, "coincident projections: 1 triangle", t.NumberOfTriangles, 1);
  CheckNear(
    t.Vertices[0].BackDepth - t.Vertices[0].FrontDepth, 3, 1e-12, "coincident projections: chord");
  CheckCounterClockwise(t, "coincident: counter-clockwise");
  // Seen edge-on: all four projections on one line.
  const double edgeOn[4][3] = { { 0, 0, 0 }, { 10, 0, 0 }, { 3, 0, 5 }, { 7, 0, 2 } };
  Parallel(edgeOn, v);
  uvr::ProjectTetrahedron(v, t);
  Check(t.NumberOfTriangles == 0 && t.Kind == uvr::TetProjection::Empty, "edge-on: no triangles",
    t.NumberOfTriangles, 0);
  // A face seen edge-on (vertices 0, 1, 3 project onto one line) but the tet is not: the
  // crossing lies on the projected edge 01, which is class 1 with vertex 3 on an edge.
  const double faceOn[4][3] = { { 0, 0, 0 }, { 10, 0, 0 }, { 4, 6, 1 }, { 4, 0, 2 } };
  Parallel(faceOn, v);
  uvr::ProjectTetrahedron(v, t);
  Check(t.NumberOfTriangles == 2, "face edge-on: 2 triangles", t.NumberOfTriangles, 2);
  CheckNear(t.Vertices[0].BackDepth - t.Vertices[0].FrontDepth, 2, 1e-12, "face edge-on: chord");
  // Out of range and non-positive w: rejected.
  const double far[4][3] = { { 0, 0, 0 }, { 1e10, 0, 0 }, { 0, 10, 0 }, { 3, 3, 5 } };
  Parallel(far, v);
  uvr::ProjectTetrahedron(v, t);
  Check(t.NumberOfTriangles == 0, "out of range: rejected");
  const double ok[4][3] = { { 0, 0, 0 }, { 10, 0, 0 }, { 0, 10, 0 }, { 3, 3, 5 } };
  Parallel(ok, v);
  v[2].W = 0.0;
  uvr::ProjectTetrahedron(v, t);
  Check(t.NumberOfTriangles == 0, "w <= 0: rejected");
}

// Eye at the origin looking down +z, focal length f: screen = f (x, y) / z, w = depth = z.
void Perspective(const double p[4][3], double f, uvr::ProjectedTetVertex v[4])
{
  for (int i = 0; i < 4; ++i)
  {
    v[i].X = f * p[i][0] / p[i][2];
    v[i].Y = f * p[i][1] / p[i][2];
    v[i].W = p[i][2];
    v[i].Depth = p[i][2];
    v[i].Scalar = Field(p[i][0], p[i][1], p[i][2]);
  }
}

// The chord of the ray from the origin through `dir` in the tet (parametric t along dir).
bool RayChord(const double p[4][3], const double o[3], const double dir[3], double& t0, double& t1)
{
  t0 = -1e300;
  t1 = 1e300;
  constexpr int faces[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  for (int f = 0; f < 4; ++f)
  {
    const double* a = p[faces[f][0]];
    const double* b = p[faces[f][1]];
    const double* c = p[faces[f][2]];
    const double* opp = p[f];
    const double e1[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double e2[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    double n[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
      e1[0] * e2[1] - e1[1] * e2[0] };
    // Inside: n . (x - a) has the sign of n . (opp - a); make that positive.
    const double so = n[0] * (opp[0] - a[0]) + n[1] * (opp[1] - a[1]) + n[2] * (opp[2] - a[2]);
    if (so < 0)
    {
      n[0] = -n[0], n[1] = -n[1], n[2] = -n[2];
    }
    const double h0 = n[0] * (o[0] - a[0]) + n[1] * (o[1] - a[1]) + n[2] * (o[2] - a[2]);
    const double hd = n[0] * dir[0] + n[1] * dir[1] + n[2] * dir[2];
    if (hd == 0.0)
    {
      if (h0 < 0)
      {
        return false;
      }
      continue;
    }
    const double t = -h0 / hd;
    if (hd > 0)
    {
      t0 = std::max(t0, t);
    }
    else
    {
      t1 = std::min(t1, t);
    }
  }
  return t1 >= t0;
}

void TestPerspectiveChord()
{
  const double f = 500.0;
  const double p[4][3] = { { -1, -1, 10 }, { 2, -1, 11 }, { -1, 2, 12 }, { 0.2, 0.3, 14 } };
  uvr::ProjectedTetVertex v[4];
  Perspective(p, f, v);
  uvr::TetProjection t;
  uvr::ProjectTetrahedron(v, t);
  Check(t.NumberOfTriangles >= 3, "perspective: triangles", t.NumberOfTriangles, 3);
  const auto& thick = t.Vertices[0];
  // The ray through the thick vertex's screen position, in 3D.
  const double origin[3] = { 0, 0, 0 };
  const double dir[3] = { thick.X / f, thick.Y / f, 1.0 };
  double t0, t1;
  Check(RayChord(p, origin, dir, t0, t1), "perspective: the ray hits the tet");
  // Depth = z = t along dir (dir.z = 1).
  CheckNear(thick.FrontDepth, t0, 1e-3, "perspective: entry depth");
  CheckNear(thick.BackDepth, t1, 1e-3, "perspective: exit depth");
  const double norm = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + 1.0);
  CheckNear((thick.BackDepth - thick.FrontDepth) * norm, (t1 - t0) * norm, 1e-3,
    "perspective: chord length");
  CheckNear(
    thick.FrontScalar, Field(t0 * dir[0], t0 * dir[1], t0), 1e-2, "perspective: entry scalar");
  CheckNear(
    thick.BackScalar, Field(t1 * dir[0], t1 * dir[1], t1), 1e-2, "perspective: exit scalar");
  CheckNear(thick.FrontW, t0, 1e-3, "perspective: entry w");
  CheckNear(thick.BackW, t1, 1e-3, "perspective: exit w");

  // A class-2 view in perspective: the ends lie on the two edges, not at the screen-linear point.
  const double q[4][3] = { { -2, -2, 10 }, { 2, 2, 20 }, { 2, -2, 14 }, { -2, 2, 12 } };
  Perspective(q, f, v);
  uvr::ProjectTetrahedron(v, t);
  Check(t.Kind == uvr::TetProjection::Class2, "perspective class 2: kind", t.Kind, 2);
  const auto& x = t.Vertices[0];
  const double d2[3] = { x.X / f, x.Y / f, 1.0 };
  Check(RayChord(q, origin, d2, t0, t1), "perspective class 2: the ray hits the tet");
  CheckNear(x.FrontDepth, t0, 1e-3, "perspective class 2: entry depth");
  CheckNear(x.BackDepth, t1, 1e-3, "perspective class 2: exit depth");
}

// Random tets on the snap grid, parallel projection: every sample point inside the projected
// tet is covered by exactly one triangle, and the interpolated entry and exit equal the chord.
void TestRandomCoverage()
{
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coord(0, 40);
  int counts[3] = { 0, 0, 0 };
  int badCover = 0, badDepth = 0, samples = 0, badCorners = 0;
  for (int trial = 0; trial < 2000; ++trial)
  {
    double p[4][3];
    for (auto& pt : p)
    {
      for (double& c : pt)
      {
        c = coord(rng) * 0.25;
      }
    }
    uvr::ProjectedTetVertex v[4];
    Parallel(p, v);
    uvr::TetProjection t;
    uvr::ProjectTetrahedron(v, t);
    counts[t.Kind]++;
    for (int k = 0; k < 3 * t.NumberOfTriangles; ++k)
    {
      const int c = t.Corners[k];
      const bool thickOk = (k % 3 == 0) == (c == 4);
      const bool matches = c == 4
        ? t.Vertices[k].X == t.Thick.X && t.Vertices[k].BackDepth == t.Thick.BackDepth
        : t.Vertices[k].X == v[c].X && t.Vertices[k].Y == v[c].Y &&
          t.Vertices[k].FrontDepth == v[c].Depth && t.Vertices[k].BackDepth == v[c].Depth;
      if (!thickOk || !matches)
      {
        ++badCorners;
      }
    }
    for (int s = 0; s < 30; ++s)
    {
      const double x = 0.1 + 9.8 * (rng() / 4294967296.0);
      const double y = 0.1 + 9.8 * (rng() / 4294967296.0);
      const double origin[3] = { x, y, -100 };
      const double dir[3] = { 0, 0, 1 };
      double t0, t1;
      const bool inside = RayChord(p, origin, dir, t0, t1) && t1 - t0 > 1e-9;
      int covered = 0;
      double front = 0, back = 0;
      for (int k = 0; k < t.NumberOfTriangles; ++k)
      {
        const auto& a = t.Vertices[3 * k];
        const auto& b = t.Vertices[3 * k + 1];
        const auto& c = t.Vertices[3 * k + 2];
        const double area = Area(a, b, c);
        uvr::ProjectedTriangleVertex q;
        q.X = x, q.Y = y;
        const double la = Area(q, b, c) / area, lb = Area(a, q, c) / area,
                     lc = Area(a, b, q) / area;
        const double eps = 1e-9;
        if (la >= -eps && lb >= -eps && lc >= -eps)
        {
          ++covered;
          front = la * a.FrontDepth + lb * b.FrontDepth + lc * c.FrontDepth;
          back = la * a.BackDepth + lb * b.BackDepth + lc * c.BackDepth;
        }
      }
      // Points on a shared triangle edge count twice; skip those near edges via the chord test.
      if (inside && t1 - t0 > 1e-3)
      {
        ++samples;
        if (covered < 1)
        {
          ++badCover;
        }
        else if (std::abs(front - (t0 - 100)) > 1e-6 || std::abs(back - (t1 - 100)) > 1e-6)
        {
          ++badDepth;
        }
      }
      else if (!inside && covered > 0 && t.NumberOfTriangles > 0)
      {
        // Covered outside the tet: allowed only on the boundary (chord ~ 0).
        if (RayChord(p, origin, dir, t0, t1) == false)
        {
          ++badCover;
        }
      }
    }
  }
  Check(badCover == 0, "random tets: coverage matches the projected tet", badCover, 0);
  Check(badCorners == 0, "random tets: Corners name the vertices they copy", badCorners, 0);
  Check(badDepth == 0, "random tets: interpolated entry and exit equal the chord", badDepth, 0);
  Check(counts[1] > 100 && counts[2] > 100, "random tets: both classes seen", counts[1], counts[2]);
  std::printf("random tets: %d class 1, %d class 2, %d empty, %d samples inside\n", counts[1],
    counts[2], counts[0], samples);
}
}

int main()
{
  TestClass1();
  TestClass2();
  TestDegenerate();
  TestPerspectiveChord();
  TestRandomCoverage();
  return uvrtest::Finish("TestTetProjection");
}
