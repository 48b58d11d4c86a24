// Unit test of uvr::CellSplitter: counts, orientation, exact volumes, and crack-free gluing of
// neighbours under every (or many random) global id permutations, checked with the verifier.
#include "uvrCellSplit.h"
#include "uvrExactPredicates.h"
#include "uvrTestMesh.h"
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

struct Cell
{
  LinearCellType Type;
  Ids Nodes; // global ids
};

// A mesh under construction: points by global id (OwnedMesh::Points), cells, split result (Tets).
struct Mesh : uvrtest::OwnedMesh
{
  std::vector<Cell> Cells;
  std::vector<uvr::SteinerPoint> Steiner;
  int SteinerAdded = 0, Inverted = 0, Zero = 0, SelfIntersecting = 0;

  std::int64_t NumberOfPoints() const { return static_cast<std::int64_t>(Points.size() / 3); }

  void SplitAll()
  {
    uvr::CellSplitter splitter;
    for (const Cell& c : Cells)
    {
      const uvr::CellSplitReport r =
        splitter.Split(c.Type, c.Nodes.data(), Points.data(), Tets, Steiner);
      Check(r.Ok, "Split returned Ok");
      SteinerAdded += r.SteinerPointsAdded;
      Inverted += r.InvertedFixed;
      Zero += r.ZeroVolumeDropped;
      SelfIntersecting += r.SelfIntersecting;
    }
    ResolveSteiner();
  }

  // Steiner ids -1-k become new points appended after the global ones.
  void ResolveSteiner() { uvrtest::ResolveSteiner(Points, Tets, Steiner); }

  uvr::TetMeshReport Verify(const Ids& boundary) const
  {
    return uvrtest::Verify(Points, Tets, &boundary);
  }
};

// Polygon faces (global ids) of all cells; those occurring once are the boundary, fanned by the
// rule. Only valid when neighbours share whole faces (same polygon).
Ids BoundaryFromUnsharedFaces(const std::vector<Cell>& cells)
{
  std::map<Ids, std::pair<int, Ids>> faces;
  for (const Cell& c : cells)
  {
    std::vector<int> nodes, offsets;
    uvr::CellSplitter::GetFaces(c.Type, nodes, offsets);
    for (std::size_t f = 0; f + 1 < offsets.size(); ++f)
    {
      Ids face;
      for (int k = offsets[f]; k < offsets[f + 1]; ++k)
      {
        face.push_back(c.Nodes[nodes[k]]);
      }
      Ids key = face;
      std::sort(key.begin(), key.end());
      auto& entry = faces[key];
      ++entry.first;
      entry.second = face;
    }
  }
  Ids tris;
  for (const auto& kv : faces)
  {
    if (kv.second.first == 1)
    {
      uvr::CellSplitter::AppendFanTriangulation(
        kv.second.second.data(), static_cast<int>(kv.second.second.size()), tris);
    }
  }
  return tris;
}

// Volume enclosed by an outward triangulated surface (divergence theorem), independent of the
// split.
double SurfaceVolume(const Ids& tris, const double* points)
{
  const double o[3] = { 0, 0, 0 };
  double v = 0;
  for (std::size_t t = 0; t + 2 < tris.size(); t += 3)
  {
    v += uvr::SignedTetVolume(
      o, points + 3 * tris[t], points + 3 * tris[t + 1], points + 3 * tris[t + 2]);
  }
  return v;
}

double TetVolume(const Ids& tets, const double* points, int* nonPositive)
{
  double v = 0;
  for (std::size_t t = 0; t + 3 < tets.size(); t += 4)
  {
    const double* p[4] = { points + 3 * tets[t], points + 3 * tets[t + 1], points + 3 * tets[t + 2],
      points + 3 * tets[t + 3] };
    *nonPositive += uvr::Orient3D(p[0], p[1], p[2], p[3]) <= 0;
    v += uvr::SignedTetVolume(p[0], p[1], p[2], p[3]);
  }
  return v;
}

// ---- canonical cells --------------------------------------------------------------------------

struct Canonical
{
  const char* Name;
  LinearCellType Type;
  std::vector<std::array<double, 3>> Nodes;
  double Volume;
  int Tets; // expected count for identity ids (hex: see below)
};

