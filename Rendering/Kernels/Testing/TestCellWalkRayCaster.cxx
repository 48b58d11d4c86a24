// Unit tests for uvrCellWalkRayCaster on Kuhn-split cube grids: analytic chord lengths for
// axis-aligned and diagonal views (rays exactly through vertices and edges), non-convex meshes, a
// linear scalar field, an eye inside the mesh, clipping planes, flat and inverted tets. UVR_BENCH=1
// prints a timing.
#include "uvrCellWalkRayCaster.h"
#include "uvrFaceAdjacency.h"
#include "uvrRayIntegration.h"
#include "uvrTestCamera.h"
#include "uvrTestMesh.h"
#include "uvrTetMesh.h"
#include "uvrTransferFunction.h"
#include "uvrUnitTest.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace
{
using uvrtest::CameraFrame;
using uvrtest::Check;
using uvrtest::Parallel;
using uvrtest::TestCamera;
using uvrtest::ViewOf;

// A tet mesh with point scalars and the neighbours the ray caster walks.
struct Mesh : uvrtest::OwnedMesh
{
  std::vector<double> Scalars;
  std::vector<std::int64_t> Neighbors;

  // The test's own face matching (sorted ids), independent of uvrFaceAdjacency.
  void BuildNeighbors()
  {
    const std::size_t nt = this->Tets.size() / 4;
    this->Neighbors.assign(4 * nt, -1);
    std::map<std::array<std::int64_t, 3>, std::vector<std::pair<std::int64_t, int>>> faces;
    for (std::size_t t = 0; t < nt; ++t)
    {
      for (int f = 0; f < 4; ++f)
      {
        std::array<std::int64_t, 3> key;
        for (int k = 0; k < 3; ++k)
        {
          key[k] = this->Tets[4 * t + uvr::kTetFaceVertices[f][k]];
        }
        std::sort(key.begin(), key.end());
        faces[key].emplace_back(static_cast<std::int64_t>(t), f);
      }
    }
    for (const auto& kv : faces)
    {
      if (kv.second.size() == 2)
      {
        this->Neighbors[4 * kv.second[0].first + kv.second[0].second] = kv.second[1].first;
        this->Neighbors[4 * kv.second[1].first + kv.second[1].second] = kv.second[0].first;
      }
    }
  }
};

// n[0] x n[1] x n[2] cubes of size h from origin o, each split into the 6 Kuhn tets around its main
// diagonal (conforming across cubes). keep(i,j,k) may drop cubes; invert swaps two vertices of each
// tet.
void AddGrid(Mesh& m, const int n[3], const double o[3], double h,
  const std::function<double(const double*)>& scalar,
  const std::function<bool(int, int, int)>& keep = nullptr, bool invert = false)
{
  const std::int64_t base = static_cast<std::int64_t>(m.Points.size() / 3);
  for (int k = 0; k <= n[2]; ++k)
  {
    for (int j = 0; j <= n[1]; ++j)
    {
      for (int i = 0; i <= n[0]; ++i)
      {
        const double p[3] = { o[0] + i * h, o[1] + j * h, o[2] + k * h };
        m.Points.insert(m.Points.end(), p, p + 3);
        m.Scalars.push_back(scalar(p));
      }
    }
  }
  auto id = [&](int i, int j, int k)
  { return base + i + (n[0] + 1) * (j + (n[1] + 1) * static_cast<std::int64_t>(k)); };
  const int perms[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int k = 0; k < n[2]; ++k)
  {
    for (int j = 0; j < n[1]; ++j)
    {
      for (int i = 0; i < n[0]; ++i)
      {
        if (keep && !keep(i, j, k))
        {
          continue;
        }
        for (const auto& p : perms)
        {
          int c[3] = { 0, 0, 0 };
          std::int64_t tet[4];
          tet[0] = id(i, j, k);
          for (int s = 0; s < 3; ++s)
          {
            c[p[s]] = 1;
            tet[s + 1] = id(i + c[0], j + c[1], k + c[2]);
          }
          if (invert)
          {
            std::swap(tet[1], tet[2]);
          }
          m.Tets.insert(m.Tets.end(), tet, tet + 4);
        }
      }
    }
  }
}

// The NDC depth of view depth `depth` (distance from the eye's plane along the view direction).
double NDCDepthOf(const TestCamera& c, double depth)
{
  const double n = c.ClippingRange[0], f = c.ClippingRange[1];
  return c.ParallelProjection ? (2.0 * depth - f - n) / (f - n)
                              : (f + n) / (f - n) - 2.0 * f * n / ((f - n) * depth);
}

struct TestRay
{
  double O[3];
  double D[3];
  double TNear;
  double TFar;
};

TestRay MakeRay(const TestCamera& c, int w, int h, int i, int j)
{
  double d[3], r[3], u[3];
  CameraFrame(c, d, r, u);
  const double x = 2.0 * (i + 0.5) / w - 1.0;
  const double y = 2.0 * (j + 0.5) / h - 1.0;
  const double aspect = double(w) / h;
  TestRay ray;
  double nearDistance, farDistance; // from the eye (perspective) or its plane (parallel)
  if (c.ParallelProjection)
  {
    for (int k = 0; k < 3; ++k)
    {
      ray.O[k] = c.Position[k] + x * c.ParallelScale * aspect * r[k] + y * c.ParallelScale * u[k];
      ray.D[k] = d[k];
    }
    nearDistance = c.ClippingRange[0];
    farDistance = c.ClippingRange[1];
  }
  else
  {
    const double th = std::tan(0.5 * c.ViewAngle * 3.14159265358979323846 / 180.0);
    for (int k = 0; k < 3; ++k)
    {
      ray.O[k] = c.Position[k];
      ray.D[k] = d[k] + x * th * aspect * r[k] + y * th * u[k];
    }
    const double len = std::sqrt(ray.D[0] * ray.D[0] + ray.D[1] * ray.D[1] + ray.D[2] * ray.D[2]);
    for (int k = 0; k < 3; ++k)
    {
      ray.D[k] /= len;
    }
    nearDistance = c.ClippingRange[0] * len;
    farDistance = c.ClippingRange[1] * len;
  }
  for (int k = 0; k < 3; ++k)
  {
    ray.O[k] += nearDistance * ray.D[k];
  }
  ray.TNear = 0.0;
  ray.TFar = farDistance - nearDistance;
  return ray;
}

// Chord of the ray within the closed box [lo, hi], clipped to [TNear, TFar]; false if empty.
bool Chord(const TestRay& r, const double lo[3], const double hi[3], double& t0, double& t1)
{
  t0 = r.TNear;
  t1 = r.TFar;
  for (int k = 0; k < 3; ++k)
  {
    if (r.D[k] == 0.0)
    {
      if (r.O[k] < lo[k] || r.O[k] > hi[k])
      {
        return false;
      }
      continue;
    }
    double a = (lo[k] - r.O[k]) / r.D[k];
    double b = (hi[k] - r.O[k]) / r.D[k];
    if (a > b)
    {
      std::swap(a, b);
    }
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t1 >= t0;
}

uvr::TransferFunction Constant(double tau)
{
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 0.9, 0.5, 0.1, tau);
  tf.AddNode(1.0, 0.9, 0.5, 0.1, tau);
  return tf;
}

bool CleanStats(const uvr::RayCastStats& s, const char* what)
{
  Check(s.DeadEnds == 0, what, double(s.DeadEnds), 0);
  return Check(s.GuardHits == 0, what, double(s.GuardHits), 0);
}

// Every pixel against 1 - exp(-tau L) for the analytic chord through the box. Rays lying exactly in
// the box's boundary planes (onBoundary) may count as inside or outside, but must be all or
// nothing.
void CheckUniformBox(const Mesh& m, const TestCamera& cam, int w, int h, double tau,
  const double lo[3], const double hi[3], const char* what)
{
  uvr::CellWalkRayCaster rc;
  rc.SetMesh(m.View(), m.Neighbors, m.Scalars.data());
  rc.SetTransferFunction(Constant(tau));
  Check(rc.SetView(ViewOf(cam, w, h)), "SetCamera accepts the camera");
  std::vector<float> image;
  std::vector<float> volume;
  uvr::RayCastStats stats = rc.Render(image, &volume);
  CleanStats(stats, what);
  int covered = 0;
  for (int j = 0; j < h; ++j)
  {
    for (int i = 0; i < w; ++i)
    {
      const TestRay ray = MakeRay(cam, w, h, i, j);
      double t0;
      double t1;
      const bool hit = Chord(ray, lo, hi, t0, t1);
      const double want = hit ? -std::expm1(-tau * (t1 - t0)) : 0.0;
      const uvr::RGBA got = rc.CastPixel(i, j);
      Check(std::abs(volume[4 * (j * w + i) + 3] - got.A) < 1e-6, "Render and CastPixel agree");
      bool onBoundary = false;
      if (hit)
      {
        for (int k = 0; k < 3; ++k)
        {
          onBoundary = onBoundary || (ray.D[k] == 0.0 && (ray.O[k] == lo[k] || ray.O[k] == hi[k]));
        }
      }
      if (want > 0.0)
      {
        ++covered;
      }
      if (onBoundary && got.A == 0.0)
      {
        continue;
      }
      if (!Check(std::abs(got.A - want) < 1e-6, what, got.A, want))
      {
        std::fprintf(stderr, "  pixel %d %d origin %g %g %g\n", i, j, ray.O[0], ray.O[1], ray.O[2]);
      }
      Check(std::abs(got.R - 0.9 * want) < 1e-6, "premultiplied colour", got.R, 0.9 * want);
    }
  }
  Check(covered > w * h / 8, "the view covers pixels", covered, w * h / 8);
}

void TestAxisViews()
{
  const double lo[3] = { 0, 0, 0 };
  const double hi[3] = { 1, 1, 1 };
  const double up[3] = { 0, 1, 0 };
  const double upz[3] = { 0, 0, 1 };
  for (int n : { 1, 2, 4 })
  {
    for (bool invert : { false, true })
    {
      Mesh m;
      const int dims[3] = { n, n, n };
      AddGrid(
        m, dims, lo, 1.0 / n, [](const double*) { return 0.5; }, nullptr, invert);
      m.BuildNeighbors();
      // Pixel centres at -0.5 + i/4: on the cube faces, every grid line and every Kuhn diagonal.
      const double eye[3] = { 0.375, 0.375, 5.0 };
      const double focal[3] = { 0.375, 0.375, 0.0 };
      CheckUniformBox(m, Parallel(eye, focal, up, 1.0), 8, 8, 1.3, lo, hi,
        "axis view -z: alpha = 1 - exp(-tau L)");
      const double eye2[3] = { 0.375, 0.375, -5.0 };
      CheckUniformBox(m, Parallel(eye2, focal, up, 1.0), 8, 8, 0.7, lo, hi, "axis view +z");
      const double eye3[3] = { 6.0, 0.375, 0.375 };
      const double focal3[3] = { 0.0, 0.375, 0.375 };
      CheckUniformBox(m, Parallel(eye3, focal3, upz, 1.0), 8, 8, 2.0, lo, hi, "axis view -x");
      // Finer: pixel centres at every multiple of 1/16.
      CheckUniformBox(m, Parallel(eye, focal, up, 1.0), 32, 32, 1.3, lo, hi, "axis view, 32 px");
    }
  }
}

void TestDiagonalView()
{
  const double lo[3] = { 0, 0, 0 };
  const double hi[3] = { 1, 1, 1 };
  for (int n : { 1, 3 })
  {
    Mesh m;
    const int dims[3] = { n, n, n };
    AddGrid(m, dims, lo, 1.0 / n, [](const double*) { return 0.5; });
    m.BuildNeighbors();
    // The centre pixel's ray runs along the main diagonal, the edge all six Kuhn tets share.
    const double eye[3] = { 4.0, 4.0, 4.0 };
    const double focal[3] = { 0.5, 0.5, 0.5 };
    const double up[3] = { 0, 0, 1 };
    CheckUniformBox(
      m, Parallel(eye, focal, up, 1.0), 33, 33, 1.1, lo, hi, "diagonal view through vertices");
    uvr::CellWalkRayCaster rc;
    rc.SetMesh(m.View(), m.Neighbors, m.Scalars.data());
    rc.SetTransferFunction(Constant(1.1));
    rc.SetView(ViewOf(Parallel(eye, focal, up, 1.0), 33, 33));
    Check(std::abs(rc.CastPixel(16, 16).A - -std::expm1(-1.1 * std::sqrt(3.0))) < 1e-6,
      "diagonal ray: chord sqrt(3)", rc.CastPixel(16, 16).A, -std::expm1(-1.1 * std::sqrt(3.0)));
    // A general perspective view.
    TestCamera c;
    const double e2[3] = { 2.3, -1.4, 1.9 };
    for (int k = 0; k < 3; ++k)
    {
      c.Position[k] = e2[k];
      c.FocalPoint[k] = 0.5;
    }
    c.ViewUp[0] = 0.1;
    c.ViewUp[1] = 0.2;
    c.ViewUp[2] = 1.0;
    c.ViewAngle = 40.0;
    CheckUniformBox(m, c, 24, 20, 0.9, lo, hi, "perspective general view");
  }
}

void TestNonConvex()
{
  const double lo[3] = { 0, 0, 0 };
  const double up[3] = { 0, 1, 0 };
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 1.0, 0.0, 0.0, 0.5);
  tf.AddNode(0.5, 0.0, 1.0, 0.0, 2.0);
  tf.AddNode(1.0, 0.0, 0.0, 1.0, 1.0);
  // Two separate cubes along the view axis, scalar 0.2 in one and 0.8 in the other.
  Mesh m;
  const int one[3] = { 1, 1, 1 };
  AddGrid(m, one, lo, 1.0, [](const double*) { return 0.2; });
  const double o2[3] = { 0, 0, 2 };
  AddGrid(m, one, o2, 1.0, [](const double*) { return 0.8; });
  m.BuildNeighbors();
  uvr::CellWalkRayCaster rc;
  rc.SetMesh(m.View(), m.Neighbors, m.Scalars.data());
  rc.SetTransferFunction(tf);
  const uvr::RGBA a = uvr::IntegrateSegment(tf, 0.2, 0.2, 1.0);
  const uvr::RGBA b = uvr::IntegrateSegment(tf, 0.8, 0.8, 1.0);
  for (int dir : { -1, 1 })
  {
    const double eye[3] = { 0.375, 0.375, dir < 0 ? 8.0 : -5.0 };
    const double focal[3] = { 0.375, 0.375, 1.5 };
    rc.SetView(ViewOf(Parallel(eye, focal, up, 1.0), 8, 8));
    uvr::RGBA want = dir < 0 ? b : a;
    uvr::CompositeFrontToBack(want, dir < 0 ? a : b);
    uvr::RayCastStats stats;
    for (int i = 3; i <= 5; ++i) // x = 0.25, 0.5, 0.75
    {
      const uvr::RGBA got = rc.CastPixel(i, 4, &stats);
      Check(std::abs(got.A - want.A) < 1e-9, "two cubes: alpha is the composite", got.A, want.A);
      Check(std::abs(got.R - want.R) < 1e-9, "two cubes: red (order matters)", got.R, want.R);
      Check(std::abs(got.G - want.G) < 1e-9, "two cubes: green", got.G, want.G);
    }
    Check(stats.Entries == 6, "two cubes: one walk per cube", double(stats.Entries), 6);
    CleanStats(stats, "two cubes");
  }
  // A C-shaped single component: the ray at x in (1, 2) leaves it and re-enters.
  Mesh c;
  const int dims[3] = { 2, 1, 3 };
  AddGrid(
    c, dims, lo, 1.0, [](const double*) { return 0.5; },
    [](int i, int, int k) { return !(i == 1 && k == 1); });
  c.BuildNeighbors();
  uvr::CellWalkRayCaster rc2;
  rc2.SetMesh(c.View(), c.Neighbors, c.Scalars.data());
  const double tau = 0.8;
  rc2.SetTransferFunction(Constant(tau));
  const double eye[3] = { 1.0, 0.5, 9.0 };
  const double focal[3] = { 1.0, 0.5, 0.0 };
  rc2.SetView(ViewOf(Parallel(eye, focal, up, 1.0), 16, 8)); // x = i/8 - 0.875 + 1
  uvr::RayCastStats stats;
  for (int i = 0; i < 16; ++i)
  {
    const double x = 1.0 + (2.0 * (i + 0.5) / 16 - 1.0) * 2.0;
    const double len = (x > 0.0 && x < 1.0) ? 3.0 : ((x > 1.0 && x < 2.0) ? 2.0 : 0.0);
    if (x == 0.0 || x == 1.0 || x == 2.0)
    {
      continue;
    }
    const double want = -std::expm1(-tau * len);
    const double got = rc2.CastPixel(i, 3, &stats).A;
    Check(std::abs(got - want) < 1e-9, "C shape: leaves and re-enters", got, want);
  }
  CleanStats(stats, "C shape");
}

