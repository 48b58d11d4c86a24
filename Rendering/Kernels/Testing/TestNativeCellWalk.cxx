// The native cell walk (uvrNativeCellWalk) on meshes small enough to check by hand:
// - the shape functions: 1 at their own corner and 0 at the others, a partition of unity, the
//   derivatives those of central differences; the parametric coordinates of a point of a distorted
//   hexahedron recovered by Newton's method;
// - every cell type reproduces an affine field exactly (isoparametric elements do), so on a
//   4 x 1 x 1 box made of two wedges, three pyramids, a hexahedron and six tetrahedra (the
//   hexahedron's two quadrilaterals each glued to two triangles) each ray along x is one straight
//   segment with a linear scalar: the walk's pixel equals IntegrateSegment of it, and the ray
//   enters the mesh once (the glued faces are walked through);
// - a hexahedron glued to two wedges' triangles by a trapezoid (planar, then not; sharing the
//   wedges' points, then with its own): with a constant scalar every ray along z, either way,
//   crosses a length of 2 and enters once;
// - two hexahedra with their own points on an unmerged seam and a jump of the scalar across it:
//   the seam is joined (one entry a ray) and each side keeps its own value;
// - an affine field in a pyramid on a kite (curved: Newton's method inside) gives the picture of
//   the two tetrahedra it is made of;
// - a field with a bilinear base term in a pyramid on a square (rational along a ray; quadratic
//   along a diagonal, edge to edge): the pixel matches a 20,000-piece integration of it to 1e-3,
//   and is far from the linear chord's;
// - a 2 x 2 x 2 block of hexahedra whose centre point is moved (so the 12 quadrilaterals around
//   it are non-planar): with a constant scalar every ray along an axis on a grid through the
//   lattice's planes and lines (rays along shared faces and edges) crosses the box's length
//   (alpha = 1 - exp(-2 tau)): no gap, no double counting, no dead end; the saddle's ray enters
//   and leaves its cell exactly through edges;
// - a trilinear saddle s = x y in one hexahedron seen along the diagonal: the scalar along the ray
//   is u^2, not linear; the pixel matches a 20,000-piece integration of it to 1e-3, and is far from
//   the linear chord's;
// - the pieces' polynomial: the interpolant along a parabolic parametric path, per type, against
//   the shape functions; the bound of its second derivative against a brute-force maximum.
#include "uvrNativeCellWalk.h"
#include "uvrRayIntegration.h"
#include "uvrTestCamera.h"
#include "uvrUnitTest.h"

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

using uvrtest::Check;
using uvrtest::CheckNear;

namespace
{
struct Mesh
{
  std::vector<double> Points;
  std::vector<double> Scalars;
  std::vector<std::uint8_t> Types;
  std::vector<std::int64_t> Offsets{ 0 };
  std::vector<std::int64_t> Connectivity;

  std::int64_t Point(double x, double y, double z, double s = 0.0)
  {
    this->Points.insert(this->Points.end(), { x, y, z });
    this->Scalars.push_back(s);
    return static_cast<std::int64_t>(this->Scalars.size()) - 1;
  }
  void Cell(uvr::LinearCellType type, std::initializer_list<std::int64_t> ids)
  {
    this->Types.push_back(static_cast<std::uint8_t>(type));
    this->Connectivity.insert(this->Connectivity.end(), ids);
    this->Offsets.push_back(static_cast<std::int64_t>(this->Connectivity.size()));
  }
  uvr::NativeMeshView View() const
  {
    uvr::NativeMeshView v;
    v.NumberOfPoints = static_cast<std::int64_t>(this->Scalars.size());
    v.Points = this->Points.data();
    v.NumberOfCells = static_cast<std::int64_t>(this->Types.size());
    v.Types = this->Types.data();
    v.Offsets = this->Offsets.data();
    v.Connectivity = this->Connectivity.data();
    return v;
  }
};

uvr::TransferFunction Ramp()
{
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 1.0, 0.0, 0.0, 0.2);
  tf.AddNode(0.5, 0.0, 1.0, 0.0, 2.0);
  tf.AddNode(1.0, 0.0, 0.0, 1.0, 0.6);
  return tf;
}

// White, of extinction tau at every scalar.
uvr::TransferFunction ConstantDensity(double tau)
{
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 1.0, 1.0, 1.0, tau);
  tf.AddNode(1.0, 1.0, 1.0, 1.0, tau);
  return tf;
}

