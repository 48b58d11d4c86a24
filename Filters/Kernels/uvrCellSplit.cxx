#include "uvrCellSplit.h"

#include "uvrExactPredicates.h"

#include <algorithm>
#include <array>

namespace uvr
{
namespace
{
constexpr int kMaxNodes = 12;
constexpr int kMaxTriangles = 24;
constexpr int kSteinerLocal = kMaxNodes; // local index of the centroid in a candidate

// Outward faces (right-hand rule) of positively oriented cells, in VTK node order, flattened
// with a terminating -1 per face.
constexpr int kTetraFaces[] = { 0, 1, 3, -1, 1, 2, 3, -1, 2, 0, 3, -1, 0, 2, 1, -1 };
constexpr int kHexFaces[] = { 0, 3, 2, 1, -1, 4, 5, 6, 7, -1, 0, 1, 5, 4, -1, 1, 2, 6, 5, -1, 2, 3,
  7, 6, -1, 3, 0, 4, 7, -1 };
constexpr int kWedgeFaces[] = { 0, 1, 2, -1, 3, 5, 4, -1, 0, 3, 4, 1, -1, 1, 4, 5, 2, -1, 2, 5, 3,
  0, -1 };
constexpr int kPyramidFaces[] = { 0, 3, 2, 1, -1, 0, 1, 4, -1, 1, 2, 4, -1, 2, 3, 4, -1, 3, 0, 4,
  -1 };
// A voxel is a hexahedron numbered x-fastest: hexNode[k] = voxelNode[kHexFromVoxel[k]].
constexpr int kHexFromVoxel[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };

// Hex split into 5 tets when every face diagonal joins nodes of one of the two inscribed tets
// {0,2,5,7} or {1,3,4,6}; orders checked positive on the unit cube.
constexpr unsigned kHexClassA = (1u << 0) | (1u << 2) | (1u << 5) | (1u << 7);
constexpr unsigned kHexClassB = (1u << 1) | (1u << 3) | (1u << 4) | (1u << 6);
constexpr int kHexFiveA[5][4] = { { 0, 5, 2, 7 }, { 1, 2, 0, 5 }, { 3, 0, 2, 7 }, { 4, 7, 5, 0 },
  { 6, 5, 7, 2 } };
constexpr int kHexFiveB[5][4] = { { 1, 3, 4, 6 }, { 0, 1, 3, 4 }, { 2, 3, 1, 6 }, { 5, 4, 6, 1 },
  { 7, 6, 4, 3 } };

void AppendPrismFaces(int n, std::vector<int>& nodes, std::vector<int>& offsets)
{
  offsets.push_back(static_cast<int>(nodes.size()));
  nodes.push_back(0);
  for (int i = n - 1; i >= 1; --i)
  {
    nodes.push_back(i);
  }
  offsets.push_back(static_cast<int>(nodes.size()));
  for (int i = 0; i < n; ++i)
  {
    nodes.push_back(n + i);
  }
  for (int i = 0; i < n; ++i)
  {
    const int j = (i + 1) % n;
    offsets.push_back(static_cast<int>(nodes.size()));
    nodes.insert(nodes.end(), { i, j, n + j, n + i });
  }
  offsets.push_back(static_cast<int>(nodes.size()));
}

void AppendTable(const int* table, int size, std::vector<int>& nodes, std::vector<int>& offsets)
{
  offsets.push_back(static_cast<int>(nodes.size()));
  for (int i = 0; i < size; ++i)
  {
    if (table[i] < 0)
    {
      offsets.push_back(static_cast<int>(nodes.size()));
    }
    else
    {
      nodes.push_back(table[i]);
    }
  }
}

// Fan from the smallest global id; on equal ids (collapsed faces) the first one wins, which still
// yields the neighbour's triangle plus zero-area ones.
template <typename Emit>
void FanFromSmallest(const int* face, int n, const std::int64_t* ids, Emit emit)
{
  int start = 0;
  for (int j = 1; j < n; ++j)
  {
    if (ids[face[j]] < ids[face[start]])
    {
      start = j;
    }
  }
  for (int t = 1; t + 1 < n; ++t)
  {
    emit(face[start], face[(start + t) % n], face[(start + t + 1) % n]);
  }
}

struct Candidate
{
  int NumberOfTets = 0;
  std::array<std::array<int, 4>, kMaxTriangles> Tets;
  std::array<signed char, kMaxTriangles> Sign;
  bool UsesSteiner = false;
  int Positive = 0;
  int Negative = 0;
  int DegenerateZero = 0; // zero volume with a zero-area face: harmless to drop
  int FlatZero = 0;       // zero volume with four proper faces: dropping it opens a crack