void TestLinearField()
{
  const double lo[3] = { 0, 0, 0 };
  const double hi[3] = { 1, 1, 1 };
  auto field = [](const double* p) { return 0.3 * p[0] + 0.5 * p[1] + 0.9 * p[2]; };
  Mesh m;
  const int dims[3] = { 3, 3, 3 };
  AddGrid(m, dims, lo, 1.0 / 3.0, field);
  m.BuildNeighbors();
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 0.2, 0.3, 0.8, 0.5);
  tf.AddNode(0.8, 0.9, 0.9, 0.9, 4.0);
  tf.AddNode(1.7, 0.8, 0.1, 0.1, 1.0);
  TestCamera cam;
  const double eye[3] = { 2.2, 1.6, 2.9 };
  for (int k = 0; k < 3; ++k)
  {
    cam.Position[k] = eye[k];
    cam.FocalPoint[k] = 0.5;
  }
  cam.ViewAngle = 30.0;
  const int w = 24;
  const int h = 24;
  for (auto mode : { uvr::IntegrationMode::Exact, uvr::IntegrationMode::Averaged })
  {
    uvr::CellWalkRayCaster rc;
    rc.SetMesh(m.View(), m.Neighbors, m.Scalars.data());
    rc.SetTransferFunction(tf);
    rc.SetIntegrationMode(mode);
    rc.SetTerminationAlpha(2.0); // no early termination: compare the full integral
    rc.SetView(ViewOf(cam, w, h));
    uvr::RayCastStats stats;
    int covered = 0;
    for (int j = 0; j < h; ++j)
    {
      for (int i = 0; i < w; ++i)
      {
        const TestRay ray = MakeRay(cam, w, h, i, j);
        double t0;
        double t1;
        uvr::RGBA want;
        if (Chord(ray, lo, hi, t0, t1))
        {
          double p0[3];
          double p1[3];
          for (int k = 0; k < 3; ++k)
          {
            p0[k] = ray.O[k] + t0 * ray.D[k];
            p1[k] = ray.O[k] + t1 * ray.D[k];
          }
          // The field is linear everywhere, so the whole chord is one exact segment.
          want = uvr::IntegrateSegment(tf, field(p0), field(p1), t1 - t0);
          covered += want.A > 0;
        }
        const uvr::RGBA got = rc.CastPixel(i, j, &stats);
        if (mode == uvr::IntegrationMode::Exact)
        {
          Check(std::abs(got.R - want.R) < 1e-6 && std::abs(got.G - want.G) < 1e-6 &&
              std::abs(got.B - want.B) < 1e-6 && std::abs(got.A - want.A) < 1e-6,
            "linear field: walk = exact chord integral", got.A, want.A);
        }
        else
        {
          // Per-cell averaging is first order: close, not exact.
          Check(std::abs(got.A - want.A) < 0.05, "averaged mode is close", got.A, want.A);
        }
      }
    }
    Check(covered > 100, "linear field view covers pixels", covered, 100);
    CleanStats(stats, "linear field");
  }
}