void TestShapeFunctions()
{
  using T = uvr::LinearCellType;
  // Parametric corners per type (VTK's).
  const double tet[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  const double hex[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  const double wedge[6][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 },
    { 0, 1, 1 } };
  const double pyramid[5][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  struct Case
  {
    T Type;
    const double (*Corners)[3];
    const char* Name;
  };
  const Case cases[] = { { T::Tetra, tet, "tetra" }, { T::Hexahedron, hex, "hexahedron" },
    { T::Wedge, wedge, "wedge" }, { T::Pyramid, pyramid, "pyramid" } };
  for (const Case& c : cases)
  {
    const int n = uvr::NumberOfCellNodes(c.Type);
    for (int k = 0; k < n; ++k)
    {
      double w[8];
      uvr::NativeShapeFunctions(c.Type, c.Corners[k], w);
      for (int m = 0; m < n; ++m)
      {
        CheckNear(w[m], m == k ? 1.0 : 0.0, 1e-15,
          std::string(c.Name) + ": 1 at its own corner, 0 at the others");
      }
    }
    const double r[3] = { 0.21, 0.17, 0.33 };
    double w[8], d[24];
    uvr::NativeShapeFunctions(c.Type, r, w, d);
    double sum = 0.0;
    for (int m = 0; m < n; ++m)
    {
      sum += w[m];
    }
    CheckNear(sum, 1.0, 1e-15, std::string(c.Name) + ": a partition of unity");
    for (int a = 0; a < 3; ++a)
    {
      double rp[3] = { r[0], r[1], r[2] }, rm[3] = { r[0], r[1], r[2] };
      rp[a] += 1e-6;
      rm[a] -= 1e-6;
      double wp[8], wm[8];
      uvr::NativeShapeFunctions(c.Type, rp, wp);
      uvr::NativeShapeFunctions(c.Type, rm, wm);
      for (int m = 0; m < n; ++m)
      {
        CheckNear(
          d[a * n + m], (wp[m] - wm[m]) / 2e-6, 1e-8, std::string(c.Name) + ": derivatives");
      }
    }
  }
  // Newton on a distorted hexahedron.
  const double x[8][3] = { { 0, 0, 0 }, { 1.2, 0.1, 0 }, { 1.1, 1.3, 0.2 }, { -0.1, 0.9, 0 },
    { 0.1, 0, 1 }, { 1, -0.1, 1.2 }, { 1.3, 1.2, 0.9 }, { 0, 1, 1.1 } };
  const double* p[8];
  for (int k = 0; k < 8; ++k)
  {
    p[k] = x[k];
  }
  const double want[3] = { 0.3, 0.8, 0.45 };
  double w[8];
  uvr::NativeShapeFunctions(T::Hexahedron, want, w);
  double point[3] = { 0, 0, 0 };
  for (int k = 0; k < 8; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      point[a] += w[k] * x[k][a];
    }
  }
  double r[3] = { 0.5, 0.5, 0.5 };
  Check(uvr::NativeParametricCoordinates(T::Hexahedron, p, point, r), "Newton converges");
  for (int a = 0; a < 3; ++a)
  {
    CheckNear(r[a], want[a], 1e-10, "Newton recovers the parametric coordinates");
  }
}

uvrtest::TestCamera AlongX(double y, double z, double scale)
{
  const double eye[3] = { 10.0, y, z }, focal[3] = { 0.0, y, z }, up[3] = { 0.0, 0.0, 1.0 };
  return uvrtest::Parallel(eye, focal, up, scale);
}

// x + 2y + 3z, scaled into [0, 1] over the 4 x 1 x 1 box.
double Affine(double x, double y, double z)
{
  return (x + 2.0 * y + 3.0 * z) / 9.0;
}

void TestMixedAffine()
{
  using T = uvr::LinearCellType;
  Mesh m;
  // The 5 x 2 x 2 lattice points of the 4 x 1 x 1 box.
  std::int64_t id[5][2][2];
  for (int i = 0; i < 5; ++i)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int k = 0; k < 2; ++k)
      {
        id[i][j][k] = m.Point(i, j, k, Affine(i, j, k));
      }
    }
  }
  // Cube [0, 1]: two wedges split by the plane x + y = 1 (triangles at z = 0 and z = 1).
  m.Cell(
    T::Wedge, { id[0][0][0], id[1][0][0], id[0][1][0], id[0][0][1], id[1][0][1], id[0][1][1] });
  m.Cell(
    T::Wedge, { id[1][0][0], id[1][1][0], id[0][1][0], id[1][0][1], id[1][1][1], id[0][1][1] });
  // Cube [1, 2]: three pyramids with apex (2, 1, 1), on the faces x = 1, y = 0 and z = 0.
  const std::int64_t apex = id[2][1][1];
  m.Cell(T::Pyramid, { id[1][0][0], id[1][1][0], id[1][1][1], id[1][0][1], apex });
  m.Cell(T::Pyramid, { id[1][0][0], id[2][0][0], id[2][0][1], id[1][0][1], apex });
  m.Cell(T::Pyramid, { id[1][0][0], id[1][1][0], id[2][1][0], id[2][0][0], apex });
  // Cube [2, 3]: a hexahedron (its face x = 2 meets the pyramids' two triangles: not matched, but
  // glued); cube [3, 4]: six tetrahedra about its main diagonal.
  m.Cell(T::Hexahedron,
    { id[2][0][0], id[3][0][0], id[3][1][0], id[2][1][0], id[2][0][1], id[3][0][1], id[3][1][1],
      id[2][1][1] });
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (const auto& p : perms)
  {
    int c[3] = { 3, 0, 0 };
    std::int64_t tet[4] = { id[3][0][0], 0, 0, 0 };
    for (int s = 0; s < 3; ++s)
    {
      c[p[s]] += 1;
      tet[s + 1] = id[c[0]][c[1]][c[2]];
    }
    m.Cell(T::Tetra, { tet[0], tet[1], tet[2], tet[3] });
  }
  uvr::NativeCellWalk walk;
  Check(walk.SetMesh(m.View()).empty(), "the mixed mesh is taken");
  // The hexahedron's faces x = 2 and x = 3 each meet two triangles on their four points.
  CheckNear(static_cast<double>(walk.GetNumberOfGluedFaces()), 2.0, 0.0,
    "the hexahedron's two quadrilaterals are glued to the triangles across");
  walk.SetPointScalars(m.Scalars.data());
  const uvr::TransferFunction tf = Ramp();
  walk.SetTransferFunction(tf);
  walk.SetTerminationAlpha(2.0);
  // 9 x 9 rays along -x, pixel centres at y, z in {0.1, ..., 0.9} (the image's right is +y).
  const int w = 9, h = 9;
  walk.SetView(uvrtest::ViewOf(AlongX(0.5, 0.5, 0.45), w, h));
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      uvr::RayCastStats stats;
      const uvr::RGBA got = walk.CastPixel(i, j, &stats);
      const double y = 0.5 + 0.1 * (i - 4), z = 0.5 + 0.1 * (j - 4);
      const uvr::RGBA want = uvr::IntegrateSegment(tf, Affine(4, y, z), Affine(0, y, z), 4.0);
      CheckNear(got.A, want.A, 1e-9, "mixed cells, affine field: alpha of one straight segment");
      CheckNear(got.R, want.R, 1e-9, "mixed cells, affine field: red");
      CheckNear(got.G, want.G, 1e-9, "mixed cells, affine field: green");
      Check(stats.DeadEnds == 0 && stats.GuardHits == 0, "mixed cells: no dead end");
      Check(stats.Entries == 1, "mixed cells: one entry, through the glued faces");
    }
  }
}