std::vector<Canonical> CanonicalCells()
{
  std::vector<Canonical> cells;
  cells.push_back({ "tetra", LinearCellType::Tetra,
    { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }, 1.0 / 6, 1 });
  cells.push_back({ "hexahedron", LinearCellType::Hexahedron,
    { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 1, 1, 1 },
      { 0, 1, 1 } },
    1.0, 6 });
  cells.push_back({ "voxel", LinearCellType::Voxel,
    { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 0, 1, 1 },
      { 1, 1, 1 } },
    1.0, 6 });
  // VTK wedge: (0,1,2) normal points away from (3,4,5).
  cells.push_back({ "wedge", LinearCellType::Wedge,
    { { 0, 0, 0 }, { 0, 1, 0 }, { 1, 0, 0 }, { 0, 0, 1 }, { 0, 1, 1 }, { 1, 0, 1 } }, 0.5, 3 });
  cells.push_back({ "pyramid", LinearCellType::Pyramid,
    { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0.5, 0.5, 1 } }, 1.0 / 3, 2 });
  const double pi = std::acos(-1.0);
  for (int n : { 5, 6 })
  {
    Canonical c{ n == 5 ? "pentagonal prism" : "hexagonal prism",
      n == 5 ? LinearCellType::PentagonalPrism : LinearCellType::HexagonalPrism, {},
      0.5 * n * std::sin(2 * pi / n), 3 * (n - 2) };
    for (int z = 0; z < 2; ++z)
    {
      for (int i = 0; i < n; ++i)
      {
        c.Nodes.push_back({ std::cos(2 * pi * i / n), std::sin(2 * pi * i / n), double(z) });
      }
    }
    cells.push_back(c);
  }
  return cells;
}

// Builds a one-cell mesh whose node i gets global id perm[i].
Mesh OneCell(const Canonical& c, const std::vector<int>& perm)
{
  Mesh m;
  const int n = static_cast<int>(c.Nodes.size());
  m.Points.assign(3 * n, 0.0);
  Cell cell{ c.Type, {} };
  for (int i = 0; i < n; ++i)
  {
    std::copy(c.Nodes[i].begin(), c.Nodes[i].end(), m.Points.begin() + 3 * perm[i]);
    cell.Nodes.push_back(perm[i]);
  }
  m.Cells.push_back(cell);
  return m;
}

void TestOrientationConvention()
{
  const double a[3] = { 0, 0, 0 }, b[3] = { 1, 0, 0 }, c[3] = { 0, 1, 0 }, d[3] = { 0, 0, 1 },
               e[3] = { 1, 1, 0 };
  Check(uvr::Orient3D(a, b, c, d) == 1, "Orient3D(unit tet) == +1");
  Check(uvr::Orient3D(a, c, b, d) == -1, "Orient3D(swapped unit tet) == -1");
  Check(uvr::Orient3D(a, b, c, e) == 0, "Orient3D(coplanar) == 0");
  Check(
    uvr::Collinear(a, b, b) && !uvr::Collinear(a, b, c), "Collinear on coincident / proper points");
}

void TestCanonicalCells()
{
  std::mt19937 rng(7);
  for (const Canonical& c : CanonicalCells())
  {
    const int n = static_cast<int>(c.Nodes.size());
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    for (int trial = 0; trial < 200; ++trial)
    {
      if (trial > 0)
      {
        std::shuffle(perm.begin(), perm.end(), rng);
      }
      Mesh m = OneCell(c, perm);
      Ids boundary;
      uvr::CellSplitter::AppendBoundaryTriangles(c.Type, m.Cells[0].Nodes.data(), boundary);
      Check(Near(SurfaceVolume(boundary, m.Points.data()), c.Volume, 1e-12),
        std::string(c.Name) + ": boundary triangles are outward and enclose the cell");
      m.SplitAll();
      const int tets = static_cast<int>(m.Tets.size() / 4);
      const bool hex = c.Type == LinearCellType::Hexahedron || c.Type == LinearCellType::Voxel;
      const std::string what = std::string(c.Name) + " trial " + std::to_string(trial);
      if (trial == 0 || !hex)
      {
        Check(tets == c.Tets,
          what + ": tet count " + std::to_string(tets) + " == " + std::to_string(c.Tets));
      }
      else
      {
        Check(tets == 5 || tets == 6, what + ": hex gives 5 or 6 tets");
      }
      Check(m.SteinerAdded == 0 && m.Inverted == 0 && m.Zero == 0 && m.SelfIntersecting == 0,
        what + ": no Steiner point, no inverted, no zero, not self-intersecting");
      int bad = 0;
      Check(
        Near(TetVolume(m.Tets, m.Points.data(), &bad), c.Volume, 1e-12), what + ": volume exact");
      Check(bad == 0, what + ": all tets positive");
      const uvr::TetMeshReport r = m.Verify(boundary);
      Check(r.IsClean(), what + ": verifier clean: " + r.Summary());
    }
  }
}