void TestEyeInside()
{
  const double lo[3] = { 0, 0, 0 };
  const double hi[3] = { 1, 1, 1 };
  Mesh m;
  const int dims[3] = { 2, 2, 2 };
  AddGrid(m, dims, lo, 0.5, [](const double*) { return 0.5; });
  m.BuildNeighbors();
  TestCamera cam;
  const double eye[3] = { 0.4, 0.45, 0.55 };
  const double focal[3] = { 0.9, 0.6, 0.2 };
  for (int k = 0; k < 3; ++k)
  {
    cam.Position[k] = eye[k];
    cam.FocalPoint[k] = focal[k];
  }
  cam.ViewAngle = 90.0;
  cam.ClippingRange[0] = 0.05;
  cam.ClippingRange[1] = 50.0;
  CheckUniformBox(m, cam, 17, 13, 1.7, lo, hi, "eye inside: chord from the near plane");
  // The eye exactly on a grid vertex, looking along an axis; and a far plane inside the cube.
  TestCamera c2;
  const double e2[3] = { 0.5, 0.5, 0.5 };
  for (int k = 0; k < 3; ++k)
  {
    c2.Position[k] = e2[k];
    c2.FocalPoint[k] = e2[k];
  }
  c2.FocalPoint[2] = -1.0;
  c2.ViewAngle = 60.0;
  c2.ClippingRange[0] = 0.01;
  c2.ClippingRange[1] = 0.3;
  CheckUniformBox(m, c2, 9, 9, 1.7, lo, hi, "eye on a vertex, far plane inside");
  // Parallel projection with the near plane cutting the volume.
  const double up[3] = { 0, 1, 0 };
  const double pfocal[3] = { 0.375, 0.375, 0.0 };
  const double peye[3] = { 0.375, 0.375, 0.5 };
  TestCamera pc = Parallel(peye, pfocal, up, 1.0);
  pc.ClippingRange[0] = 0.2;
  CheckUniformBox(m, pc, 8, 8, 1.7, lo, hi, "parallel, near plane inside");
}