void TestGluedTrapezoid()
{
  // A hexahedron on two wedges, glued (the hexahedron's bottom quadrilateral is the wedges' two
  // top triangles): the corner (1, 1, 1) moved to (1.2, 1.1, h), so that the glued quadrilateral
  // is not a parallelogram (h = 1: a planar trapezoid; h = 1.1: non-planar, a crack between the
  // bilinear patch and the triangles). With a constant scalar every ray along z crosses a length
  // of 2, entering once, from above and from below. The same with the hexahedron's own four
  // points at the glued face (blocks glued without merging): the seam is glued all the same.
  using T = uvr::LinearCellType;
  for (const auto& [h, merged] : std::vector<std::pair<double, bool>>{
         { 1.0, true }, { 1.1, true }, { 1.0, false }, { 1.1, false } })
  {
    Mesh m;
    std::int64_t id[2][2][3];
    for (int i = 0; i < 2; ++i)
    {
      for (int j = 0; j < 2; ++j)
      {
        for (int k = 0; k < 3; ++k)
        {
          const bool moved = i == 1 && j == 1 && k == 1;
          id[i][j][k] = m.Point(moved ? 1.2 : i, moved ? 1.1 : j, moved ? h : k, 0.5);
        }
      }
    }
    m.Cell(
      T::Wedge, { id[0][0][0], id[1][0][0], id[1][1][0], id[0][0][1], id[1][0][1], id[1][1][1] });
    m.Cell(
      T::Wedge, { id[0][0][0], id[1][1][0], id[0][1][0], id[0][0][1], id[1][1][1], id[0][1][1] });
    std::int64_t bottom[2][2];
    for (int i = 0; i < 2; ++i)
    {
      for (int j = 0; j < 2; ++j)
      {
        const double* x = &m.Points[3 * static_cast<std::size_t>(id[i][j][1])];
        bottom[i][j] = merged ? id[i][j][1] : m.Point(x[0], x[1], x[2], 0.5);
      }
    }
    m.Cell(T::Hexahedron,
      { bottom[0][0], bottom[1][0], bottom[1][1], bottom[0][1], id[0][0][2], id[1][0][2],
        id[1][1][2], id[0][1][2] });
    uvr::NativeCellWalk walk;
    Check(walk.SetMesh(m.View()).empty(), "the glued trapezoid is taken");
    Check(walk.GetNumberOfGluedFaces() == 1,
      std::string("the trapezoid is glued to the two triangles") +
        (merged ? "" : " (points not merged)"));
    walk.SetPointScalars(m.Scalars.data());
    const double tau = 0.7;
    walk.SetTransferFunction(ConstantDensity(tau));
    walk.SetTerminationAlpha(2.0);
    const int n = 9;
    for (const double from : { 10.0, -10.0 })
    {
      // Pixel centres at 0.125 k, k = 1 .. 7.
      const double eye[3] = { 0.5, 0.5, from }, focal[3] = { 0.5, 0.5, 1.0 },
                   up[3] = { 0.0, 1.0, 0.0 };
      walk.SetView(uvrtest::ViewOf(uvrtest::Parallel(eye, focal, up, 0.5625), n, n));
      for (int j = 1; j < n - 1; ++j)
      {
        for (int i = 1; i < n - 1; ++i)
        {
          uvr::RayCastStats stats;
          const uvr::RGBA got = walk.CastPixel(i, j, &stats);
          const std::string where = " (h " + std::to_string(h) + (merged ? "" : ", unmerged") +
            ", from z " + std::to_string(from) + ", pixel " + std::to_string(i) + ", " +
            std::to_string(j) + ")";
          CheckNear(got.A, 1.0 - std::exp(-2.0 * tau), 1e-9,
            "glued trapezoid: a length of 2 along z" + where);
          Check(stats.Entries == 1 && stats.DeadEnds == 0 && stats.GuardHits == 0,
            "glued trapezoid: one entry, no dead end" + where);
        }
      }
    }
  }
}

