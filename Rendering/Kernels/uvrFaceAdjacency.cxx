#include "uvrFaceAdjacency.h"

#include "uvrCoincidentFaces.h"
#include "uvrVector3.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace uvr
{
namespace
{
constexpr double kEps = std::numeric_limits<double>::epsilon();

void Sort3(std::int64_t v[3])
{
  if (v[0] > v[1])
    std::swap(v[0], v[1]);
  if (v[1] > v[2])
    std::swap(v[1], v[2]);
  if (v[0] > v[1])
    std::swap(v[0], v[1]);
}

void FaceIds(const std::int64_t* tet, int face, std::int64_t ids[3])
{
  for (int i = 0; i < 3; ++i)
    ids[i] = tet[kTetFaceVertices[face][i]];
  Sort3(ids);
}

// Most meshes have fewer than 2^32 points: then the two larger ids of a face pack into one
// word and a bucket record is 16 bytes instead of 24.
struct PackedRecord
{
  std::uint64_t Key;
  std::int64_t TetFace;
  static PackedRecord Make(std::int64_t b, std::int64_t c, std::int64_t tf)
  {
    return { (static_cast<std::uint64_t>(b) << 32) | static_cast<std::uint64_t>(c), tf };
  }
  bool SameFace(const PackedRecord& o) const { return this->Key == o.Key; }
  bool operator<(const PackedRecord& o) const
  {
    return this->Key != o.Key ? this->Key < o.Key : this->TetFace < o.TetFace;
  }
};

struct WideRecord
{
  std::int64_t B, C, TetFace;
  static WideRecord Make(std::int64_t b, std::int64_t c, std::int64_t tf) { return { b, c, tf }; }
  bool SameFace(const WideRecord& o) const { return this->B == o.B && this->C == o.C; }
  bool operator<(const WideRecord& o) const
  {
    if (this->B != o.B)
      return this->B < o.B;
    if (this->C != o.C)
      return this->C < o.C;
    return this->TetFace < o.TetFace;
  }
};

std::uint8_t ClassifyTet(const TetMeshView& mesh, const std::int64_t* ids)
{
  for (int i = 0; i < 4; ++i)
  {
    if (ids[i] < 0 || ids[i] >= mesh.NumberOfPoints)
      return FaceAdjacency::TetInvalid;
    const double* p = mesh.Points + 3 * ids[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return FaceAdjacency::TetInvalid;
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (ids[i] == ids[j])
        return FaceAdjacency::TetRepeatedIds;
  const double* p0 = mesh.Points + 3 * ids[0];
  double e[3][3];
  for (int i = 0; i < 3; ++i)
  {
    const double* p = mesh.Points + 3 * ids[i + 1];
    for (int k = 0; k < 3; ++k)
      e[i][k] = p[k] - p0[k];
  }
  double c[3];
  Cross(e[1], e[2], c);
  const double det = Dot(e[0], c);
  // The computed determinant is within a small multiple of eps*|e0||e1||e2| of the exact one
  // (Hadamard bound), so anything below that cannot be told from zero.
  const double bound = 16.0 * kEps * std::sqrt(Dot(e[0], e[0]) * Dot(e[1], e[1]) * Dot(e[2], e[2]));
  return std::fabs(det) <= bound ? FaceAdjacency::TetFlat : FaceAdjacency::TetValid;
}
}

void FaceAdjacency::Build(const TetMeshView& mesh)
{
  this->Joined.clear();
  this->NumberOfJoinedSeamFaces = 0;
  this->BuildTopology(mesh);
  const std::int64_t seamFaces = this->NumberOfDuplicateBoundaryFaces;
  if (seamFaces > 0)
  {
    const std::vector<std::int64_t> seamCandidates = this->BoundaryFaces;
    this->JoinSeams(mesh);
    this->BuildTopology(this->Topology(mesh));
    for (std::int64_t tf : seamCandidates)
      if (this->NeighborIds[tf] >= 0)
        ++this->NumberOfJoinedSeamFaces;
    this->NumberOfDuplicateBoundaryFaces = seamFaces;
  }
  std::vector<std::int64_t>().swap(this->SeamPointMap); // Joined holds what is kept of it
}

void FaceAdjacency::JoinSeams(const TetMeshView& mesh)
{
  // Only boundary points can lie on a seam; renumbering them all (not only those of coincident
  // faces) changes nothing elsewhere, since points that meet without a shared face share no face.
  if (this->SeamPointMap.empty())
    return;
  this->Joined.assign(mesh.Tets, mesh.Tets + 4 * mesh.NumberOfTets);
  for (std::int64_t& id : this->Joined)
    if (id >= 0 && id < mesh.NumberOfPoints)
      id = this->SeamPointMap[id];
}

void FaceAdjacency::MapCoincidentBoundaryPoints(const TetMeshView& mesh)
{
  this->SeamPointMap.clear();
  std::vector<std::int64_t> points;
  points.reserve(3 * this->BoundaryFaces.size());
  for (std::int64_t tf : this->BoundaryFaces)
    for (int i = 0; i < 3; ++i)
    {
      const std::int64_t p = mesh.Tets[4 * (tf / 4) + kTetFaceVertices[tf % 4][i]];
      const double* x = mesh.Points + 3 * p;
      // A point with a NaN or infinite coordinate coincides with none (and cannot be sorted).
      if (std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]))
        points.push_back(p);
    }
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  auto coordinate = [&mesh](std::int64_t p, int k)
  {
    const double x = mesh.Points[3 * p + k];
    return x == 0.0 ? 0.0 : x; // -0 and +0 are one coordinate
  };
  auto less = [&](std::int64_t a, std::int64_t b)
  {
    for (int k = 0; k < 3; ++k)
      if (coordinate(a, k) != coordinate(b, k))
        return coordinate(a, k) < coordinate(b, k);
    return a < b;
  };
  auto same = [&](std::int64_t a, std::int64_t b)
  {
    return coordinate(a, 0) == coordinate(b, 0) && coordinate(a, 1) == coordinate(b, 1) &&
      coordinate(a, 2) == coordinate(b, 2);
  };
  std::sort(points.begin(), points.end(), less);
  for (std::size_t run = 0; run < points.size();)
  {
    std::size_t runEnd = run + 1;
    while (runEnd < points.size() && same(points[run], points[runEnd]))
      ++runEnd;
    if (runEnd - run > 1 && this->SeamPointMap.empty())
    {
      this->SeamPointMap.resize(static_cast<std::size_t>(mesh.NumberOfPoints));
      for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
        this->SeamPointMap[p] = p;
    }
    for (std::size_t i = run + 1; i < runEnd; ++i)
      this->SeamPointMap[points[i]] = points[run]; // ids increase within a run
    run = runEnd;
  }
}

void FaceAdjacency::BuildTopology(const TetMeshView& mesh)
{
  const std::int64_t nt = mesh.NumberOfTets;
  if (nt >= (std::int64_t(1) << 31))
    throw std::length_error("uvr::FaceAdjacency: more than 2^31 - 1 tets");
  this->NumberOfTets = nt;
  this->NeighborIds.assign(4 * nt, -1);
  this->FaceRefs.assign(4 * nt, -1);
  this->FaceCells.clear();
  this->Planes.clear();
  this->ErrorExponents.clear();
  this->Status.resize(nt);
  this->NumberOfBoundaryFaces = 0;
  this->NumberOfNonManifoldFaces = 0;
  this->NumberOfDegenerateTets = 0;
  this->NumberOfDuplicateBoundaryFaces = 0;
  this->NumberOfFoldedFaces = 0;

  double lo[3] = { 0, 0, 0 }, hi[3] = { 0, 0, 0 };
  double maxNorm2 = 0.0;
  bool first = true;
  for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
  {
    const double* x = mesh.Points + 3 * p;
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      continue;
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = first ? x[k] : std::min(lo[k], x[k]);
      hi[k] = first ? x[k] : std::max(hi[k], x[k]);
    }
    first = false;
    maxNorm2 = std::max(maxNorm2, Dot(x, x));
  }
  this->MaxPointNorm = std::sqrt(maxNorm2);
  double r2 = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    this->Center[k] = 0.5 * (lo[k] + hi[k]);
    r2 += 0.25 * (hi[k] - lo[k]) * (hi[k] - lo[k]);
  }
  this->Radius = std::sqrt(r2);

  for (std::int64_t t = 0; t < nt; ++t)
  {
    this->Status[t] = ClassifyTet(mesh, mesh.Tets + 4 * t);
    if (this->Status[t] != TetValid)
      ++this->NumberOfDegenerateTets;
  }

  // Counting sort of all faces by their smallest id: buckets average a few dozen faces.
  std::vector<std::int64_t> bucketStart(mesh.NumberOfPoints + 1, 0);
  for (std::int64_t t = 0; t < nt; ++t)
  {
    if (this->Status[t] > TetFlat)
      continue;
    for (int f = 0; f < 4; ++f)
    {
      std::int64_t ids[3];
      FaceIds(mesh.Tets + 4 * t, f, ids);
      ++bucketStart[ids[0] + 1];
    }
  }
  for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
    bucketStart[p + 1] += bucketStart[p];

  if (mesh.NumberOfPoints <= (std::int64_t(1) << 32))
    this->MatchFaces<PackedRecord>(mesh, bucketStart);
  else
    this->MatchFaces<WideRecord>(mesh, bucketStart);

  this->NumberFacesByTet();
  this->BoundaryFaces.clear();
  for (std::int64_t t = 0; t < nt; ++t)
    if (this->Status[t] <= TetFlat)
      for (int f = 0; f < 4; ++f)
        if (this->NeighborIds[4 * t + f] < 0)
          this->BoundaryFaces.push_back(4 * t + f);
  this->CompactNeighbors.assign(this->NeighborIds.begin(), this->NeighborIds.end());
  this->CountDuplicateBoundaryFaces(mesh);
}

