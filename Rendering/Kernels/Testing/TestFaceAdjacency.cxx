// Unit test of uvr::FaceAdjacency on hand-checkable meshes.
// UVR_BENCH=1 also prints the build time for a 1.05M-tet block.
#include "uvrFaceAdjacency.h"
#include "uvrTestTetMeshes.h"
#include "uvrUnitTest.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace
{
using uvrtest::OwnedMesh;
using uvrtest::TwoTets;

// For every interior face: the opposite vertex of A lies on the negative side of the plane,
// that of B on the positive side, and the face's points lie on the plane.
bool PlanesOriented(const OwnedMesh& m, const uvr::FaceAdjacency& adj)
{
  const auto& planes = adj.InteriorFacePlanes();
  const auto& cells = adj.InteriorFaceCells();
  for (std::size_t i = 0; i < planes.size(); ++i)
  {
    const uvr::FacePlane& p = planes[i];
    for (int s = 0; s < 2; ++s)
    {
      const std::int64_t t = cells[2 * i + s];
      int face = -1;
      for (int f = 0; f < 4; ++f)
        if (adj.TetFaceToInteriorFace()[4 * t + f] == static_cast<std::int64_t>(2 * i + s))
          face = f;
      if (face < 0)
        return false;
      auto dist = [&](std::int64_t id)
      {
        const double* x = m.Points.data() + 3 * id;
        return p.Normal[0] * x[0] + p.Normal[1] * x[1] + p.Normal[2] * x[2] - p.Offset;
      };
      const double dOpp = dist(m.Tets[4 * t + face]);
      if (s == 0 ? !(dOpp < 0) : !(dOpp > 0))
        return false;
      for (int v = 0; v < 3; ++v)
        if (std::fabs(dist(m.Tets[4 * t + uvr::kTetFaceVertices[face][v]])) > 1e-12)
          return false;
    }
  }
  return true;
}

// Neighbour relation is symmetric and agrees with the face records.
bool NeighborsConsistent(const OwnedMesh& m, const uvr::FaceAdjacency& adj)
{
  const std::int64_t nt = static_cast<std::int64_t>(m.Tets.size() / 4);
  if (static_cast<std::int64_t>(adj.Neighbors().size()) != 4 * nt)
    return false;
  if (!std::equal(adj.Neighbors().begin(), adj.Neighbors().end(), adj.Neighbors32().begin(),
        adj.Neighbors32().end()))
    return false;
  // Cell A < cell B, and faces numbered in the order of their cell A.
  const auto& fc = adj.InteriorFaceCells();
  for (std::size_t i = 0; i + 1 < fc.size(); i += 2)
    if (!(fc[i] < fc[i + 1]) || (i >= 2 && fc[i - 2] > fc[i]))
      return false;
  for (std::int64_t t = 0; t < nt; ++t)
    for (int f = 0; f < 4; ++f)
    {
      const std::int64_t u = adj.Neighbor(t, f);
      if (u < 0)
      {
        if (adj.TetFaceToInteriorFace()[4 * t + f] != -1)
          return false;
        continue;
      }
      int back = 0;
      for (int g = 0; g < 4; ++g)
        back += adj.Neighbor(u, g) == t;
      if (back != 1)
        return false;
      const std::int64_t r = adj.TetFaceToInteriorFace()[4 * t + f];
      if (r < 0 || adj.InteriorFaceCells()[r] != t || adj.InteriorFaceCells()[r ^ 1] != u)
        return false;
    }
  return true;
}

void TestTwoTets(bool flip)
{
  const OwnedMesh m = TwoTets(flip);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  UVR_CHECK(adj.GetNumberOfTets() == 2);
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 1);
  UVR_CHECK(adj.GetNumberOfBoundaryFaces() == 6);
  UVR_CHECK(adj.GetNumberOfNonManifoldFaces() == 0);
  UVR_CHECK(adj.GetNumberOfDegenerateTets() == 0);
  UVR_CHECK(adj.GetNumberOfDuplicateBoundaryFaces() == 0);
  UVR_CHECK(!adj.HasDuplicatePoints());
  UVR_CHECK(adj.GetNumberOfFoldedFaces() == 0);
  // tet 0's shared face is opposite its local vertex 0 (point 3); tet 1's opposite local 3.
  UVR_CHECK(adj.Neighbor(0, 0) == 1);
  UVR_CHECK(adj.Neighbor(1, 3) == 0);
  UVR_CHECK(adj.Neighbor(0, 1) == -1 && adj.Neighbor(0, 2) == -1 && adj.Neighbor(0, 3) == -1);
  UVR_CHECK(adj.Neighbor(1, 0) == -1 && adj.Neighbor(1, 1) == -1 && adj.Neighbor(1, 2) == -1);
  UVR_CHECK(NeighborsConsistent(m, adj));
  UVR_CHECK(PlanesOriented(m, adj));
  // The plane is z = 0, normal from A (tet 0, above) into B (tet 1, below).
  const uvr::FacePlane& p = adj.InteriorFacePlanes()[0];
  UVR_CHECK(adj.InteriorFaceCells()[0] == 0 && adj.InteriorFaceCells()[1] == 1);
  UVR_CHECK(p.Normal[0] == 0 && p.Normal[1] == 0 && p.Normal[2] == -1 && p.Offset == 0);
}