void TestSeam()
{
  // Two unit hexahedra side by side in x, each with its own eight points (the four at x = 1
  // duplicated: an unmerged seam), the scalar 0.2 on the first and 0.8 on the second (a jump at
  // the seam). The seam is joined: every ray along x enters once and is the two constant
  // segments, each with its own side's value.
  using T = uvr::LinearCellType;
  Mesh m;
  std::int64_t id[2][2][2][2];
  for (int block = 0; block < 2; ++block)
  {
    for (int i = 0; i < 2; ++i)
    {
      for (int j = 0; j < 2; ++j)
      {
        for (int k = 0; k < 2; ++k)
        {
          id[block][i][j][k] = m.Point(block + i, j, k, block == 0 ? 0.2 : 0.8);
        }
      }
    }
    const auto& p = id[block];
    m.Cell(T::Hexahedron,
      { p[0][0][0], p[1][0][0], p[1][1][0], p[0][1][0], p[0][0][1], p[1][0][1], p[1][1][1],
        p[0][1][1] });
  }
  uvr::NativeCellWalk walk;
  Check(walk.SetMesh(m.View()).empty(), "the seamed pair is taken");
  Check(walk.GetNumberOfJoinedSeamFaces() == 2, "the seam's two faces are joined");
  Check(walk.GetNumberOfBoundaryFaces() == 10, "the pair's boundary: 10 quadrilaterals");
  walk.SetPointScalars(m.Scalars.data());
  const uvr::TransferFunction tf = Ramp();
  walk.SetTransferFunction(tf);
  walk.SetTerminationAlpha(2.0);
  for (const double from : { 10.0, -10.0 })
  {
    const double eye[3] = { from, 0.5, 0.5 }, focal[3] = { 1.0, 0.5, 0.5 },
                 up[3] = { 0.0, 0.0, 1.0 };
    walk.SetView(uvrtest::ViewOf(uvrtest::Parallel(eye, focal, up, 0.5625), 9, 9));
    // Seen from +x the 0.8 side is in front.
    uvr::RGBA want = uvr::IntegrateSegment(tf, from > 0 ? 0.8 : 0.2, from > 0 ? 0.8 : 0.2, 1.0);
    uvr::CompositeFrontToBack(
      want, uvr::IntegrateSegment(tf, from > 0 ? 0.2 : 0.8, from > 0 ? 0.2 : 0.8, 1.0));
    for (int j = 1; j < 8; ++j)
    {
      for (int i = 1; i < 8; ++i)
      {
        uvr::RayCastStats stats;
        const uvr::RGBA got = walk.CastPixel(i, j, &stats);
        const std::string where = " (from x " + std::to_string(from) + ", pixel " +
          std::to_string(i) + ", " + std::to_string(j) + ")";
        CheckNear(got.A, want.A, 1e-12, "seam: each side's own value" + where);
        CheckNear(got.R, want.R, 1e-12, "seam: red" + where);
        CheckNear(got.G, want.G, 1e-12, "seam: green" + where);
        Check(stats.Entries == 1 && stats.DeadEnds == 0, "seam: walked across, one entry" + where);
      }
    }
  }
}