void TestDegenerate()
{
  const double lo[3] = { 0, 0, 0 };
  const double hi[3] = { 1, 1, 1 };
  Mesh m;
  const int dims[3] = { 1, 1, 1 };
  AddGrid(m, dims, lo, 1.0, [](const double*) { return 0.5; });
  m.BuildNeighbors();
  // Glue a flat tet onto every boundary triangle of the top face (z = 1): its fourth point is the
  // triangle's centroid, so it has zero volume and three boundary faces in the plane z = 1.
  const std::size_t nt = m.Tets.size() / 4;
  for (std::size_t t = 0; t < nt; ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      if (m.Neighbors[4 * t + f] >= 0)
      {
        continue;
      }
      std::int64_t ids[3];
      double c[3] = { 0, 0, 0 };
      bool top = true;
      for (int k = 0; k < 3; ++k)
      {
        ids[k] = m.Tets[4 * t + uvr::kTetFaceVertices[f][k]];
        top = top && m.Points[3 * ids[k] + 2] == 1.0;
        for (int a = 0; a < 3; ++a)
        {
          c[a] += m.Points[3 * ids[k] + a] / 3.0;
        }
      }
      if (!top)
      {
        continue;
      }
      const std::int64_t pid = static_cast<std::int64_t>(m.Points.size() / 3);
      m.Points.insert(m.Points.end(), c, c + 3);
      m.Scalars.push_back(0.5);
      const std::int64_t tet[4] = { ids[0], ids[1], ids[2], pid };
      m.Tets.insert(m.Tets.end(), tet, tet + 4);
    }
  }
  Check(
    m.Tets.size() / 4 == nt + 2, "two flat tets added", double(m.Tets.size() / 4), double(nt + 2));
  m.BuildNeighbors();
  const double up[3] = { 0, 1, 0 };
  const double eye[3] = { 0.375, 0.375, 5.0 };
  const double focal[3] = { 0.375, 0.375, 0.0 };
  CheckUniformBox(
    m, Parallel(eye, focal, up, 1.0), 8, 8, 1.3, lo, hi, "flat tets on the entry face");
  CheckUniformBox(
    m, Parallel(eye, focal, up, 1.0), 29, 31, 1.3, lo, hi, "flat tets, off-grid pixels");
  const double eye2[3] = { 0.375, 0.375, -5.0 };
  CheckUniformBox(
    m, Parallel(eye2, focal, up, 1.0), 29, 31, 1.3, lo, hi, "flat tets on the exit face");
  const double eye3[3] = { 2.0, 1.5, 3.0 };
  const double focal3[3] = { 0.5, 0.5, 0.5 };
  CheckUniformBox(m, Parallel(eye3, focal3, up, 1.0), 29, 31, 1.3, lo, hi, "flat tets, oblique");
}