  void Add(int a, int b, int c, int d) { Tets[NumberOfTets++] = { a, b, c, d }; }
  bool Valid() const { return FlatZero == 0 && !(Positive > 0 && Negative > 0); }
  int Badness() const { return std::min(Positive, Negative) + FlatZero; }
};

void Evaluate(Candidate& cand, const double (*local)[3])
{
  cand.Positive = cand.Negative = cand.DegenerateZero = cand.FlatZero = 0;
  for (int i = 0; i < cand.NumberOfTets; ++i)
  {
    const auto& t = cand.Tets[i];
    const int s = Orient3D(local[t[0]], local[t[1]], local[t[2]], local[t[3]]);
    cand.Sign[i] = static_cast<signed char>(s);
    if (s > 0)
    {
      ++cand.Positive;
    }
    else if (s < 0)
    {
      ++cand.Negative;
    }
    else
    {
      bool zeroAreaFace = false;
      for (int f = 0; f < 4 && !zeroAreaFace; ++f)
      {
        zeroAreaFace =
          Collinear(local[t[(f + 1) % 4]], local[t[(f + 2) % 4]], local[t[(f + 3) % 4]]);
      }
      ++(zeroAreaFace ? cand.DegenerateZero : cand.FlatZero);
    }
  }
}
}

bool IsSplittableCellType(int vtkCellType)
{
  return vtkCellType >= static_cast<int>(LinearCellType::Tetra) &&
    vtkCellType <= static_cast<int>(LinearCellType::HexagonalPrism);
}

bool CellSplitter::GetFaces(
  LinearCellType type, std::vector<int>& faceNodes, std::vector<int>& faceOffsets)
{
  faceNodes.clear();
  faceOffsets.clear();
  switch (type)
  {
    case LinearCellType::Tetra:
      AppendTable(kTetraFaces, static_cast<int>(std::size(kTetraFaces)), faceNodes, faceOffsets);
      return true;
    case LinearCellType::Hexahedron:
      AppendTable(kHexFaces, static_cast<int>(std::size(kHexFaces)), faceNodes, faceOffsets);
      return true;
    case LinearCellType::Voxel:
      AppendTable(kHexFaces, static_cast<int>(std::size(kHexFaces)), faceNodes, faceOffsets);
      for (int& node : faceNodes)
      {
        node = kHexFromVoxel[node];
      }
      return true;
    case LinearCellType::Wedge:
      AppendTable(kWedgeFaces, static_cast<int>(std::size(kWedgeFaces)), faceNodes, faceOffsets);
      return true;
    case LinearCellType::Pyramid:
      AppendTable(
        kPyramidFaces, static_cast<int>(std::size(kPyramidFaces)), faceNodes, faceOffsets);
      return true;
    case LinearCellType::PentagonalPrism:
      AppendPrismFaces(5, faceNodes, faceOffsets);
      return true;
    case LinearCellType::HexagonalPrism:
      AppendPrismFaces(6, faceNodes, faceOffsets);
      return true;
  }
  return false;
}

void CellSplitter::AppendFanTriangulation(
  const std::int64_t* polygon, int n, std::vector<std::int64_t>& triangles)
{
  std::array<int, 64> local;
  if (n < 3 || n > static_cast<int>(local.size()))
  {
    return;
  }
  for (int i = 0; i < n; ++i)
  {
    local[i] = i;
  }
  FanFromSmallest(local.data(), n, polygon,
    [&](int a, int b, int c) {
      triangles.insert(triangles.end(), { polygon[a], polygon[b], polygon[c] });
    });
}

namespace
{
// The face lists of every linear cell type, Tetra (10) to HexagonalPrism (16), built once.
constexpr int kNumberOfLinearTypes = 7;
struct FaceLists
{
  std::array<std::vector<int>, kNumberOfLinearTypes> Nodes, Offsets;
  FaceLists()
  {
    for (int t = 0; t < kNumberOfLinearTypes; ++t)
    {
      CellSplitter::GetFaces(
        static_cast<LinearCellType>(static_cast<int>(LinearCellType::Tetra) + t), this->Nodes[t],
        this->Offsets[t]);
    }
  }
};
}

bool CellSplitter::FaceTable(
  LinearCellType type, const std::vector<int>*& faceNodes, const std::vector<int>*& faceOffsets)
{
  static const FaceLists lists;
  const int t = static_cast<int>(type) - static_cast<int>(LinearCellType::Tetra);
  faceNodes = faceOffsets = nullptr;
  if (t < 0 || t >= kNumberOfLinearTypes || lists.Offsets[t].empty())
  {
    return false;
  }
  faceNodes = &lists.Nodes[t];
  faceOffsets = &lists.Offsets[t];
  return true;
}

bool CellSplitter::AppendBoundaryTriangles(
  LinearCellType type, const std::int64_t* ids, std::vector<std::int64_t>& triangles)
{
  const std::vector<int>* nodes;
  const std::vector<int>* offsets;
  if (!ids || !FaceTable(type, nodes, offsets))
  {
    return false;
  }
  for (std::size_t f = 0; f + 1 < offsets->size(); ++f)
  {
    FanFromSmallest(nodes->data() + (*offsets)[f], (*offsets)[f + 1] - (*offsets)[f], ids,
      [&](int a, int b, int c) {
        triangles.insert(triangles.end(), { ids[a], ids[b], ids[c] });
      });
  }
  return true;
}

CellSplitReport CellSplitter::Split(LinearCellType type, const std::int64_t* ids,
  const double* points, std::vector<std::int64_t>& tets, std::vector<SteinerPoint>& steiner) const
{
  const int n = NumberOfCellNodes(type);
  if (!ids || !points || n == 0)
  {
    CellSplitReport bad;
    bad.Ok = false;
    return bad;
  }

  // A tet has nothing to choose; a flat one is simply dropped.
  if (type == LinearCellType::Tetra)
  {
    CellSplitReport report;
    std::array<std::int64_t, 4> t = { ids[0], ids[1], ids[2], ids[3] };
    const int s =
      Orient3D(points + 3 * t[0], points + 3 * t[1], points + 3 * t[2], points + 3 * t[3]);
    if (s == 0)
    {
      report.ZeroVolumeDropped = 1;
      return report;
    }
    if (s < 0)
    {
      std::swap(t[1], t[2]);
      report.InvertedFixed = 1;
      report.Mirrored = true;
    }
    tets.insert(tets.end(), t.begin(), t.end());
    report.TetsAppended = 1;
    return report;
  }

  std::array<std::int64_t, kMaxNodes> cellIds;
  LinearCellType faceType = type;
  if (type == LinearCellType::Voxel)
  {
    // Renumbered as a hexahedron so the 5-tet tables (hex order) apply.
    for (int k = 0; k < 8; ++k)
    {
      cellIds[k] = ids[kHexFromVoxel[k]];
    }
    faceType = LinearCellType::Hexahedron;
  }
  else
  {
    std::copy(ids, ids + n, cellIds.begin());
  }

  const std::vector<int>* faceNodes;
  const std::vector<int>* faceOffsets;
  FaceTable(faceType, faceNodes, faceOffsets); // a supported type: n > 0 above
  const std::vector<int>& nodes = *faceNodes;
  const std::vector<int>& offsets = *faceOffsets;
  std::array<int, 3 * kMaxTriangles> triangles;
  int numberOfTriangles = 0;
  for (std::size_t f = 0; f + 1 < offsets.size(); ++f)
  {
    FanFromSmallest(nodes.data() + offsets[f], offsets[f + 1] - offsets[f], cellIds.data(),
      [&](int a, int b, int c)
      {
        triangles[3 * numberOfTriangles] = a;
        triangles[3 * numberOfTriangles + 1] = b;
        triangles[3 * numberOfTriangles + 2] = c;
        ++numberOfTriangles;
      });
  }
  return this->SplitTriangulatedCell(cellIds.data(), n, triangles.data(), numberOfTriangles, points,
    tets, steiner, faceType == LinearCellType::Hexahedron);
}

CellSplitReport CellSplitter::SplitTriangulatedCell(const std::int64_t* ids, int n,
  const int* localTriangles, int numberOfTriangles, const double* points,
  std::vector<std::int64_t>& tets, std::vector<SteinerPoint>& steiner, bool hexFiveTet) const
{
  CellSplitReport report;
  if (!ids || !localTriangles || !points || n < 4 || n > kMaxNodes || numberOfTriangles < 4 ||
    numberOfTriangles > kMaxTriangles)
  {
    report.Ok = false;
    return report;
  }

  for (int i = 0; i < 3 * numberOfTriangles; ++i)
  {
    if (localTriangles[i] < 0 || localTriangles[i] >= n)
    {
      report.Ok = false;
      return report;
    }
  }

  double local[kMaxNodes + 1][3];
  double centre[3] = { 0, 0, 0 };
  for (int i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      local[i][k] = points[3 * ids[i] + k];
      centre[k] += local[i][k] / n;
    }
  }
  std::copy(centre, centre + 3, local[kSteinerLocal]);