void TestCurvedPyramid()
{
  // A pyramid on a non-parallelogram (kite) base is curved (Newton's method inside it); an affine
  // field in it is the same picture as in the two tetrahedra it is made of.
  using T = uvr::LinearCellType;
  const double corners[5][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1.3, 1.2, 0 }, { 0, 1, 0 },
    { 0.4, 0.5, 1.0 } };
  Mesh pyramid, tets;
  for (Mesh* m : { &pyramid, &tets })
  {
    for (const auto& x : corners)
    {
      m->Point(x[0], x[1], x[2], (x[0] + 2.0 * x[1] + 3.0 * x[2]) / 6.0);
    }
  }
  pyramid.Cell(T::Pyramid, { 0, 1, 2, 3, 4 });
  tets.Cell(T::Tetra, { 0, 1, 2, 4 });
  tets.Cell(T::Tetra, { 0, 2, 3, 4 });
  uvr::NativeCellWalk walks[2];
  const uvr::TransferFunction tf = Ramp();
  for (int m = 0; m < 2; ++m)
  {
    Check(walks[m].SetMesh((m == 0 ? pyramid : tets).View()).empty(), "the pyramid is taken");
    walks[m].SetPointScalars((m == 0 ? pyramid : tets).Scalars.data());
    walks[m].SetTransferFunction(tf);
    walks[m].SetTerminationAlpha(2.0);
  }
  const double eye[3] = { 0.55, 0.5, 10.0 }, focal[3] = { 0.55, 0.5, 0.5 }, up[3] = { 0, 1, 0 };
  const int n = 11;
  int covered = 0;
  for (auto& walk : walks)
  {
    walk.SetView(uvrtest::ViewOf(uvrtest::Parallel(eye, focal, up, 0.7), n, n));
  }
  for (int j = 0; j < n; ++j)
  {
    for (int i = 0; i < n; ++i)
    {
      uvr::RayCastStats stats;
      const uvr::RGBA got = walks[0].CastPixel(i, j, &stats);
      const uvr::RGBA want = walks[1].CastPixel(i, j);
      covered += want.A > 0.0 ? 1 : 0;
      CheckNear(
        got.A, want.A, 1e-9, "curved pyramid, affine field: alpha as in its two tetrahedra");
      CheckNear(got.G, want.G, 1e-9, "curved pyramid, affine field: green");
      Check(stats.DeadEnds == 0 && stats.GuardHits == 0, "curved pyramid: no dead end");
    }
  }
  Check(covered > 40, "curved pyramid: most rays cross it", covered, 40);
}