void TestImageAndTermination()
{
  const double lo[3] = { 0, 0, 0 };
  Mesh m;
  const int dims[3] = { 1, 1, 1 };
  AddGrid(m, dims, lo, 1.0, [](const double*) { return 0.5; });
  m.BuildNeighbors();
  uvr::CellWalkRayCaster rc;
  rc.SetMesh(m.View(), m.Neighbors, m.Scalars.data());
  rc.SetTransferFunction(Constant(0.6));
  rc.SetBackground(0.1, 0.2, 1.0);
  const double up[3] = { 0, 1, 0 };
  const double eye[3] = { 0.375, 0.375, 5.0 };
  const double focal[3] = { 0.375, 0.375, 0.0 };
  rc.SetView(ViewOf(Parallel(eye, focal, up, 1.0), 8, 8));
  std::vector<float> image;
  std::vector<float> volume;
  rc.Render(image, &volume);
  Check(image.size() == 8 * 8 * 4, "image size");
  const double a = -std::expm1(-0.6);
  const std::size_t in = 4 * (4 * 8 + 4);  // x = y = 0.5
  const std::size_t out = 4 * (0 * 8 + 0); // x = y = -0.5
  Check(std::abs(image[in + 0] - (0.9 * a + (1 - a) * 0.1)) < 1e-6, "over background: red",
    image[in], 0.9 * a + (1 - a) * 0.1);
  Check(std::abs(image[in + 2] - (0.1 * a + (1 - a) * 1.0)) < 1e-6, "over background: blue");
  Check(std::abs(image[in + 3] - a) < 1e-6, "image alpha = volume alpha");
  Check(std::abs(volume[in + 1] - 0.5 * a) < 1e-6, "raw volume premultiplied green");
  Check(image[out + 0] == 0.1f && image[out + 2] == 1.0f && image[out + 3] == 0.0f,
    "background where empty");
  // Rows rendered separately (as threads would) give the same image.
  std::vector<float> rows(image.size(), -1.0f);
  rc.RenderRows(0, 3, rows.data());
  rc.RenderRows(3, 8, rows.data());
  Check(rows == image, "RenderRows in pieces = Render");
  // Early termination.
  rc.SetTransferFunction(Constant(50.0));
  uvr::RayCastStats stats;
  const uvr::RGBA thick = rc.CastPixel(4, 4, &stats);
  Check(thick.A >= 0.995 && thick.A <= 1.0, "thick: alpha reaches the termination threshold",
    thick.A, 0.995);
  Check(stats.EarlyTerminations == 1, "thick: the ray terminated early",
    double(stats.EarlyTerminations), 1);
  // Degenerate cameras are refused.
  TestCamera bad = Parallel(eye, eye, up, 1.0);
  Check(
    !rc.SetView(ViewOf(bad, 8, 8)), "a view with no direction (eye on the focal point) is refused");
  Check(!rc.SetView(ViewOf(Parallel(eye, focal, up, 1.0), 0, 8)), "zero width is refused");
}