void TestKuhnBlock(int orientation)
{
  const int n[3] = { 3, 3, 3 };
  const double origin[3] = { -1, 2, 0.5 };
  const OwnedMesh m = uvrtest::MakeKuhnBlock(n, origin, 0.5, orientation);
  for (std::size_t t = 0; t < m.Tets.size() / 4; ++t)
    UVR_CHECK(uvrtest::SignedVolume6(m.Points.data(), m.Tets.data() + 4 * t) * orientation > 0);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  // 27 cubes * 6 internal triangles + 54 shared squares * 2; 6 sides * 9 squares * 2 outside.
  UVR_CHECK(adj.GetNumberOfTets() == 162);
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 270);
  UVR_CHECK(adj.GetNumberOfBoundaryFaces() == 108);
  UVR_CHECK(adj.GetNumberOfNonManifoldFaces() == 0);
  UVR_CHECK(adj.GetNumberOfDegenerateTets() == 0);
  UVR_CHECK(adj.GetNumberOfDuplicateBoundaryFaces() == 0);
  UVR_CHECK(adj.GetNumberOfFoldedFaces() == 0);
  UVR_CHECK(NeighborsConsistent(m, adj));
  UVR_CHECK(PlanesOriented(m, adj));
  UVR_CHECK(adj.GetBoundsRadius() > 1.299 && adj.GetBoundsRadius() < 1.3);
  UVR_CHECK(adj.GetBoundsCenter()[0] == -0.25 && adj.GetBoundsCenter()[1] == 2.75);
  // Unit-size triangles with coordinates ~3: the normal's error factor is small.
  for (std::uint8_t k : adj.InteriorFaceErrorExponents())
    UVR_CHECK(k <= 6);

  // Building twice gives the same result (no state kept from the first build).
  uvr::FaceAdjacency again;
  again.Build(m.View());
  again.Build(m.View());
  UVR_CHECK(again.Neighbors() == adj.Neighbors());
  UVR_CHECK(again.GetNumberOfBoundaryFaces() == 108);
}

// Two tets glued along a triangle geometrically, with the triangle's points duplicated.
void TestDuplicatePoints()
{
  OwnedMesh m;
  m.AddPoint(0, 0, 0);
  m.AddPoint(1, 0, 0);
  m.AddPoint(0, 1, 0);
  m.AddPoint(0.2, 0.2, 1);
  m.AddPoint(0, 0, 0); // 4..6 repeat 0..2
  m.AddPoint(1, 0, 0);
  m.AddPoint(0, 1, 0);
  m.AddPoint(0.3, 0.3, -1);
  m.AddTet(3, 0, 1, 2);
  m.AddTet(5, 6, 4, 7);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  // The seam is joined: one interior face between the two tets, as if points 4..6 were 0..2.
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 1);
  UVR_CHECK(adj.GetNumberOfBoundaryFaces() == 6);
  UVR_CHECK(adj.GetNumberOfDuplicateBoundaryFaces() == 2);
  UVR_CHECK(adj.HasDuplicatePoints());
  UVR_CHECK(adj.GetNumberOfJoinedSeamFaces() == 2);
  UVR_CHECK(adj.GetNumberOfUnjoinedDuplicateFaces() == 0);
  UVR_CHECK(adj.Neighbor(0, 0) == 1 && adj.Neighbor(1, 3) == 0);
  // The topology renumbers the copies; the mesh's own ids are untouched.
  const uvr::TetMeshView joined = adj.Topology(m.View());
  UVR_CHECK(joined.Tets != m.View().Tets);
  UVR_CHECK(
    joined.Tets[4] == 1 && joined.Tets[5] == 2 && joined.Tets[6] == 0 && joined.Tets[7] == 7);
  UVR_CHECK(m.Tets[4] == 5 && m.Tets[5] == 6 && m.Tets[6] == 4);
  UVR_CHECK(adj.InteriorFacePlanes()[0].Normal[2] < -0.99); // from tet 0 (above) into tet 1 (below)

  // -0.0 and 0.0 are the same coordinate.
  m.Points[3 * 4 + 2] = -0.0;
  adj.Build(m.View());
  UVR_CHECK(adj.GetNumberOfDuplicateBoundaryFaces() == 2);
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 1);
  // Moving one copy apart removes the duplicate, and the join.
  m.Points[3 * 4 + 0] = 1e-9;
  adj.Build(m.View());
  UVR_CHECK(adj.GetNumberOfDuplicateBoundaryFaces() == 0);
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 0);
  UVR_CHECK(adj.JoinedTets().empty());
  UVR_CHECK(adj.Topology(m.View()).Tets == m.View().Tets);
  UVR_CHECK(adj.Neighbor(0, 0) == -1 && adj.Neighbor(1, 3) == -1);
}