  const auto tri = [&](int t, int k) { return localTriangles[3 * t + k]; };

  // Candidates in order of preference; the first valid one without any zero tet wins outright.
  Candidate best;
  bool haveBest = false;
  Candidate fallback;
  bool haveFallback = false;
  Candidate cand;
  const auto consider = [&]() -> bool
  {
    Evaluate(cand, local);
    if (cand.Valid())
    {
      if (!haveBest || cand.DegenerateZero < best.DegenerateZero)
      {
        best = cand;
        haveBest = true;
      }
      return cand.DegenerateZero == 0;
    }
    if (!haveFallback || cand.Badness() < fallback.Badness())
    {
      fallback = cand;
      haveFallback = true;
    }
    return false;
  };

  bool done = false;
  if (hexFiveTet && n == 8)
  {
    unsigned diagonalNodes = 0;
    int diagonalCount = 0;
    for (int t = 0; t < numberOfTriangles; ++t)
    {
      for (int e = 0; e < 3; ++e)
      {
        const int a = tri(t, e), b = tri(t, (e + 1) % 3);
        // Hex edges join nodes differing by one step around a cap, or a node and the one above it.
        const bool sameCap = (a < 4) == (b < 4);
        const bool isEdge =
          sameCap ? ((a - b + 4) % 4 == 1 || (b - a + 4) % 4 == 1) : (a % 4 == b % 4);
        if (!isEdge && a < b)
        {
          diagonalNodes |= (1u << a) | (1u << b);
          ++diagonalCount;
        }
      }
    }
    const bool inA = (diagonalNodes & ~kHexClassA) == 0;
    const bool inB = (diagonalNodes & ~kHexClassB) == 0;
    if (diagonalCount == 6 && (inA || inB))
    {
      cand = Candidate();
      for (const auto& t : (inA ? kHexFiveA : kHexFiveB))
      {
        cand.Add(t[0], t[1], t[2], t[3]);
      }
      done = consider();
    }
  }