// Per-pixel far limits (opaque geometry): a limit halfway along each pixel's chord through a
// uniform cube halves its optical depth exactly, in parallel and perspective views; limits before
// the entry empty the pixel, limits beyond the exit and NaN change nothing; DistanceOfDepth
// agrees with the test's own rays. A NaN scalar makes its tets transparent.
void TestFarLimits()
{
  const double lo[3] = { 0, 0, 0 };
  const double hi[3] = { 1, 1, 1 };
  Mesh m;
  const int dims[3] = { 3, 3, 3 };
  AddGrid(m, dims, lo, 1.0 / 3, [](const double*) { return 0.5; });
  m.BuildNeighbors();
  const double tau = 1.7;
  TestCamera perspective;
  const double eye[3] = { 2.6, 1.9, 3.1 };
  const double up[3] = { 0, 0, 1 };
  for (int k = 0; k < 3; ++k)
  {
    perspective.Position[k] = eye[k];
    perspective.FocalPoint[k] = 0.5;
    perspective.ViewUp[k] = up[k];
  }
  perspective.ClippingRange[0] = 0.5;
  perspective.ClippingRange[1] = 20.0;
  TestCamera parallel = Parallel(eye, perspective.FocalPoint, up, 0.9);
  for (const TestCamera& cam : { perspective, parallel })
  {
    const int w = 23;
    const int h = 19;
    uvr::CellWalkRayCaster rc;
    rc.SetMesh(m.View(), m.Neighbors, m.Scalars.data());
    rc.SetTransferFunction(Constant(tau));
    rc.SetTerminationAlpha(1.0);
    Check(rc.SetView(ViewOf(cam, w, h)), "far limits: SetCamera");
    std::vector<float> half(static_cast<std::size_t>(w) * h);
    std::vector<float> before(half.size());
    std::vector<float> beyond(half.size());
    std::vector<float> none(half.size(), std::numeric_limits<float>::quiet_NaN());
    std::vector<double> chord(half.size(), 0.0);
    int covered = 0;
    for (int j = 0; j < h; ++j)
    {
      for (int i = 0; i < w; ++i)
      {
        const TestRay ray = MakeRay(cam, w, h, i, j);
        const std::size_t p = static_cast<std::size_t>(j) * w + i;
        double t0 = 0.0;
        double t1 = 0.0;
        const bool hit = Chord(ray, lo, hi, t0, t1) && t1 > t0;
        chord[p] = hit ? t1 - t0 : 0.0;
        covered += hit && t1 - t0 > 0.05;
        half[p] = static_cast<float>(hit ? 0.5 * (t0 + t1) : 1.0);
        before[p] = static_cast<float>(hit ? t0 - 0.01 : 1.0);
        beyond[p] = static_cast<float>(hit ? t1 + 0.01 : 1.0);
        // The kernel's depth conversion against the test's ray: the point at distance t from the
        // near plane lies at view depth (near distance + t) * (D . view direction).
        double vd[3], r[3], u[3];
        CameraFrame(cam, vd, r, u);
        const double cosine = ray.D[0] * vd[0] + ray.D[1] * vd[1] + ray.D[2] * vd[2];
        const double nearDistance = cam.ClippingRange[0] / (cam.ParallelProjection ? 1.0 : cosine);
        const double t = 2.5;
        const double z = NDCDepthOf(cam, (nearDistance + t) * cosine);
        Check(std::abs(rc.DistanceOfDepth(i, j, z) - t) < 1e-9, "DistanceOfDepth",
          rc.DistanceOfDepth(i, j, z), t);
      }
    }
    Check(covered > w * h / 8, "far limits: the view covers pixels", covered, w * h / 8);
    rc.SetPixelFarLimits(half.data());
    std::vector<float> image;
    CleanStats(rc.Render(image), "far limits: clean walk");
    for (std::size_t p = 0; p < half.size(); ++p)
    {
      const double depth = -std::log1p(-static_cast<double>(image[4 * p + 3]));
      Check(std::abs(depth - 0.5 * tau * chord[p]) < 1e-5,
        "a limit halfway halves the optical depth", depth, 0.5 * tau * chord[p]);
    }
    const int pi = w / 2;
    const int pj = h / 2;
    const std::size_t pc = static_cast<std::size_t>(pj) * w + pi;
    Check(chord[pc] > 0.5, "far limits: the centre pixel crosses the cube", chord[pc], 0.5);
    Check(std::abs(rc.CastPixel(pi, pj).A - image[4 * pc + 3]) < 1e-6,
      "CastPixel honours the far limits");
    rc.SetPixelFarLimits(before.data());
    rc.Render(image);
    double most = 0.0;
    for (std::size_t p = 0; p < half.size(); ++p)
    {
      most = std::max(most, static_cast<double>(image[4 * p + 3]));
    }
    Check(most == 0.0, "a limit before the entry empties the pixel", most, 0.0);
    for (const std::vector<float>* limits : { &beyond, &none })
    {
      rc.SetPixelFarLimits(limits->data());
      rc.Render(image);
      for (std::size_t p = 0; p < half.size(); ++p)
      {
        Check(std::abs(image[4 * p + 3] - -std::expm1(-tau * chord[p])) < 1e-6,
          "limits beyond the exit (or NaN) change nothing", image[4 * p + 3],
          -std::expm1(-tau * chord[p]));
      }
    }
    rc.SetPixelFarLimits(nullptr);
    Check(std::abs(rc.CastPixel(pi, pj).A - -std::expm1(-tau * chord[pc])) < 1e-6,
      "nullptr removes the limits");
  }
  // A NaN scalar: the tets around the point are transparent, the others not.
  Mesh nan = m;
  const std::size_t centre = 1 + 4 * 1 + 16 * 1; // grid point (1, 1, 1)
  nan.Scalars[centre] = std::numeric_limits<double>::quiet_NaN();
  uvr::CellWalkRayCaster rc;
  rc.SetMesh(nan.View(), nan.Neighbors, nan.Scalars.data());
  rc.SetTransferFunction(Constant(tau));
  const double eyeZ[3] = { 0.5, 0.5, 5.0 };
  const double focalZ[3] = { 0.5, 0.5, 0.0 };
  const double upY[3] = { 0, 1, 0 };
  rc.SetView(ViewOf(Parallel(eyeZ, focalZ, upY, 0.5), 16, 16));
  std::vector<float> image;
  rc.Render(image);
  bool finite = true;
  for (float v : image)
  {
    finite = finite && std::isfinite(v);
  }
  Check(finite, "NaN scalar: the image stays finite");
  // Pixel (5, 5) runs down x = y = 0.34375, local (u, u) = (0.03125, 0.03125) in the cube column
  // (1, 1): all 6 tets of cube (1, 1, 1) use the NaN point (their corner 0); in cube (1, 1, 0) it
  // is corner (0, 0, 1), used by the 2 tets whose Kuhn path starts along z, which the ray is in for
  // local z > u. What stays: cube (1, 1, 2) and the first u of cube (1, 1, 0).
  const double got = -std::log1p(-static_cast<double>(image[4 * (5 * 16 + 5) + 3]));
  const double want = tau * (1.0 + 0.03125) / 3.0;
  Check(std::abs(got - want) < 1e-6, "NaN scalar: its tets are transparent", got, want);
}