void TestHandCases()
{
  const auto cells = CanonicalCells();
  // Pyramid, identity ids: base diagonal 0-2, pulled from node 0: {0,1,2,4} and {0,2,3,4}.
  {
    Mesh m = OneCell(cells[4], { 0, 1, 2, 3, 4 });
    m.SplitAll();
    std::set<Ids> got;
    for (std::size_t t = 0; t < m.Tets.size(); t += 4)
    {
      Ids s(m.Tets.begin() + t, m.Tets.begin() + t + 4);
      std::sort(s.begin(), s.end());
      got.insert(s);
    }
    Check(got == std::set<Ids>{ { 0, 1, 2, 4 }, { 0, 2, 3, 4 } },
      "pyramid identity ids -> {0,1,2,4},{0,2,3,4}");
  }
  // Hex whose diagonals all join nodes {0,2,5,7}: global ids make 0, then 2, 5, 7 the smallest.
  {
    Mesh m = OneCell(cells[1], { 0, 4, 1, 5, 6, 2, 7, 3 });
    m.SplitAll();
    Check(m.Tets.size() == 20, "hex with inscribed-tet diagonals splits into 5 tets");
    int bad = 0;
    Check(Near(TetVolume(m.Tets, m.Points.data(), &bad), 1.0, 1e-12) && bad == 0 && m.Inverted == 0,
      "5-tet hex: positive table order, volume 1");
  }
  // The wedge rule never produces the cyclic (Schoenhardt) configuration: all 720 id orders.
  {
    std::vector<int> perm = { 0, 1, 2, 3, 4, 5 };
    int count = 0, steiner = 0, wrong = 0;
    do
    {
      Mesh m = OneCell(cells[3], perm);
      m.SplitAll();
      steiner += m.SteinerAdded;
      wrong += m.Tets.size() != 12;
      ++count;
    } while (std::next_permutation(perm.begin(), perm.end()));
    Check(
      count == 720 && steiner == 0 && wrong == 0, "every wedge id order: 3 tets, no Steiner point");
  }
}

void TestMirroredHex()
{
  const auto cells = CanonicalCells();
  Mesh m = OneCell(cells[1], { 0, 1, 2, 3, 4, 5, 6, 7 });
  // Top and bottom swapped: the node order is a mirror image.
  m.Cells[0].Nodes = { 4, 5, 6, 7, 0, 1, 2, 3 };
  Ids boundary;
  uvr::CellSplitter::AppendBoundaryTriangles(
    LinearCellType::Hexahedron, m.Cells[0].Nodes.data(), boundary);
  Check(
    Near(SurfaceVolume(boundary, m.Points.data()), -1.0, 1e-12), "mirrored hex has inward faces");
  uvr::CellSplitter splitter;
  const uvr::CellSplitReport r =
    splitter.Split(m.Cells[0].Type, m.Cells[0].Nodes.data(), m.Points.data(), m.Tets, m.Steiner);
  Check(
    r.Mirrored && r.InvertedFixed == r.TetsAppended && r.TetsAppended >= 5 && !r.SelfIntersecting,
    "mirrored hex: reported mirrored, every tet re-oriented");
  m.ResolveSteiner();
  int bad = 0;
  Check(Near(TetVolume(m.Tets, m.Points.data(), &bad), 1.0, 1e-12) && bad == 0,
    "mirrored hex: volume 1, all positive");
  const uvr::TetMeshReport v = m.Verify(boundary);
  Check(v.IsClean(), "mirrored hex: boundary is the rule's triangulation: " + v.Summary());
}