  std::array<int, kMaxNodes> order;
  for (int i = 0; i < n; ++i)
  {
    order[i] = i;
  }
  std::stable_sort(order.begin(), order.begin() + n, [&](int a, int b) { return ids[a] < ids[b]; });
  for (int k = 0; k < n && !done; ++k)
  {
    const int v = order[k];
    cand = Candidate();
    for (int t = 0; t < numberOfTriangles; ++t)
    {
      if (tri(t, 0) != v && tri(t, 1) != v && tri(t, 2) != v)
      {
        cand.Add(v, tri(t, 0), tri(t, 1), tri(t, 2));
      }
    }
    done = consider();
  }

  if (!haveBest)
  {
    cand = Candidate();
    cand.UsesSteiner = true;
    for (int t = 0; t < numberOfTriangles; ++t)
    {
      cand.Add(kSteinerLocal, tri(t, 0), tri(t, 1), tri(t, 2));
    }
    consider();
  }

  const Candidate& chosen = haveBest ? best : fallback;
  // All-zero means the cell has no volume at all: nothing to render, nothing self-intersecting.
  report.SelfIntersecting = !haveBest && (chosen.Positive + chosen.Negative) > 0;
  report.Mirrored = chosen.Negative > 0 && chosen.Positive == 0;

  std::int64_t steinerId = 0;
  if (chosen.UsesSteiner)
  {
    SteinerPoint sp;
    std::copy(centre, centre + 3, sp.Position);
    sp.PointIds.assign(ids, ids + n);
    sp.Weights.assign(n, 1.0 / n);
    steinerId = -1 - static_cast<std::int64_t>(steiner.size());
    steiner.push_back(std::move(sp));
    report.SteinerPointsAdded = 1;
  }
  for (int i = 0; i < chosen.NumberOfTets; ++i)
  {
    if (chosen.Sign[i] == 0)
    {
      ++report.ZeroVolumeDropped;
      continue;
    }
    std::array<std::int64_t, 4> t;
    for (int k = 0; k < 4; ++k)
    {
      const int l = chosen.Tets[i][k];
      t[k] = l == kSteinerLocal ? steinerId : ids[l];
    }
    if (chosen.Sign[i] < 0)
    {
      std::swap(t[1], t[2]);
      ++report.InvertedFixed;
    }
    tets.insert(tets.end(), t.begin(), t.end());
    ++report.TetsAppended;
  }
  return report;
}
}
