// Unit test of uvr::PolyhedronTetrahedralizer (TetGen): cube and non-convex L-shaped prism from
// polygon faces, the Schoenhardt polyhedron, consistent face triangulation, failure reporting, and
// the fallback for linear cells the table split rejects, inside a glued mesh.
#include "uvrPolyhedronTetrahedralizer.h"

#include "uvrExactPredicates.h"
#include "uvrTestTetrahedralization.h"
#include "uvrTetMeshVerifier.h"
#include "uvrUnitTest.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace
{
using Ids = std::vector<std::int64_t>;
using uvr::LinearCellType;
using uvrtest::Check;
using uvrtest::Near;
using uvrtest::ResolveSteiner;
using uvrtest::Verify;

struct Polyhedron
{
  std::vector<double> Points; // by global id
  std::vector<Ids> Faces;     // global ids
};

// Runs the tetrahedralizer and checks the result against the rule's triangulation of the faces.
void CheckPolyhedron(
  const Polyhedron& p, double volume, const std::string& what, int* steinerOut = nullptr)
{
  Ids ids, offsets = { 0 }, boundary;
  for (const Ids& f : p.Faces)
  {
    ids.insert(ids.end(), f.begin(), f.end());
    offsets.push_back(static_cast<std::int64_t>(ids.size()));
    uvr::PolyhedronTetrahedralizer::TriangulateFace(
      f.data(), static_cast<int>(f.size()), p.Points.data(), boundary);
  }
  Ids tets;
  std::vector<uvr::SteinerPoint> steiner;
  uvr::PolyhedronTetrahedralizer tetrahedralizer;
  const uvr::PolyhedronReport r = tetrahedralizer.Tetrahedralize(ids.data(), offsets.data(),
    static_cast<std::int64_t>(p.Faces.size()), p.Points.data(), tets, steiner);
  Check(r.Ok, what + ": Ok (" + r.Error + ")");
  Check(r.TetsAppended == static_cast<int>(tets.size() / 4) &&
      r.SteinerPointsAdded == static_cast<int>(steiner.size()),
    what + ": report counts match the output");
  std::vector<double> points = p.Points;
  ResolveSteiner(points, tets, steiner);
  const uvr::TetMeshReport v = Verify(points, tets, &boundary);
  Check(v.IsClean(), what + ": verifier clean against the face triangulation: " + v.Summary());
  Check(Near(v.TotalVolume, volume, 1e-12), what + ": volume " + std::to_string(v.TotalVolume));
  if (steinerOut)
  {
    *steinerOut = r.SteinerPointsAdded;
  }
}

Polyhedron Cube(const std::vector<int>& perm, bool flipSome)
{
  Polyhedron p;
  const double c[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  p.Points.assign(24, 0.0);
  for (int i = 0; i < 8; ++i)
  {
    std::copy(c[i], c[i] + 3, p.Points.begin() + 3 * perm[i]);
  }
  const int faces[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 },
    { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };
  for (int f = 0; f < 6; ++f)
  {
    Ids face;
    for (int k : faces[f])
    {
      face.push_back(perm[k]);
    }
    if (flipSome && f % 2)
    {
      std::reverse(face.begin(), face.end());
    }
    p.Faces.push_back(face);
  }
  return p;
}

// L-shaped hexagon (area 3) extruded to height 1: non-convex caps.
Polyhedron LPrism(const std::vector<int>& perm)
{
  const double xy[6][2] = { { 0, 0 }, { 2, 0 }, { 2, 1 }, { 1, 1 }, { 1, 2 }, { 0, 2 } };
  Polyhedron p;
  p.Points.assign(36, 0.0);
  for (int z = 0; z < 2; ++z)
  {
    for (int i = 0; i < 6; ++i)
    {
      const int g = perm[6 * z + i];
      p.Points[3 * g] = xy[i][0];
      p.Points[3 * g + 1] = xy[i][1];
      p.Points[3 * g + 2] = z;
    }
  }
  Ids bottom, top;
  for (int i = 0; i < 6; ++i)
  {
    bottom.push_back(perm[5 - i]);
    top.push_back(perm[6 + i]);
  }
  p.Faces = { bottom, top };
  for (int i = 0; i < 6; ++i)
  {
    const int j = (i + 1) % 6;
    p.Faces.push_back({ perm[i], perm[j], perm[6 + j], perm[6 + i] });
  }
  return p;
}

void TestCube()
{
  std::mt19937 rng(5);
  std::vector<int> perm(8);
  std::iota(perm.begin(), perm.end(), 0);
  for (int trial = 0; trial < 20; ++trial)
  {
    int steinerPoints = -1;
    CheckPolyhedron(
      Cube(perm, trial % 2 == 1), 1.0, "cube trial " + std::to_string(trial), &steinerPoints);
    Check(steinerPoints == 0, "cube: TetGen needs no Steiner point");
    std::shuffle(perm.begin(), perm.end(), rng);
  }
}

std::set<std::array<std::int64_t, 3>> Keys(const Ids& tris)
{
  std::set<std::array<std::int64_t, 3>> keys;
  for (std::size_t t = 0; t + 2 < tris.size(); t += 3)
  {
    std::array<std::int64_t, 3> k = { tris[t], tris[t + 1], tris[t + 2] };
    std::sort(k.begin(), k.end());
    keys.insert(k);
  }
  return keys;
}

void TestLPrism()
{
  std::mt19937 rng(9);
  std::vector<int> perm(12);
  std::iota(perm.begin(), perm.end(), 0);
  int earCases = 0;
  for (int trial = 0; trial < 30; ++trial)
  {
    const Polyhedron p = LPrism(perm);
    CheckPolyhedron(p, 3.0, "L prism trial " + std::to_string(trial));

    // Caps: valid triangulation (4 triangles, all wound like the face, area 3) and the same
    // triangles when the face is seen from the other side.
    for (int cap = 0; cap < 2; ++cap)
    {
      const Ids& face = p.Faces[cap];
      Ids tris, reversedTris;
      uvr::PolyhedronTetrahedralizer::TriangulateFace(face.data(), 6, p.Points.data(), tris);
      Ids reversed(face.rbegin(), face.rend());
      uvr::PolyhedronTetrahedralizer::TriangulateFace(
        reversed.data(), 6, p.Points.data(), reversedTris);
      double area = 0;
      int wrongWinding = 0;
      const double sign = cap == 0 ? -1.0 : 1.0; // the bottom face winds clockwise seen from above
      for (std::size_t t = 0; t < tris.size(); t += 3)
      {
        const double* a = &p.Points[3 * tris[t]];
        const double* b = &p.Points[3 * tris[t + 1]];
        const double* c = &p.Points[3 * tris[t + 2]];
        const double z = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
        area += sign * z;
        wrongWinding += sign * z <= 0;
      }
      Check(tris.size() == 12 && wrongWinding == 0 && Near(area, 3.0, 1e-14),
        "L cap: 4 triangles, same winding, area 3");
      Check(Keys(tris) == Keys(reversedTris), "L cap: same triangles from both sides");
      // The fan from the smallest id is invalid unless that vertex sees the whole L: then ears are
      // used.
      const std::int64_t smallest = *std::min_element(face.begin(), face.end());
      earCases += std::count(tris.begin(), tris.end(), smallest) < 4;
    }
    std::shuffle(perm.begin(), perm.end(), rng);
  }
  Check(earCases > 0, "some L caps needed ear clipping (the non-convex path was exercised)");
}

// The Schoenhardt polyhedron: twisted wedge whose cyclic quad diagonals are reflex. No split
// without interior points exists, so TetGen must add at least one.
void TestSchoenhardt()
{
  Polyhedron p;
  p.Points = { 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 1, 1, 1, 0, 1 };
  const double c = 1.0 / 3, cs = std::cos(-0.5), sn = std::sin(-0.5);
  for (int i = 3; i < 6; ++i)
  {
    double* q = &p.Points[3 * i];
    const double x = q[0] - c, y = q[1] - c;
    q[0] = c + cs * x - sn * y;
    q[1] = c + sn * x + cs * y;
  }
  p.Faces = { { 0, 1, 2 }, { 3, 5, 4 }, { 0, 3, 4 }, { 0, 4, 1 }, { 1, 4, 5 }, { 1, 5, 2 },
    { 2, 5, 3 }, { 2, 3, 0 } };
  // Height 1 and congruent caps of area 1/2, twisted: the volume is fixed by the triangulated
  // surface.
  Ids tris;
  for (const Ids& f : p.Faces)
  {
    tris.insert(tris.end(), f.begin(), f.end());
  }
  const double o[3] = { 0, 0, 0 };
  double volume = 0;
  for (std::size_t t = 0; t < tris.size(); t += 3)
  {
    volume += uvr::SignedTetVolume(
      o, &p.Points[3 * tris[t]], &p.Points[3 * tris[t + 1]], &p.Points[3 * tris[t + 2]]);
  }
  int steinerPoints = 0;
  CheckPolyhedron(p, volume, "Schoenhardt polyhedron", &steinerPoints);
  Check(steinerPoints >= 1, "Schoenhardt polyhedron: TetGen adds an interior point");
}

void TestFailures()
{
  uvr::PolyhedronTetrahedralizer tetrahedralizer;
  const auto run = [&](const Polyhedron& p, Ids& tets, std::vector<uvr::SteinerPoint>& steiner)
  {
    Ids ids, offsets = { 0 };
    for (const Ids& f : p.Faces)
    {
      ids.insert(ids.end(), f.begin(), f.end());
      offsets.push_back(static_cast<std::int64_t>(ids.size()));
    }
    return tetrahedralizer.Tetrahedralize(ids.data(), offsets.data(),
      static_cast<std::int64_t>(p.Faces.size()), p.Points.data(), tets, steiner);
  };
  std::vector<int> identity(8);
  std::iota(identity.begin(), identity.end(), 0);
  {
    // Node 6 pushed through the bottom face: the surface intersects itself.
    Polyhedron p = Cube(identity, false);
    p.Points[18] = 0.3;
    p.Points[19] = 0.4;
    p.Points[20] = -0.5;
    Ids tets = { 7, 7, 7, 7 };
    std::vector<uvr::SteinerPoint> steiner;
    const uvr::PolyhedronReport r = run(p, tets, steiner);
    Check(!r.Ok && !r.Error.empty() && tets.size() == 4 && steiner.empty(),
      "self-intersecting surface: error reported, nothing appended (" + r.Error + ")");
  }
  {
    Polyhedron p = Cube(identity, false);
    p.Faces.pop_back(); // open surface
    Ids tets;
    std::vector<uvr::SteinerPoint> steiner;
    const uvr::PolyhedronReport r = run(p, tets, steiner);
    Check(!r.Ok && tets.empty(), "open surface: error reported (" + r.Error + ")");
  }
  {
    Ids tets;
    std::vector<uvr::SteinerPoint> steiner;
    const uvr::PolyhedronReport r =
      tetrahedralizer.Tetrahedralize(nullptr, nullptr, 0, nullptr, tets, steiner);
    Check(!r.Ok && tets.empty(), "null input: error reported");
  }
}

// Strongly distorted hexes (random ids, nodes moved up to 0.5) for which the table split finds no
// valid split, but whose rule-triangulated surface does not self-intersect: TetGen must handle
// every one, with the rule's boundary and the exact volume. The first one is also glued to a
// neighbour split by CellSplitter, to show both paths triangulate the shared face alike.
void TestFallbackHexes()
{
  const double cube[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  uvr::CellSplitter splitter;
  uvr::PolyhedronTetrahedralizer tetrahedralizer;
  int found = 0, glued = 0;
  for (int trial = 0; trial < 20000 && found < 12; ++trial)
  {
    Ids ids(8);
    std::iota(ids.begin(), ids.end(), 0);
    std::shuffle(ids.begin(), ids.end(), rng);
    std::vector<double> points(24);
    for (int i = 0; i < 8; ++i)
      for (int k = 0; k < 3; ++k)
        points[3 * ids[i] + k] = cube[i][k] + jitter(rng);
    Ids tets;
    std::vector<uvr::SteinerPoint> steiner;
    if (!splitter.Split(LinearCellType::Hexahedron, ids.data(), points.data(), tets, steiner)
           .SelfIntersecting)
    {
      continue;
    }
    Ids boundary;
    uvr::CellSplitter::AppendBoundaryTriangles(LinearCellType::Hexahedron, ids.data(), boundary);
    if (uvr::TriangleSurfaceSelfIntersects(
          points.data(), boundary.data(), static_cast<std::int64_t>(boundary.size() / 3)))
    {
      continue; // genuinely broken cell: nothing can fix it
    }
    ++found;
    const std::string what = "distorted hex " + std::to_string(found);
    const double o[3] = { 0, 0, 0 };
    double volume = 0;
    for (std::size_t t = 0; t < boundary.size(); t += 3)
      volume += uvr::SignedTetVolume(
        o, &points[3 * boundary[t]], &points[3 * boundary[t + 1]], &points[3 * boundary[t + 2]]);

    tets.clear();
    steiner.clear();
    const uvr::PolyhedronReport r = tetrahedralizer.TetrahedralizeCell(
      LinearCellType::Hexahedron, ids.data(), points.data(), tets, steiner);
    Check(r.Ok, what + ": TetGen fallback Ok (" + r.Error + ")");
    if (found == 1 && r.Ok)
    {
      // Neighbour across face (1,2,6,5): the same four nodes, the other four moved 2 along x.
      const std::int64_t base = 8;
      const int shared[4] = { 1, 2, 6, 5 };
      for (int s = 0; s < 4; ++s)
      {
        for (int k = 0; k < 3; ++k)
          points.push_back(points[3 * ids[shared[s]] + k] + (k == 0 ? 2.0 : 0.0));
      }
      // New ids: 8 = node1 + x, 9 = node2 + x, 10 = node6 + x, 11 = node5 + x.
      const Ids neighbour = { ids[1], base, base + 1, ids[2], ids[5], base + 3, base + 2, ids[6] };
      const uvr::CellSplitReport nr =
        splitter.Split(LinearCellType::Hexahedron, neighbour.data(), points.data(), tets, steiner);
      if (!nr.SelfIntersecting)
      {
        ++glued;
        Ids all;
        for (const Ids* cell : { static_cast<const Ids*>(&ids), &neighbour })
          uvr::CellSplitter::AppendBoundaryTriangles(LinearCellType::Hexahedron, cell->data(), all);
        // Drop the shared face's two triangles (they appear once from each cell).
        std::map<std::array<std::int64_t, 3>, int> count;
        for (std::size_t t = 0; t < all.size(); t += 3)
        {
          std::array<std::int64_t, 3> k = { all[t], all[t + 1], all[t + 2] };
          std::sort(k.begin(), k.end());
          ++count[k];
        }
        Ids outer;
        for (const auto& kv : count)
          if (kv.second == 1)
            outer.insert(outer.end(), kv.first.begin(), kv.first.end());
        Check(count.size() * 3 == outer.size() + 6,
          what + ": shared face triangulated alike by both paths");
        std::vector<double> pts = points;
        Ids both = tets;
        ResolveSteiner(pts, both, steiner);
        const uvr::TetMeshReport v = Verify(pts, both, &outer);
        Check(v.IsClean(), what + " glued to a table-split neighbour: " + v.Summary());
      }
      continue;
    }
    ResolveSteiner(points, tets, steiner);
    const uvr::TetMeshReport v = Verify(points, tets, &boundary);
    Check(v.IsClean(), what + ": boundary is the rule's triangulation: " + v.Summary());
    Check(Near(v.TotalVolume, volume, 1e-12),
      what + ": volume " + std::to_string(v.TotalVolume) + " vs " + std::to_string(volume));
  }
  Check(found >= 10, "found " + std::to_string(found) + " distorted hexes the table split rejects");
  Check(glued == 1, "the glued fallback check ran");
}
}

int main()
{
  TestCube();
  TestLPrism();
  TestSchoenhardt();
  TestFailures();
  TestFallbackHexes();
  return uvrtest::Finish("TestPolyhedronTetrahedralizer");
}