void FaceAdjacency::NumberFacesByTet()
{
  // Matching numbers faces by their smallest point id, which scatters the faces of one tet
  // over the face arrays. Numbered in order of their first tet instead, the per-frame pass
  // over the tets reads the face results almost sequentially.
  const std::int64_t nf = static_cast<std::int64_t>(this->Planes.size());
  std::vector<std::int32_t> newIndex(nf);
  std::int32_t next = 0;
  for (std::int32_t& r : this->FaceRefs)
    if (r >= 0 && (r & 1) == 0) // A always has the smaller tet id, so it comes first
      newIndex[r >> 1] = next++;
  for (std::int32_t& r : this->FaceRefs)
    if (r >= 0)
      r = 2 * newIndex[r >> 1] + (r & 1);
  std::vector<std::int64_t> cells(this->FaceCells.size());
  std::vector<FacePlane> planes(nf);
  std::vector<std::uint8_t> exponents(nf);
  for (std::int64_t i = 0; i < nf; ++i)
  {
    const std::int32_t j = newIndex[i];
    cells[2 * j] = this->FaceCells[2 * i];
    cells[2 * j + 1] = this->FaceCells[2 * i + 1];
    planes[j] = this->Planes[i];
    exponents[j] = this->ErrorExponents[i];
  }
  this->FaceCells.swap(cells);
  this->Planes.swap(planes);
  this->ErrorExponents.swap(exponents);
}