// Two 2x2x2 blocks of Kuhn-split cubes side by side, x in [0, 2] and [2, 4], each with its own
// points on the plane x = 2 (a seam glued without merging). Joined by uvr::FaceAdjacency, a field
// continuous across the seam renders as the merged block does, one walk per ray; a field that
// jumps across it (or is NaN on one side) keeps both sides' own values: the picture is the
// composite of the two blocks rendered alone.
void TestSeams()
{
  const int n[3] = { 2, 2, 2 };
  const int whole[3] = { 4, 2, 2 };
  const double o0[3] = { 0, 0, 0 };
  const double o1[3] = { 2, 0, 0 };
  auto field = [](const double* p) { return 0.25 * p[0] + 0.1 * p[1] * p[2]; };
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 0.9, 0.5, 0.1, 0.2);
  tf.AddNode(2.0, 0.1, 0.5, 0.9, 1.5);
  const double eye[3] = { -5.0, 1.03, 0.97 };
  const double focal[3] = { 2.0, 1.03, 0.97 };
  const double up[3] = { 0, 0, 1 };
  auto render = [&](const Mesh& m, const std::vector<std::int64_t>& neighbors,
                  const std::int64_t* joined, std::vector<float>& image)
  {
    uvr::CellWalkRayCaster rc;
    rc.SetMesh(m.View(), neighbors, m.Scalars.data(), joined);
    rc.SetTransferFunction(tf);
    rc.SetView(
      ViewOf(Parallel(eye, focal, up, 1.2), 17, 17)); // odd: the middle rows run in the cube faces
    return rc.Render(image);
  };
  Mesh merged;
  AddGrid(merged, whole, o0, 1.0, field);
  merged.BuildNeighbors();
  Mesh first, second;
  AddGrid(first, n, o0, 1.0, field);
  AddGrid(second, n, o1, 1.0, field);
  first.BuildNeighbors();
  second.BuildNeighbors();
  for (int jump = 0; jump < 3; ++jump)
  {
    Mesh seam;
    AddGrid(seam, n, o0, 1.0, field);
    const std::size_t half = seam.Scalars.size();
    AddGrid(seam, n, o1, 1.0,
      [&](const double* p)
      {
        return jump == 0 ? field(p)
          : jump == 1    ? field(p) + 0.5
                         : std::numeric_limits<double>::quiet_NaN();
      });
    uvr::FaceAdjacency adjacency;
    adjacency.Build(seam.View());
    Check(adjacency.GetNumberOfJoinedSeamFaces() == 16, "the seam's 8 triangles are joined",
      static_cast<double>(adjacency.GetNumberOfJoinedSeamFaces()), 16.0);
    std::vector<float> image, expected;
    const uvr::RayCastStats stats =
      render(seam, adjacency.Neighbors(), adjacency.JoinedTets().data(), image);
    Check(stats.DeadEnds == 0, "seam: no dead ends", static_cast<double>(stats.DeadEnds), 0.0);
    if (jump == 0)
    {
      const uvr::RayCastStats whole = render(merged, merged.Neighbors, nullptr, expected);
      Check(stats.Entries == whole.Entries, "continuous across the seam: one walk a ray, as merged",
        static_cast<double>(stats.Entries), static_cast<double>(whole.Entries));
    }
    else
    {
      // The second block alone, with the values it has in the seam mesh, composited behind the
      // first.
      Mesh back = second;
      std::copy(seam.Scalars.begin() + static_cast<std::ptrdiff_t>(half), seam.Scalars.end(),
        back.Scalars.begin());
      std::vector<float> front, behind;
      render(first, first.Neighbors, nullptr, front);
      render(back, back.Neighbors, nullptr, behind);
      expected.assign(front.size(), 0.0f);
      for (std::size_t p = 0; p < front.size() / 4; ++p)
      {
        // Over a black background the RGB is the premultiplied colour: front + (1 - aFront) * back.
        for (int c = 0; c < 4; ++c)
        {
          expected[4 * p + c] = front[4 * p + c] + (1.0f - front[4 * p + 3]) * behind[4 * p + c];
        }
      }
    }
    double worst = 0.0;
    for (std::size_t v = 0; v < image.size(); ++v)
    {
      worst = std::max(worst, static_cast<double>(std::abs(image[v] - expected[v])));
    }
    const char* what[3] = { "continuous seam: the merged block's picture",
      "a jump across the seam: each side's own values",
      "NaN on one side of the seam: that side transparent" };
    Check(worst < 2e-6, what[jump], worst, 0.0);
  }
}