void TestCollapsedHex()
{
  const auto cells = CanonicalCells();
  // Node 6 moved onto node 7 (distinct ids), and the same collapse with a repeated id.
  for (int repeated = 0; repeated < 2; ++repeated)
  {
    std::mt19937 rng(3);
    std::vector<int> perm = { 0, 1, 2, 3, 4, 5, 6, 7 };
    for (int trial = 0; trial < 100; ++trial)
    {
      Mesh m = OneCell(cells[1], perm);
      std::copy(m.Points.begin() + 3 * perm[7], m.Points.begin() + 3 * perm[7] + 3,
        m.Points.begin() + 3 * perm[6]);
      if (repeated)
      {
        m.Cells[0].Nodes[6] = perm[7];
      }
      Ids boundary;
      uvr::CellSplitter::AppendBoundaryTriangles(
        LinearCellType::Hexahedron, m.Cells[0].Nodes.data(), boundary);
      const double expected = SurfaceVolume(boundary, m.Points.data());
      m.SplitAll();
      const std::string what = std::string("collapsed hex (") +
        (repeated ? "repeated id" : "coincident point") + ") trial " + std::to_string(trial);
      // Some id orders pick the concave diagonal of the warped face (1,2,6,5), which makes the
      // surface coplanar with whole vertex stars; a centre point is then the valid way out.
      Check(m.Zero > 0 && m.Inverted == 0 && m.SteinerAdded <= 1 && m.SelfIntersecting == 0,
        what + ": drops zero-volume tets only");
      int bad = 0;
      Check(Near(TetVolume(m.Tets, m.Points.data(), &bad), expected, 1e-12) && bad == 0 &&
          expected > 0.5,
        what + ": keeps the volume, all positive");
      std::shuffle(perm.begin(), perm.end(), rng);
    }
  }
}

void TestSchoenhardtWedge()
{
  const auto cells = CanonicalCells();
  // twisted: 0 planar quads; -1 the Schoenhardt twist that makes the cyclic diagonals reflex;
  // +1 the opposite twist, which makes them convex so that a Steiner-free split exists.
  for (int twisted : { 0, -1, 1 })
  {
    Mesh m = OneCell(cells[3], { 0, 1, 2, 3, 4, 5 });
    if (twisted)
    {
      // Rotate the top triangle about the axis: the classic Schoenhardt twist (non-planar quads).
      const double c = 1.0 / 3, cs = std::cos(0.5 * twisted), sn = std::sin(0.5 * twisted);
      for (int i = 3; i < 6; ++i)
      {
        double* p = &m.Points[3 * i];
        const double x = p[0] - c, y = p[1] - c;
        p[0] = c + cs * x - sn * y;
        p[1] = c + sn * x + cs * y;
      }
    }
    // Cyclic diagonals 0-4, 1-5, 2-3: no vertex is on two diagonals.
    const int tris[] = { 0, 1, 2, 3, 5, 4, 0, 3, 4, 0, 4, 1, 1, 4, 5, 1, 5, 2, 2, 5, 3, 2, 3, 0 };
    Ids boundary;
    for (int t : tris)
    {
      boundary.push_back(t);
    }
    const double expected = SurfaceVolume(boundary, m.Points.data());
    uvr::CellSplitter splitter;
    const uvr::CellSplitReport r = splitter.SplitTriangulatedCell(
      m.Cells[0].Nodes.data(), 6, tris, 8, m.Points.data(), m.Tets, m.Steiner);
    const std::string what = twisted < 0
      ? "Schoenhardt wedge"
      : (twisted > 0 ? "convex-twisted cyclic wedge" : "cyclic-diagonal wedge");
    const int steiner = twisted > 0 ? 0 : 1;
    Check(r.Ok && r.SteinerPointsAdded == steiner && r.TetsAppended == (steiner ? 8 : 4) &&
        static_cast<int>(m.Steiner.size()) == steiner && !r.SelfIntersecting,
      what + (steiner ? ": one Steiner point, 8 tets" : ": no Steiner point, 4 tets"));
    if (steiner && m.Steiner.size() == 1)
    {
      const auto& s = m.Steiner[0];
      double sum = 0, centre[3] = { 0, 0, 0 };
      for (std::size_t i = 0; i < s.Weights.size(); ++i)
      {
        sum += s.Weights[i];
        for (int k = 0; k < 3; ++k)
        {
          centre[k] += s.Weights[i] * m.Points[3 * s.PointIds[i] + k];
        }
      }
      Check(s.PointIds.size() == 6 && Near(sum, 1.0, 1e-15) &&
          Near(centre[0], s.Position[0], 1e-15) && Near(centre[2], s.Position[2], 1e-15),
        what + ": Steiner weights interpolate its position");
      Check(std::count(m.Tets.begin(), m.Tets.end(), std::int64_t(-1)) == 8,
        what + ": every tet uses Steiner id -1");
    }
    m.ResolveSteiner();
    int bad = 0;
    Check(Near(TetVolume(m.Tets, m.Points.data(), &bad), expected, 1e-12) && bad == 0,
      what + ": volume exact, positive");
    const uvr::TetMeshReport v = m.Verify(boundary);
    Check(v.IsClean(), what + ": conforming to its boundary: " + v.Summary());
  }
  // The same cell with a non-cyclic diagonal set needs no Steiner point.
  {
    Mesh m = OneCell(cells[3], { 0, 1, 2, 3, 4, 5 });
    const int tris[] = { 0, 1, 2, 3, 5, 4, 0, 3, 4, 0, 4, 1, 1, 4, 5, 1, 5, 2, 2, 5, 0, 0, 5, 3 };
    uvr::CellSplitter splitter;
    const uvr::CellSplitReport r = splitter.SplitTriangulatedCell(
      m.Cells[0].Nodes.data(), 6, tris, 8, m.Points.data(), m.Tets, m.Steiner);
    Check(r.SteinerPointsAdded == 0 && r.TetsAppended == 3,
      "non-cyclic wedge diagonals: 3 tets, no Steiner point");
  }
}