template <typename Record>
void FaceAdjacency::MatchFaces(
  const TetMeshView& mesh, const std::vector<std::int64_t>& bucketStart)
{
  const std::int64_t nt = mesh.NumberOfTets;
  std::vector<Record> records(bucketStart.back());
  {
    std::vector<std::int64_t> fill(bucketStart.begin(), bucketStart.end() - 1);
    for (std::int64_t t = 0; t < nt; ++t)
    {
      if (this->Status[t] > TetFlat)
        continue;
      for (int f = 0; f < 4; ++f)
      {
        std::int64_t ids[3];
        FaceIds(mesh.Tets + 4 * t, f, ids);
        records[fill[ids[0]]++] = Record::Make(ids[1], ids[2], 4 * t + f);
      }
    }
  }

  const std::int64_t expectedInterior = bucketStart.back() / 2;
  this->FaceCells.reserve(2 * expectedInterior);
  this->Planes.reserve(expectedInterior);
  this->ErrorExponents.reserve(expectedInterior);

  for (std::int64_t a = 0; a < mesh.NumberOfPoints; ++a)
  {
    Record* begin = records.data() + bucketStart[a];
    Record* end = records.data() + bucketStart[a + 1];
    std::sort(begin, end);
    for (Record* run = begin; run != end;)
    {
      Record* runEnd = run + 1;
      while (runEnd != end && runEnd->SameFace(*run))
        ++runEnd;
      const std::int64_t uses = runEnd - run;
      if (uses == 2)
      {
        std::int64_t ids[3];
        FaceIds(mesh.Tets + 4 * (run->TetFace / 4), static_cast<int>(run->TetFace % 4), ids);
        this->AddInteriorFace(mesh, ids, run[0].TetFace, run[1].TetFace);
      }
      else
      {
        this->NumberOfBoundaryFaces += uses;
        if (uses > 2)
          ++this->NumberOfNonManifoldFaces;
      }
      run = runEnd;
    }
  }
}