// Three tets on one geometric triangle, each with its own copies of its points: joined, the
// triangle is non-manifold, so all three copies stay boundary and count as unjoined.
void TestSeamOfThree()
{
  OwnedMesh m;
  const double apex[3][3] = { { 0.2, 0.2, 1 }, { 0.3, 0.3, -1 }, { 0.3, 0.2, 2 } };
  for (int t = 0; t < 3; ++t)
  {
    m.AddPoint(0, 0, 0);
    m.AddPoint(1, 0, 0);
    m.AddPoint(0, 1, 0);
    m.AddPoint(apex[t][0], apex[t][1], apex[t][2]);
    m.AddTet(4 * t + 3, 4 * t, 4 * t + 1, 4 * t + 2);
  }
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  UVR_CHECK(adj.GetNumberOfDuplicateBoundaryFaces() == 3);
  UVR_CHECK(adj.GetNumberOfJoinedSeamFaces() == 0);
  UVR_CHECK(adj.GetNumberOfUnjoinedDuplicateFaces() == 3);
  UVR_CHECK(adj.GetNumberOfNonManifoldFaces() == 1);
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 0);
}

// Three tets on the triangle (0,1,2): non-manifold, every use a boundary face.
void TestNonManifold()
{
  OwnedMesh m;
  m.AddPoint(0, 0, 0);
  m.AddPoint(1, 0, 0);
  m.AddPoint(0, 1, 0);
  m.AddPoint(0.2, 0.2, 1);
  m.AddPoint(0.3, 0.3, -1);
  m.AddPoint(0.3, 0.2, 2);
  m.AddTet(3, 0, 1, 2);
  m.AddTet(1, 2, 0, 4);
  m.AddTet(0, 1, 2, 5);
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  UVR_CHECK(adj.GetNumberOfNonManifoldFaces() == 1);
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 0);
  UVR_CHECK(adj.GetNumberOfBoundaryFaces() == 12);
  UVR_CHECK(
    adj.GetNumberOfDuplicateBoundaryFaces() == 0); // the three uses share ids: not duplicates
  for (int t = 0; t < 3; ++t)
    for (int f = 0; f < 4; ++f)
      UVR_CHECK(adj.Neighbor(t, f) == -1);
}