void TestPyramidField()
{
  // A pyramid on the unit square (apex (0.5, 0.5, 1)) with the scalar 1 at corner 2, 0 elsewhere:
  // inside, rs (1 - t) = ab / (1 - t) in its collapsed coordinates (a, b, t), rational along a
  // general ray. Along the diagonal at height 0.3, a = b = u - 0.15 for x = y = u from 0.85 down
  // to 0.15 (from edge to edge): s = (u - 0.15)^2 / 0.7. The pixel matches a 20,000-piece
  // integration of that to 1e-3, and is far from the linear chord's.
  using T = uvr::LinearCellType;
  Mesh m;
  const double corners[5][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 },
    { 0.5, 0.5, 1 } };
  for (int k = 0; k < 5; ++k)
  {
    m.Point(corners[k][0], corners[k][1], corners[k][2], k == 2 ? 1.0 : 0.0);
  }
  m.Cell(T::Pyramid, { 0, 1, 2, 3, 4 });
  uvr::NativeCellWalk walk;
  Check(walk.SetMesh(m.View()).empty(), "the pyramid is taken");
  walk.SetPointScalars(m.Scalars.data());
  const uvr::TransferFunction tf = Ramp();
  walk.SetTransferFunction(tf);
  walk.SetTerminationAlpha(2.0);
  const double eye[3] = { 5.5, 5.5, 0.3 }, focal[3] = { 0.5, 0.5, 0.3 }, up[3] = { 0, 0, 1 };
  walk.SetView(uvrtest::ViewOf(uvrtest::Parallel(eye, focal, up, 1.0), 5, 5));
  uvr::RayCastStats stats;
  const uvr::RGBA got = walk.CastPixel(2, 2, &stats);
  uvr::RGBA want;
  const int pieces = 20000;
  const double length = 0.7 * std::sqrt(2.0);
  auto field = [](double u) { return (u - 0.15) * (u - 0.15) / 0.7; };
  for (int p = 0; p < pieces; ++p)
  {
    const double u0 = 0.85 - 0.7 * p / pieces, u1 = 0.85 - 0.7 * (p + 1) / pieces;
    uvr::CompositeFrontToBack(
      want, uvr::IntegrateSegment(tf, field(u0), field(u1), length / pieces));
  }
  Check(stats.DeadEnds == 0 && stats.GuardHits == 0, "pyramid field: no dead end");
  CheckNear(got.A, want.A, 1e-3, "pyramid field: alpha along the diagonal");
  CheckNear(got.R, want.R, 1e-3, "pyramid field: red");
  CheckNear(got.G, want.G, 1e-3, "pyramid field: green");
  CheckNear(got.B, want.B, 1e-3, "pyramid field: blue");
  const uvr::RGBA chord = uvr::IntegrateSegment(tf, field(0.85), field(0.15), length);
  Check(std::fabs(chord.G - want.G) > 0.02,
    "pyramid field: the linear chord's picture differs (the test can fail)",
    std::fabs(chord.G - want.G), 0.02);
}

void TestTwistedBlock()
{
  // 2 x 2 x 2 unit hexahedra; the centre point (1, 1, 1) moved to (1.3, 1.2, 0.9).
  using T = uvr::LinearCellType;
  Mesh m;
  std::int64_t id[3][3][3];
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      for (int k = 0; k < 3; ++k)
      {
        const bool centre = i == 1 && j == 1 && k == 1;
        id[i][j][k] = m.Point(centre ? 1.3 : i, centre ? 1.2 : j, centre ? 0.9 : k, 0.5);
      }
    }
  }
  for (int i = 0; i < 2; ++i)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int k = 0; k < 2; ++k)
      {
        m.Cell(T::Hexahedron,
          { id[i][j][k], id[i + 1][j][k], id[i + 1][j + 1][k], id[i][j + 1][k], id[i][j][k + 1],
            id[i + 1][j][k + 1], id[i + 1][j + 1][k + 1], id[i][j + 1][k + 1] });
      }
    }
  }
  uvr::NativeCellWalk walk;
  Check(walk.SetMesh(m.View()).empty(), "the block is taken");
  Check(walk.GetNumberOfBoundaryFaces() == 24, "the block's boundary: 24 quadrilaterals");
  walk.SetPointScalars(m.Scalars.data());
  const double tau = 0.7;
  walk.SetTransferFunction(ConstantDensity(tau));
  walk.SetTerminationAlpha(2.0);
  // Pixel centres at 0.25 k, k = 1 .. 7, over (0, 2): k = 4 lies in the planes between the cells.
  const int n = 9;
  const double along[3][3] = { { 10, 1, 1 }, { 1, 10, 1 }, { 1, 1, 10 } };
  const double ups[3][3] = { { 0, 0, 1 }, { 0, 0, 1 }, { 0, 1, 0 } };
  int checked = 0;
  for (int axis = 0; axis < 3; ++axis)
  {
    const double focal[3] = { along[axis][0] == 10 ? 0.0 : 1.0, along[axis][1] == 10 ? 0.0 : 1.0,
      along[axis][2] == 10 ? 0.0 : 1.0 };
    walk.SetView(uvrtest::ViewOf(uvrtest::Parallel(along[axis], focal, ups[axis], 1.125), n, n));
    for (int j = 1; j < n - 1; ++j)
    {
      for (int i = 1; i < n - 1; ++i)
      {
        uvr::RayCastStats stats;
        const uvr::RGBA got = walk.CastPixel(i, j, &stats);
        CheckNear(got.A, 1.0 - std::exp(-2.0 * tau), 1e-9,
          "twisted block: every ray along axis " + std::to_string(axis) +
            " crosses a length of 2 (pixel " + std::to_string(i) + ", " + std::to_string(j) + ")");
        Check(stats.DeadEnds == 0 && stats.GuardHits == 0, "twisted block: no dead end");
        ++checked;
      }
    }
  }
  Check(checked == 3 * 49, "twisted block: 147 rays checked");
}