// ---- pairs sharing a quad face -------------------------------------------------------------

struct Placed
{
  LinearCellType Type;
  std::vector<std::array<double, 3>> Nodes;
};

// Two cells sharing the quad x = 1, (1,0,0) (1,1,0) (1,1,1) (1,0,1); positively oriented.
Placed LeftHex()
{
  return { LinearCellType::Hexahedron,
    { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 1, 1, 1 },
      { 0, 1, 1 } } };
}
Placed LeftWedge()
{
  return { LinearCellType::Wedge,
    { { 1, 1, 0 }, { 0, 1, 0 }, { 1, 1, 1 }, { 1, 0, 0 }, { 0, 0, 0 }, { 1, 0, 1 } } };
}
Placed RightHex()
{
  return { LinearCellType::Hexahedron,
    { { 1, 0, 0 }, { 2, 0, 0 }, { 2, 1, 0 }, { 1, 1, 0 }, { 1, 0, 1 }, { 2, 0, 1 }, { 2, 1, 1 },
      { 1, 1, 1 } } };
}
Placed RightWedge()
{
  return { LinearCellType::Wedge,
    { { 1, 0, 0 }, { 2, 0, 0 }, { 1, 0, 1 }, { 1, 1, 0 }, { 2, 1, 0 }, { 1, 1, 1 } } };
}
Placed RightPyramid()
{
  return { LinearCellType::Pyramid,
    { { 1, 0, 0 }, { 1, 1, 0 }, { 1, 1, 1 }, { 1, 0, 1 }, { 1.5, 0.5, 0.5 } } };
}

double PlacedVolume(const Placed& p)
{
  return p.Type == LinearCellType::Hexahedron ? 1.0
                                              : (p.Type == LinearCellType::Wedge ? 0.5 : 1.0 / 6);
}