void FaceAdjacency::AddInteriorFace(
  const TetMeshView& mesh, const std::int64_t ids[3], std::int64_t tfA, std::int64_t tfB)
{
  const std::int64_t tetA = tfA / 4, tetB = tfB / 4;
  const int faceA = static_cast<int>(tfA % 4), faceB = static_cast<int>(tfB % 4);
  const std::int64_t index = static_cast<std::int64_t>(this->Planes.size());
  this->NeighborIds[tfA] = tetB;
  this->NeighborIds[tfB] = tetA;
  if (index >= (std::int64_t(1) << 30))
    throw std::length_error("uvr::FaceAdjacency: more than 2^30 interior faces");
  this->FaceRefs[tfA] = static_cast<std::int32_t>(2 * index);
  this->FaceRefs[tfB] = static_cast<std::int32_t>(2 * index + 1);
  this->FaceCells.push_back(tetA);
  this->FaceCells.push_back(tetB);

  const double* p0 = mesh.Points + 3 * ids[0];
  const double* p1 = mesh.Points + 3 * ids[1];
  const double* p2 = mesh.Points + 3 * ids[2];
  double u[3], v[3], n[3], c[3];
  for (int k = 0; k < 3; ++k)
  {
    u[k] = p1[k] - p0[k];
    v[k] = p2[k] - p0[k];
    c[k] = (p0[k] + p1[k] + p2[k]) / 3.0;
  }
  Cross(u, v, n);
  const double len = std::sqrt(Dot(n, n));
  FacePlane plane = { { 0.0, 0.0, 0.0 }, 0.0 };
  int exponent = 0;
  const bool flatA = this->Status[tetA] != TetValid, flatB = this->Status[tetB] != TetValid;
  if (len > 0.0 && !(flatA && flatB))
  {
    for (int k = 0; k < 3; ++k)
      n[k] /= len;
    // Orient by the opposite vertex of a cell that has volume: the side of a flat cell's
    // opposite vertex is noise. With both cells valid, the farther vertex is the surer one.
    const double* oppA = mesh.Points + 3 * mesh.Tets[4 * tetA + faceA];
    const double* oppB = mesh.Points + 3 * mesh.Tets[4 * tetB + faceB];
    double dA = 0.0, dB = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      dA += n[k] * (oppA[k] - c[k]);
      dB += n[k] * (oppB[k] - c[k]);
    }
    const bool useA = flatB || (!flatA && std::fabs(dA) >= std::fabs(dB));
    const double sign = useA ? (dA < 0.0 ? 1.0 : -1.0) : (dB > 0.0 ? 1.0 : -1.0);
    if (!flatA && !flatB && ((dA < 0.0) == (dB < 0.0)) && dA != 0.0 && dB != 0.0)
      ++this->NumberOfFoldedFaces;
    for (int k = 0; k < 3; ++k)
      plane.Normal[k] = sign * n[k];
    plane.Offset = Dot(plane.Normal, c);
    // Relative error of the normal's direction: each edge carries an absolute rounding error
    // of about eps*max|p|, so the cross product errs by eps*max|p|*(|u|+|v|).
    const double g = this->MaxPointNorm * (std::sqrt(Dot(u, u)) + std::sqrt(Dot(v, v))) / len;
    if (g > 1.0)
    {
      std::frexp(g, &exponent);
      exponent = std::min(exponent, 255);
    }
  }
  this->Planes.push_back(plane);
  this->ErrorExponents.push_back(static_cast<std::uint8_t>(exponent));
}

void FaceAdjacency::CountDuplicateBoundaryFaces(const TetMeshView& mesh)
{
  this->MapCoincidentBoundaryPoints(mesh);
  if (this->SeamPointMap.empty())
    return;
  std::vector<std::int64_t> ids(3 * this->BoundaryFaces.size()),
    offsets(this->BoundaryFaces.size() + 1);
  for (std::size_t f = 0; f < this->BoundaryFaces.size(); ++f)
  {
    const std::int64_t tf = this->BoundaryFaces[f];
    FaceIds(mesh.Tets + 4 * (tf / 4), static_cast<int>(tf % 4), ids.data() + 3 * f);
    offsets[f + 1] = static_cast<std::int64_t>(3 * (f + 1));
  }
  this->NumberOfDuplicateBoundaryFaces = CountCoincidentFaces(ids.data(), offsets.data(),
    static_cast<std::int64_t>(this->BoundaryFaces.size()), this->SeamPointMap.data(), false);
}
}