void TestSaddle()
{
  using T = uvr::LinearCellType;
  Mesh m;
  std::int64_t id[2][2][2];
  for (int i = 0; i < 2; ++i)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int k = 0; k < 2; ++k)
      {
        id[i][j][k] = m.Point(i, j, k, i * j);
      }
    }
  }
  m.Cell(T::Hexahedron,
    { id[0][0][0], id[1][0][0], id[1][1][0], id[0][1][0], id[0][0][1], id[1][0][1], id[1][1][1],
      id[0][1][1] });
  uvr::NativeCellWalk walk;
  Check(walk.SetMesh(m.View()).empty(), "the hexahedron is taken");
  walk.SetPointScalars(m.Scalars.data());
  const uvr::TransferFunction tf = Ramp();
  walk.SetTransferFunction(tf);
  walk.SetTerminationAlpha(2.0);
  // Along the diagonal (-1, -1, 0) through (0.5, 0.5, 0.5): the centre pixel of an odd grid.
  const double eye[3] = { 5.5, 5.5, 0.5 }, focal[3] = { 0.5, 0.5, 0.5 }, up[3] = { 0, 0, 1 };
  walk.SetView(uvrtest::ViewOf(uvrtest::Parallel(eye, focal, up, 2.0), 5, 5));
  const uvr::RGBA got = walk.CastPixel(2, 2);
  // The ray meets (u, u, 0.5) for u from 1 down to 0: s = u^2 over a length of sqrt(2).
  uvr::RGBA want;
  const int pieces = 20000;
  const double length = std::sqrt(2.0);
  for (int p = 0; p < pieces; ++p)
  {
    const double u0 = 1.0 - double(p) / pieces, u1 = 1.0 - double(p + 1) / pieces;
    uvr::CompositeFrontToBack(want, uvr::IntegrateSegment(tf, u0 * u0, u1 * u1, length / pieces));
  }
  CheckNear(got.A, want.A, 1e-3, "saddle: alpha of s = u^2 along the diagonal");
  CheckNear(got.R, want.R, 1e-3, "saddle: red");
  CheckNear(got.G, want.G, 1e-3, "saddle: green");
  CheckNear(got.B, want.B, 1e-3, "saddle: blue");
  const uvr::RGBA chord = uvr::IntegrateSegment(tf, 1.0, 0.0, length);
  Check(std::fabs(chord.G - want.G) > 0.02,
    "saddle: the linear chord's picture differs (the test can fail)", std::fabs(chord.G - want.G),
    0.02);
}

void TestPathPolynomial()
{
  // NativeScalarAlongPath against the shape functions at points of parabolic paths, per type.
  using T = uvr::LinearCellType;
  const double scalars[8] = { 0.3, -1.2, 2.5, 0.7, 1.9, -0.4, 1.1, 3.3 };
  const double curved[3][3] = { { 0.1, 0.5, 0.2 }, { 0.2, 0.3, -0.15 }, { 0.05, 0.4, 0.3 } };
  const double straight[3][3] = { { 0.1, 0.5, 0.0 }, { 0.9, -0.6, 0.0 }, { 0.05, 0.7, 0.0 } };
  for (int p = 0; p < 8; ++p)
  {
    const T type = std::array<T, 4>{ T::Tetra, T::Hexahedron, T::Wedge, T::Pyramid }[p % 4];
    const auto& path = p < 4 ? curved : straight;
    double poly[7];
    uvr::NativeScalarAlongPath(type, scalars, path, poly);
    double worst = 0.0;
    for (int k = 0; k <= 10; ++k)
    {
      const double x = k / 10.0;
      double r[3], w[8];
      for (int a = 0; a < 3; ++a)
      {
        r[a] = path[a][0] + x * (path[a][1] + x * path[a][2]);
      }
      uvr::NativeShapeFunctions(type, r, w);
      double want = 0.0, got = 0.0, power = 1.0;
      for (int c = 0; c < uvr::NumberOfCellNodes(type); ++c)
      {
        want += w[c] * scalars[c];
      }
      for (int d = 0; d < 7; ++d, power *= x)
      {
        got += poly[d] * power;
      }
      worst = std::max(worst, std::fabs(got - want));
    }
    CheckNear(worst, 0.0, 1e-12,
      std::string("the path polynomial is the interpolant along the ") +
        (p < 4 ? "curved" : "straight") + " path (type " + std::to_string(static_cast<int>(type)) +
        ")");
  }
}