// `alternative`: the right cell fans its faces from the LARGEST id instead (a deliberately broken
// rule), so the test proves it can see a crack.
bool PairIsConforming(const Placed& a, const Placed& b, const std::vector<int>& perm,
  bool alternative, std::string* why)
{
  std::map<std::array<double, 3>, int> unique;
  std::vector<Cell> cells;
  for (const Placed* p : { &a, &b })
  {
    Cell c{ p->Type, {} };
    for (const auto& x : p->Nodes)
    {
      auto it = unique.emplace(x, static_cast<int>(unique.size())).first;
      c.Nodes.push_back(perm[it->second]);
    }
    cells.push_back(c);
  }
  Mesh m;
  m.Points.assign(3 * unique.size(), 0.0);
  for (const auto& kv : unique)
  {
    std::copy(kv.first.begin(), kv.first.end(), m.Points.begin() + 3 * perm[kv.second]);
  }
  m.Cells = cells;
  uvr::CellSplitter splitter;
  uvr::CellSplitReport r =
    splitter.Split(cells[0].Type, cells[0].Nodes.data(), m.Points.data(), m.Tets, m.Steiner);
  int inverted = r.InvertedFixed;
  if (!alternative)
  {
    r = splitter.Split(cells[1].Type, cells[1].Nodes.data(), m.Points.data(), m.Tets, m.Steiner);
  }
  else
  {
    Ids negated;
    for (auto id : cells[1].Nodes)
    {
      negated.push_back(1000 - id);
    }
    Ids tris;
    uvr::CellSplitter::AppendBoundaryTriangles(cells[1].Type, negated.data(), tris);
    std::vector<int> local;
    for (auto id : tris)
    {
      local.push_back(
        static_cast<int>(std::find(negated.begin(), negated.end(), id) - negated.begin()));
    }
    r =
      splitter.SplitTriangulatedCell(cells[1].Nodes.data(), static_cast<int>(cells[1].Nodes.size()),
        local.data(), static_cast<int>(local.size() / 3), m.Points.data(), m.Tets, m.Steiner);
  }
  inverted += r.InvertedFixed;
  m.ResolveSteiner();
  const uvr::TetMeshReport v = m.Verify(BoundaryFromUnsharedFaces(cells));
  const double volume = PlacedVolume(a) + PlacedVolume(b);
  *why = v.Summary();
  return v.IsClean() && inverted == 0 && Near(v.TotalVolume, volume, 1e-12) &&
    v.InteriorTriangles > 0;
}

void TestPairs()
{
  struct Pair
  {
    const char* Name;
    Placed A, B;
  };
  // Right cells all attach on x = 1; a wedge on the left is mirrored from the right one.
  const std::vector<Pair> pairs = { { "hex-hex", LeftHex(), RightHex() },
    { "hex-wedge", LeftHex(), RightWedge() }, { "hex-pyramid", LeftHex(), RightPyramid() },
    { "wedge-pyramid", LeftWedge(), RightPyramid() },
    { "wedge-wedge", LeftWedge(), RightWedge() } };
  std::mt19937 rng(11);
  for (const Pair& p : pairs)
  {
    const int n = static_cast<int>(p.A.Nodes.size() + p.B.Nodes.size()) - 4;
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    const bool exhaustive = n <= 8;
    long trials = 0, bad = 0;
    std::string firstWhy;
    for (bool more = true; more; ++trials)
    {
      std::string why;
      if (!PairIsConforming(p.A, p.B, perm, false, &why) && bad++ == 0)
      {
        firstWhy = why;
      }
      if (exhaustive)
      {
        more = std::next_permutation(perm.begin(), perm.end());
      }
      else
      {
        std::shuffle(perm.begin(), perm.end(), rng);
        more = trials + 1 < 3000;
      }
    }
    Check(bad == 0,
      std::string(p.Name) + ": conforming for all " + std::to_string(trials) +
        (exhaustive ? " permutations" : " random permutations") +
        (bad ? ", first failure: " + firstWhy : ""));

    // Negative control: with the broken rule on one side, some permutations must crack.
    long cracked = 0;
    std::iota(perm.begin(), perm.end(), 0);
    for (int t = 0; t < 200; ++t)
    {
      std::string why;
      cracked += !PairIsConforming(p.A, p.B, perm, true, &why);
      std::shuffle(perm.begin(), perm.end(), rng);
    }
    Check(cracked > 0,
      std::string(p.Name) + ": the verifier sees cracks when one side uses another rule");
  }
}

// ---- randomized glued meshes ---------------------------------------------------------------