void Bench()
{
  const char* env = std::getenv("UVR_BENCH");
  if (!env || std::string(env) != "1")
  {
    return;
  }
  Mesh m;
  const int dims[3] = { 26, 26, 25 };
  const double lo[3] = { 0, 0, 0 };
  AddGrid(m, dims, lo, 1.0 / 26, [](const double* p) { return p[0] * p[1] + p[2]; });
  m.BuildNeighbors();
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 0.2, 0.3, 0.8, 0.5);
  tf.AddNode(1.0, 0.9, 0.9, 0.9, 3.0);
  tf.AddNode(2.0, 0.8, 0.1, 0.1, 1.0);
  uvr::CellWalkRayCaster rc;
  rc.SetMesh(m.View(), m.Neighbors, m.Scalars.data());
  rc.SetTransferFunction(tf);
  TestCamera cam;
  const double eye[3] = { 2.2, 1.6, 2.9 };
  for (int k = 0; k < 3; ++k)
  {
    cam.Position[k] = eye[k];
    cam.FocalPoint[k] = 0.5;
  }
  std::vector<float> image;
  const auto t0 = std::chrono::steady_clock::now();
  rc.SetView(ViewOf(cam, 64, 64));
  const auto t1 = std::chrono::steady_clock::now();
  const uvr::RayCastStats s = rc.Render(image);
  const auto t2 = std::chrono::steady_clock::now();
  std::printf(
    "bench: %zu tets, %zu boundary faces, 64x64: SetCamera %.2f ms, Render %.2f ms, %lld steps\n",
    m.Tets.size() / 4, rc.GetNumberOfBoundaryFaces(),
    std::chrono::duration<double, std::milli>(t1 - t0).count(),
    std::chrono::duration<double, std::milli>(t2 - t1).count(), static_cast<long long>(s.Steps));
}
}

// SetTetVisibility: tets marked transparent are crossed but not integrated. With a transfer
// function that is zero below 0.5 and a mask of exactly the tets whose scalars stay below it, the
// image is the same to the bit; marking every tet transparent empties it.
void TestTetVisibility()
{
  const double lo[3] = { 0, 0, 0 };
  Mesh m;
  const int dims[3] = { 4, 4, 4 };
  AddGrid(m, dims, lo, 0.25, [](const double* p) { return p[0]; }); // 0 .. 1 along x
  m.BuildNeighbors();
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 0.9, 0.5, 0.1, 0.0);
  tf.AddNode(0.5, 0.9, 0.5, 0.1, 0.0);
  tf.AddNode(1.0, 0.2, 0.4, 0.8, 3.0);
  const std::size_t nt = m.Tets.size() / 4;
  std::vector<unsigned char> visible(nt), none(nt, 0);
  std::size_t hidden = 0;
  for (std::size_t t = 0; t < nt; ++t)
  {
    double top = 0.0;
    for (int k = 0; k < 4; ++k)
    {
      top = std::max(top, m.Scalars[m.Tets[4 * t + k]]);
    }
    visible[t] = top > 0.5;
    hidden += !visible[t];
  }
  Check(hidden > 0 && hidden < nt, "some tets are transparent", double(hidden), double(nt));
  uvr::CellWalkRayCaster rc;
  rc.SetMesh(m.View(), m.Neighbors, m.Scalars.data());
  rc.SetTransferFunction(tf);
  const double up[3] = { 0, 1, 0 };
  const double eye[3] = { 3.0, 2.0, 4.0 };
  const double focal[3] = { 0.5, 0.5, 0.5 };
  TestCamera cam;
  for (int k = 0; k < 3; ++k)
  {
    cam.Position[k] = eye[k];
    cam.FocalPoint[k] = focal[k];
    cam.ViewUp[k] = up[k];
  }
  cam.ClippingRange[0] = 0.1;
  cam.ClippingRange[1] = 100.0;
  Check(rc.SetView(ViewOf(cam, 24, 24)), "SetCamera accepts the camera");
  std::vector<float> all, masked, empty;
  rc.Render(all);
  rc.SetTetVisibility(visible.data());
  rc.Render(masked);
  rc.SetTetVisibility(none.data());
  rc.Render(empty);
  float alpha = 0.0f;
  for (std::size_t p = 3; p < all.size(); p += 4)
  {
    alpha = std::max(alpha, all[p]);
  }
  Check(alpha > 0.1f, "the view sees the opaque half", alpha, 0.1);
  Check(masked == all, "skipping the transparent tets changes no pixel");
  float emptyAlpha = 0.0f;
  for (std::size_t p = 3; p < empty.size(); p += 4)
  {
    emptyAlpha = std::max(emptyAlpha, empty[p]);
  }
  Check(emptyAlpha == 0.0f, "every tet marked transparent: nothing is drawn", emptyAlpha, 0.0);
}

int main()
{
  TestAxisViews();
  TestDiagonalView();
  TestNonConvex();
  TestLinearField();
  TestEyeInside();
  TestDegenerate();
  TestImageAndTermination();
  TestFarLimits();
  TestTetVisibility();
  TestSeams();
  Bench();
  return uvrtest::Finish("TestCellWalkRayCaster");
}