// A tet with a repeated id, one with an out-of-range id, one of zero volume, one with a NaN:
// counted, no crash, and the flat one still connects to its neighbour.
void TestDegenerate()
{
  OwnedMesh m = TwoTets(false);
  m.AddPoint(1, 1, 0);            // 5: coplanar with 1, 2 and 0
  m.AddPoint(std::nan(""), 0, 0); // 6
  m.AddTet(0, 1, 1, 2);           // 2: repeated id
  m.AddTet(0, 1, 2, 99);          // 3: out of range
  m.AddTet(1, 2, 5, 4);           // 4: valid, shares (1,2,4) with tet 1
  m.AddTet(1, 5, 2, 0);           // 5: flat; (0,1,2) is now used 3 times
  m.AddTet(0, 3, 6, 1);           // 6: NaN point
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  const auto& st = adj.TetStatuses();
  UVR_CHECK(st[0] == uvr::FaceAdjacency::TetValid);
  UVR_CHECK(st[2] == uvr::FaceAdjacency::TetRepeatedIds);
  UVR_CHECK(st[3] == uvr::FaceAdjacency::TetInvalid);
  UVR_CHECK(st[4] == uvr::FaceAdjacency::TetValid);
  UVR_CHECK(st[5] == uvr::FaceAdjacency::TetFlat);
  UVR_CHECK(st[6] == uvr::FaceAdjacency::TetInvalid);
  UVR_CHECK(adj.GetNumberOfDegenerateTets() == 4);
  for (int f = 0; f < 4; ++f)
  {
    UVR_CHECK(adj.Neighbor(2, f) == -1);
    UVR_CHECK(adj.Neighbor(3, f) == -1);
    UVR_CHECK(adj.Neighbor(6, f) == -1);
  }
  // (0,1,2) is now used by tets 0, 1 and 5: non-manifold. Tet 4 meets 1 on (1,2,4) and the
  // flat tet 5 on (1,2,5).
  UVR_CHECK(adj.GetNumberOfNonManifoldFaces() == 1);
  bool fourMeetsOne = false, fourMeetsFive = false;
  for (int f = 0; f < 4; ++f)
  {
    fourMeetsOne = fourMeetsOne || adj.Neighbor(4, f) == 1;
    fourMeetsFive = fourMeetsFive || adj.Neighbor(4, f) == 5;
  }
  UVR_CHECK(fourMeetsOne);
  UVR_CHECK(fourMeetsFive);
  UVR_CHECK(NeighborsConsistent(m, adj));
  // The face between the valid tet 4 and the flat tet 5 is oriented by tet 4: unit normal.
  for (std::size_t i = 0; i < adj.InteriorFacePlanes().size(); ++i)
  {
    const uvr::FacePlane& p = adj.InteriorFacePlanes()[i];
    const double len =
      std::sqrt(p.Normal[0] * p.Normal[0] + p.Normal[1] * p.Normal[1] + p.Normal[2] * p.Normal[2]);
    UVR_CHECK(std::fabs(len - 1) < 1e-12);
  }

  // Two flat tets sharing a face: no decidable side, zero normal.
  OwnedMesh flat;
  flat.AddPoint(0, 0, 0);
  flat.AddPoint(1, 0, 0);
  flat.AddPoint(0, 1, 0);
  flat.AddPoint(1, 1, 0);
  flat.AddPoint(-1, -1, 0);
  flat.AddTet(0, 1, 2, 3);
  flat.AddTet(0, 1, 2, 4);
  adj.Build(flat.View());
  UVR_CHECK(adj.GetNumberOfDegenerateTets() == 2);
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 1);
  const uvr::FacePlane& z = adj.InteriorFacePlanes()[0];
  UVR_CHECK(z.Normal[0] == 0 && z.Normal[1] == 0 && z.Normal[2] == 0);

  // Empty mesh.
  OwnedMesh empty;
  adj.Build(empty.View());
  UVR_CHECK(adj.GetNumberOfTets() == 0 && adj.GetNumberOfInteriorFaces() == 0);
}

// A tet folded back over its neighbour (both on the same side of the shared face).
void TestFolded()
{
  OwnedMesh m = TwoTets(false);
  m.Points[3 * 4 + 2] = 0.5; // point 4 moves above the shared triangle
  uvr::FaceAdjacency adj;
  adj.Build(m.View());
  UVR_CHECK(adj.GetNumberOfInteriorFaces() == 1);
  UVR_CHECK(adj.GetNumberOfFoldedFaces() == 1);
}

void Bench()
{
  const int n[3] = { 56, 56, 56 };
  const double origin[3] = { 0, 0, 0 };
  const OwnedMesh m = uvrtest::MakeKuhnBlock(n, origin, 1.0, -1);
  uvr::FaceAdjacency adj;
  const auto t0 = std::chrono::steady_clock::now();
  adj.Build(m.View());
  const auto t1 = std::chrono::steady_clock::now();
  std::printf("FaceAdjacency::Build, %lld tets: %.3f s (%lld interior, %lld boundary faces)\n",
    static_cast<long long>(adj.GetNumberOfTets()), std::chrono::duration<double>(t1 - t0).count(),
    static_cast<long long>(adj.GetNumberOfInteriorFaces()),
    static_cast<long long>(adj.GetNumberOfBoundaryFaces()));
  UVR_CHECK(adj.GetNumberOfBoundaryFaces() == 6 * 56 * 56 * 2);
}
}

int main()
{
  TestTwoTets(false);
  TestTwoTets(true);
  TestKuhnBlock(1);
  TestKuhnBlock(-1);
  TestDuplicatePoints();
  TestSeamOfThree();
  TestNonManifold();
  TestDegenerate();
  TestFolded();
  const char* bench = std::getenv("UVR_BENCH");
  if (bench && bench[0] == '1')
    Bench();
  return uvrtest::Finish("TestFaceAdjacency");
}