// Jittered N^3 hex grid; some hexes become 2 wedges (when both caps' rule diagonals agree) or 6
// pyramids around a new centre node. Boundary nodes move only within their box face.
void TestRandomHexMesh(unsigned seed)
{
  const int N = 10;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  const int np = (N + 1) * (N + 1) * (N + 1);
  std::vector<double> grid(3 * np);
  std::vector<int> onBoundary(np, 0); // bit per box side
  const auto index = [&](int i, int j, int k) { return i + (N + 1) * (j + (N + 1) * k); };
  for (int k = 0; k <= N; ++k)
    for (int j = 0; j <= N; ++j)
      for (int i = 0; i <= N; ++i)
      {
        const int g[3] = { i, j, k };
        const int p = index(i, j, k);
        for (int d = 0; d < 3; ++d)
        {
          const bool side = g[d] == 0 || g[d] == N;
          grid[3 * p + d] = g[d] + (side ? 0.0 : jitter(rng));
          if (side)
          {
            onBoundary[p] |= 1 << (2 * d + (g[d] == N));
          }
        }
      }
  // Global ids: a random permutation of the grid nodes; centre nodes get ids after them.
  std::vector<std::int64_t> gid(np);
  std::iota(gid.begin(), gid.end(), 0);
  std::shuffle(gid.begin(), gid.end(), rng);
  Mesh m;
  m.Points.assign(3 * np, 0.0);
  for (int p = 0; p < np; ++p)
  {
    std::copy(grid.begin() + 3 * p, grid.begin() + 3 * p + 3, m.Points.begin() + 3 * gid[p]);
  }
  std::vector<int> boundaryMask(np, 0);
  for (int p = 0; p < np; ++p)
  {
    boundaryMask[gid[p]] = onBoundary[p];
  }

  std::uniform_int_distribution<int> kind(0, 3);
  int wedgeHexes = 0, pyramidHexes = 0;
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < N; ++i)
      {
        const std::int64_t h[8] = { gid[index(i, j, k)], gid[index(i + 1, j, k)],
          gid[index(i + 1, j + 1, k)], gid[index(i, j + 1, k)], gid[index(i, j, k + 1)],
          gid[index(i + 1, j, k + 1)], gid[index(i + 1, j + 1, k + 1)],
          gid[index(i, j + 1, k + 1)] };
        const int choice = kind(rng);
        const auto minOf = [](std::int64_t a, std::int64_t b, std::int64_t c, std::int64_t d)
        { return std::min(std::min(a, b), std::min(c, d)); };
        const std::int64_t bottomMin = minOf(h[0], h[1], h[2], h[3]),
                           topMin = minOf(h[4], h[5], h[6], h[7]);
        const bool diag02 = bottomMin == h[0] || bottomMin == h[2];
        const bool diag46 = topMin == h[4] || topMin == h[6];
        if (choice == 1 && diag02 == diag46)
        {
          // Cut along the plane through the caps' rule diagonals (0-2/4-6 or 1-3/5-7).
          ++wedgeHexes;
          if (diag02)
          {
            m.Cells.push_back({ LinearCellType::Wedge, { h[0], h[2], h[1], h[4], h[6], h[5] } });
            m.Cells.push_back({ LinearCellType::Wedge, { h[0], h[3], h[2], h[4], h[7], h[6] } });
          }
          else
          {
            m.Cells.push_back({ LinearCellType::Wedge, { h[1], h[0], h[3], h[5], h[4], h[7] } });
            m.Cells.push_back({ LinearCellType::Wedge, { h[1], h[3], h[2], h[5], h[7], h[6] } });
          }
        }
        else if (choice == 2)
        {
          ++pyramidHexes;
          const std::int64_t centre = m.NumberOfPoints();
          double c[3] = { 0, 0, 0 };
          for (auto id : h)
            for (int d = 0; d < 3; ++d)
              c[d] += m.Points[3 * id + d] / 8;
          m.Points.insert(m.Points.end(), c, c + 3);
          boundaryMask.push_back(0);
          // Pyramid base normal points to the apex, i.e. the reversed outward hex face.
          const int faces[6][4] = { { 0, 1, 2, 3 }, { 4, 7, 6, 5 }, { 0, 4, 5, 1 }, { 1, 5, 6, 2 },
            { 2, 6, 7, 3 }, { 3, 7, 4, 0 } };
          for (const auto& f : faces)
          {
            m.Cells.push_back(
              { LinearCellType::Pyramid, { h[f[0]], h[f[1]], h[f[2]], h[f[3]], centre } });
          }
        }
        else
        {
          m.Cells.push_back({ LinearCellType::Hexahedron, Ids(h, h + 8) });
        }
      }

  // Input boundary: cell faces lying in one box side, fanned by the rule (triangular caps as is).
  Ids boundary;
  for (const Cell& c : m.Cells)
  {
    std::vector<int> nodes, offsets;
    uvr::CellSplitter::GetFaces(c.Type, nodes, offsets);
    for (std::size_t f = 0; f + 1 < offsets.size(); ++f)
    {
      Ids face;
      int mask = ~0;
      for (int q = offsets[f]; q < offsets[f + 1]; ++q)
      {
        face.push_back(c.Nodes[nodes[q]]);
        mask &= boundaryMask[c.Nodes[nodes[q]]];
      }
      if (mask)
      {
        uvr::CellSplitter::AppendFanTriangulation(
          face.data(), static_cast<int>(face.size()), boundary);
      }
    }
  }
  m.SplitAll();
  const uvr::TetMeshReport v = m.Verify(boundary);
  const std::string what = "random hex/wedge/pyramid mesh seed " + std::to_string(seed);
  Check(wedgeHexes > 0 && pyramidHexes > 0, what + ": contains all three cell types");
  Check(v.IsClean() && v.BoundaryGiven, what + ": verifier clean: " + v.Summary());
  Check(Near(v.TotalVolume, N * N * N, 1e-10), what + ": volume " + std::to_string(v.TotalVolume));
  Check(m.SelfIntersecting == 0 && m.Inverted == 0,
    what + ": no self-intersecting cell, no inverted tet");
}