// max |p''| over [0, 1] for p = poly[0] + ... + poly[6] x^6, at samples + 1 points.
double PeakSecondDerivative(const double poly[7], int samples)
{
  double peak = 0.0;
  for (int k = 0; k <= samples; ++k)
  {
    const double x = static_cast<double>(k) / samples;
    double second = 0.0;
    for (int d = 2; d < 7; ++d)
    {
      second += d * (d - 1) * poly[d] * std::pow(x, d - 2);
    }
    peak = std::max(peak, std::fabs(second));
  }
  return peak;
}

void TestCurvatureBound()
{
  // SecondDerivativeBound against a brute-force maximum of |p''| over [0, 1]: never below it,
  // equal for cubics.
  double worstCubic = 0.0;
  for (int trial = 0; trial < 400; ++trial)
  {
    double poly[7];
    for (int d = 0; d < 7; ++d)
    {
      poly[d] = std::sin(1.7 * trial + 2.3 * d) * (d < 4 || trial % 2 ? 1.0 : 0.0);
    }
    const double peak = PeakSecondDerivative(poly, 4000);
    const double bound = uvr::SecondDerivativeBound(poly);
    Check(bound >= peak - 1e-12, "the curvature bound is never below |p''|", bound, peak);
    if (trial % 2 == 0)
    {
      worstCubic = std::max(worstCubic, bound - peak);
    }
  }
  CheckNear(worstCubic, 0.0, 1e-9, "the curvature bound of a cubic is its maximum");

  // PathCurvatureBound, from the coefficients alone, against |s''| along curved paths of each
  // type (its polynomial differentiated numerically): never below it.
  const uvr::LinearCellType types[4] = { uvr::LinearCellType::Tetra,
    uvr::LinearCellType::Hexahedron, uvr::LinearCellType::Wedge, uvr::LinearCellType::Pyramid };
  int below = 0;
  double tightest = 1e300;
  for (int trial = 0; trial < 400; ++trial)
  {
    const uvr::LinearCellType type = types[trial % 4];
    double corners[8], path[3][3], poly[7];
    for (int k = 0; k < 8; ++k)
    {
      corners[k] = std::sin(0.9 * trial + 1.3 * k);
    }
    for (int a = 0; a < 3; ++a)
    {
      path[a][0] = 0.5 + 0.3 * std::sin(2.1 * trial + a);
      path[a][1] = 0.4 * std::cos(1.1 * trial + 2.0 * a);
      path[a][2] = 0.2 * std::sin(0.7 * trial + 3.0 * a);
    }
    uvr::NativeScalarAlongPath(type, corners, path, poly);
    const double peak = PeakSecondDerivative(poly, 2000);
    const double bound = uvr::PathCurvatureBound(type, corners, path);
    below += bound < peak - 1e-12 ? 1 : 0;
    if (peak > 1e-3)
    {
      tightest = std::min(tightest, bound / peak);
    }
  }
  CheckNear(below, 0, 0, "the path's curvature bound is never below |s''|");
  Check(tightest < 4.0, "the path's curvature bound is within a factor 4 of |s''| somewhere",
    tightest, 4.0);
}

void TestRefusals()
{
  Mesh m;
  m.Point(0, 0, 0);
  m.Point(1, 0, 0);
  m.Point(0, 1, 0);
  m.Types.push_back(5); // a triangle
  m.Connectivity.insert(m.Connectivity.end(), { 0, 1, 2 });
  m.Offsets.push_back(3);
  uvr::NativeCellWalk walk;
  const std::string error = walk.SetMesh(m.View());
  Check(error.find("VTK cell type 5") != std::string::npos,
    "a triangle is refused with its type named");
  Mesh bad;
  bad.Point(0, 0, 0);
  bad.Cell(uvr::LinearCellType::Tetra, { 0, 1, 2, 3 });
  Check(walk.SetMesh(bad.View()).find("beyond the mesh") != std::string::npos,
    "a point id out of range is refused");
}
}

int main()
{
  TestShapeFunctions();
  TestMixedAffine();
  TestGluedTrapezoid();
  TestSeam();
  TestCurvedPyramid();
  TestPyramidField();
  TestTwistedBlock();
  TestSaddle();
  TestPathPolynomial();
  TestCurvatureBound();
  TestRefusals();
  return uvrtest::Finish("TestNativeCellWalk");
}