// Jittered wedge columns: each grid square cut into two triangles, extruded in z. The jitter is
// smaller than for hexes: independent jitter of the caps twists the thin wedges, and at 0.2 a few
// become genuinely non-tetrahedralizable from their centre (those are TetGen's job, see
// TestPolyhedronTetrahedralizer).
void TestRandomWedgeMesh(unsigned seed)
{
  const int N = 10;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1);
  const auto index = [&](int i, int j, int k) { return i + (N + 1) * (j + (N + 1) * k); };
  const int np = (N + 1) * (N + 1) * (N + 1);
  std::vector<std::int64_t> gid(np);
  std::iota(gid.begin(), gid.end(), 0);
  std::shuffle(gid.begin(), gid.end(), rng);
  Mesh m;
  m.Points.assign(3 * np, 0.0);
  for (int k = 0; k <= N; ++k)
    for (int j = 0; j <= N; ++j)
      for (int i = 0; i <= N; ++i)
      {
        const int g[3] = { i, j, k };
        for (int d = 0; d < 3; ++d)
        {
          m.Points[3 * gid[index(i, j, k)] + d] =
            g[d] + ((g[d] == 0 || g[d] == N) ? 0.0 : jitter(rng));
        }
      }
  std::bernoulli_distribution flip(0.5);
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i)
    {
      const bool other = flip(rng);
      for (int k = 0; k < N; ++k)
      {
        const auto id = [&](int di, int dj, int dk) { return gid[index(i + di, j + dj, k + dk)]; };
        // Bottom triangles clockwise seen from above, so their normal points away from the top.
        const int tri[2][3][2] = { { { 0, 0 }, { 1, 1 }, { 1, 0 } },
          { { 0, 0 }, { 0, 1 }, { 1, 1 } } };
        const int triB[2][3][2] = { { { 1, 0 }, { 0, 1 }, { 1, 1 } },
          { { 0, 0 }, { 0, 1 }, { 1, 0 } } };
        for (const auto& t : (other ? triB : tri))
        {
          Ids w;
          for (int z = 0; z < 2; ++z)
            for (const auto& c : t)
              w.push_back(id(c[0], c[1], z));
          m.Cells.push_back({ LinearCellType::Wedge, w });
        }
      }
    }
  const Ids boundary = BoundaryFromUnsharedFaces(m.Cells);
  m.SplitAll();
  const uvr::TetMeshReport v = m.Verify(boundary);
  const std::string what = "random wedge mesh seed " + std::to_string(seed);
  Check(v.IsClean(), what + ": verifier clean: " + v.Summary());
  Check(Near(v.TotalVolume, N * N * N, 1e-10), what + ": volume " + std::to_string(v.TotalVolume));
  Check(m.SelfIntersecting == 0 && m.Inverted == 0,
    what + ": no self-intersecting cell, no inverted tet");
}
}

int main()
{
  TestOrientationConvention();
  TestCanonicalCells();
  TestHandCases();
  TestMirroredHex();
  TestCollapsedHex();
  TestSchoenhardtWedge();
  TestPairs();
  for (unsigned seed = 1; seed <= 3; ++seed)
  {
    TestRandomHexMesh(seed);
    TestRandomWedgeMesh(seed);
  }
  return uvrtest::Finish("TestCellSplit");
}
