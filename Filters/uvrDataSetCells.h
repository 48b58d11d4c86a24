// uvrDataSetCells: private helpers shared by vtkCrackFreeTetrahedralize and vtkTetMeshVerifier
// (header only, not installed). They read any vtkDataSet's 3D cells as global point ids, give the
// polygon faces of those cells by the same rules the splitter uses, and find exactly coincident
// points.
//
// Cell rules, in one place so that the filter and the verifier can never disagree:
//  - linear cells (VTK_TETRA ... VTK_HEXAGONAL_PRISM): uvr::CellSplitter's faces;
//  - VTK_POLYHEDRON: the faces of its face stream (only from a vtkUnstructuredGrid);
//  - VTK_QUADRATIC_TETRA and 10-node VTK_LAGRANGE_TETRAHEDRON: split through all 10 nodes, each
//  face
//    becomes 4 triangles (corner triangles and the middle one);
//  - every other higher-order 3D cell: its corner nodes only, as the linear cell of the same shape
//    (curved faces are flattened; such a cell conforms with neighbours of the same kind only);
//  - structured grids: cell (i,j,k) is the hexahedron of points (i,j,k) .. (i+1,j+1,k+1) in VTK
//  order.
#ifndef uvrDataSetCells_h
#define uvrDataSetCells_h

#include "uvrCellSplit.h"
#include "uvrPolyhedronTetrahedralizer.h"

#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkDoubleArray.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkSMPTools.h"
#include "vtkStructuredGrid.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <vector>

namespace uvr
{
namespace vtkinternal
{
/// What a cell of the input becomes.
enum class CellKind
{
  Linear,         // CellSplitter type in LinearType, ids = its nodes
  QuadraticTetra, // 10 nodes
  Polyhedron,     // faces from the face stream
  LowerDimension, // 0D, 1D, 2D: dropped
  Unsupported     // a 3D cell that none of the rules handles (e.g. VTK_CONVEX_POINT_SET)
};

struct CellKindInfo
{
  CellKind Kind = CellKind::Unsupported;
  LinearCellType LinearType = LinearCellType::Tetra;
};

inline CellKindInfo ClassifyCell(int type, vtkIdType npts)
{
  CellKindInfo info;
  // A linear cell, or the corners of a higher-order one, when the cell has that many nodes.
  const auto corners = [&](LinearCellType t)
  {
    info.Kind = npts < NumberOfCellNodes(t) ? CellKind::Unsupported : CellKind::Linear;
    info.LinearType = t;
  };
  if (IsSplittableCellType(type))
  {
    corners(static_cast<LinearCellType>(type));
    return info;
  }
  switch (type)
  {
    case VTK_POLYHEDRON:
      info.Kind = CellKind::Polyhedron;
      return info;
    case VTK_QUADRATIC_TETRA:
      info.Kind = npts >= 10 ? CellKind::QuadraticTetra : CellKind::Unsupported;
      return info;
    case VTK_LAGRANGE_TETRAHEDRON:
      // Order 2 Lagrange tets number their edge nodes like VTK_QUADRATIC_TETRA.
      if (npts == 10)
      {
        info.Kind = CellKind::QuadraticTetra;
      }
      else
      {
        corners(LinearCellType::Tetra);
      }
      return info;
    case VTK_BEZIER_TETRAHEDRON:
      corners(LinearCellType::Tetra);
      return info;
    case VTK_QUADRATIC_HEXAHEDRON:
    case VTK_TRIQUADRATIC_HEXAHEDRON:
    case VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON:
    case VTK_LAGRANGE_HEXAHEDRON:
    case VTK_BEZIER_HEXAHEDRON:
      corners(LinearCellType::Hexahedron);
      return info;
    case VTK_QUADRATIC_WEDGE:
    case VTK_QUADRATIC_LINEAR_WEDGE:
    case VTK_BIQUADRATIC_QUADRATIC_WEDGE:
    case VTK_LAGRANGE_WEDGE:
    case VTK_BEZIER_WEDGE:
      corners(LinearCellType::Wedge);
      return info;
    case VTK_QUADRATIC_PYRAMID:
    case VTK_TRIQUADRATIC_PYRAMID:
    case VTK_LAGRANGE_PYRAMID:
    case VTK_BEZIER_PYRAMID:
      corners(LinearCellType::Pyramid);
      return info;
    default:
      break;
  }
  info.Kind = vtkCellTypes::GetDimension(static_cast<unsigned char>(type)) < 3
    ? CellKind::LowerDimension
    : CellKind::Unsupported;
  return info;
}

/// Local node of the midpoint of edge (a, b) of a quadratic tet (corners 0..3).
inline int QuadraticTetMid(int a, int b)
{
  static const int mid[4][4] = { { -1, 4, 6, 7 }, { 4, -1, 5, 8 }, { 6, 5, -1, 9 },
    { 7, 8, 9, -1 } };
  return mid[a][b];
}

/// The 16 boundary triangles of a quadratic tet, local nodes, outward for a positive cell.
inline const std::array<std::array<int, 3>, 16>& QuadraticTetTriangles()
{
  static const std::array<std::array<int, 3>, 16> triangles = []
  {
    static const int faces[4][3] = { { 0, 1, 3 }, { 1, 2, 3 }, { 2, 0, 3 }, { 0, 2, 1 } };
    std::array<std::array<int, 3>, 16> t{};
    int n = 0;
    for (const auto& f : faces)
    {
      const int a = f[0], b = f[1], c = f[2];
      const int ab = QuadraticTetMid(a, b), bc = QuadraticTetMid(b, c), ca = QuadraticTetMid(c, a);
      t[n++] = { a, ab, ca };
      t[n++] = { ab, b, bc };
      t[n++] = { ca, bc, c };
      t[n++] = { ab, bc, ca };
    }
    return t;
  }();
  return triangles;
}

/// Reads the cells of any vtkDataSet as global ids. Thread-safe once constructed (the constructor
/// makes the first, serial call that vtkDataSet::GetCellPoints asks for).
class CellSource
{
public:
  explicit CellSource(vtkDataSet* input)
    : Input(input)
  {
    this->Grid = vtkUnstructuredGrid::SafeDownCast(input);
    int dims[3] = { 0, 0, 0 };
    if (auto* image = vtkImageData::SafeDownCast(input))
    {
      image->GetDimensions(dims);
      this->Structured = true;
    }
    else if (auto* rect = vtkRectilinearGrid::SafeDownCast(input))
    {
      rect->GetDimensions(dims);
      this->Structured = true;
    }
    else if (auto* sg = vtkStructuredGrid::SafeDownCast(input))
    {
      sg->GetDimensions(dims);
      this->Structured = true;
      if (sg->HasAnyBlankCells())
      {
        this->Blanked = sg;
      }
    }
    std::copy(dims, dims + 3, this->Dims);
    this->NumberOfCells = input->GetNumberOfCells();
    if (this->Structured)
    {
      // Only a full 3D block has volume cells; otherwise every cell is lower-dimensional.
      this->Structured3D = dims[0] > 1 && dims[1] > 1 && dims[2] > 1;
    }
    else if (!this->Grid && this->NumberOfCells > 0)
    {
      // The first GetCellPoints builds the data set's lazy cell structures: here, before threads
      // read them.
      vtkNew<vtkIdList> ids;
      input->GetCellPoints(0, ids);
    }
  }

  vtkIdType GetNumberOfCells() const { return this->NumberOfCells; }
  bool IsStructured() const { return this->Structured; }
  bool IsStructured3D() const { return this->Structured3D; }

  /// Structured cell (i,j,k) = cellId as a hexahedron, unmapped point ids.
  void StructuredHex(vtkIdType cellId, std::int64_t ids[8]) const
  {
    const std::int64_t nx = this->Dims[0] - 1, ny = this->Dims[1] - 1;
    const std::int64_t i = cellId % nx, j = (cellId / nx) % ny, k = cellId / (nx * ny);
    const std::int64_t px = this->Dims[0],
                       pxy = static_cast<std::int64_t>(this->Dims[0]) * this->Dims[1];
    const std::int64_t base = i + px * j + pxy * k;
    ids[0] = base;
    ids[1] = base + 1;
    ids[2] = base + 1 + px;
    ids[3] = base + px;
    for (int q = 0; q < 4; ++q)
    {
      ids[4 + q] = ids[q] + pxy;
    }
  }

  bool IsVisible(vtkIdType cellId) const
  {
    return !this->Blanked || this->Blanked->IsCellVisible(cellId);
  }

  /// The cell's type and all its point ids (mapped through `map` when given). For a polyhedron,
  /// also its faces (mapped): faceIds and faceOffsets (numberOfFaces+1 entries).
  int GetCell(vtkIdType cellId, vtkIdList* scratch, const std::int64_t* map,
    std::vector<std::int64_t>& ids, std::vector<std::int64_t>* faceIds = nullptr,
    std::vector<std::int64_t>* faceOffsets = nullptr) const
  {
    ids.clear();
    const auto mapped = [map](vtkIdType id)
    { return map ? map[id] : static_cast<std::int64_t>(id); };
    if (this->Structured)
    {
      if (!this->Structured3D)
      {
        return VTK_QUAD; // lower-dimensional: dropped by the caller
      }
      std::int64_t hex[8];
      this->StructuredHex(cellId, hex);
      for (std::int64_t id : hex)
      {
        ids.push_back(mapped(id));
      }
      return VTK_HEXAHEDRON;
    }
    int type;
    vtkIdType npts = 0;
    const vtkIdType* pts = nullptr;
    if (this->Grid)
    {
      type = this->Grid->GetCellType(cellId);
      this->Grid->GetCellPoints(cellId, npts, pts, scratch);
    }
    else
    {
      type = this->Input->GetCellType(cellId);
      this->Input->GetCellPoints(cellId, scratch);
      npts = scratch->GetNumberOfIds();
      pts = scratch->GetPointer(0);
    }
    for (vtkIdType k = 0; k < npts; ++k)
    {
      ids.push_back(mapped(pts[k]));
    }
    if (type == VTK_POLYHEDRON && faceIds && faceOffsets)
    {
      faceIds->clear();
      faceOffsets->assign(1, 0);
      vtkIdType nfaces = 0;
      const vtkIdType* stream = nullptr;
      if (this->Grid)
      {
        this->Grid->GetFaceStream(cellId, nfaces, stream);
      }
      for (vtkIdType f = 0; stream && f < nfaces; ++f)
      {
        const vtkIdType n = *stream++;
        for (vtkIdType k = 0; k < n; ++k)
        {
          faceIds->push_back(mapped(stream[k]));
        }
        stream += n;
        faceOffsets->push_back(static_cast<std::int64_t>(faceIds->size()));
      }
    }
    return type;
  }

private:
  vtkDataSet* Input;
  vtkUnstructuredGrid* Grid = nullptr;
  vtkStructuredGrid* Blanked = nullptr;
  bool Structured = false;
  bool Structured3D = false;
  int Dims[3] = { 0, 0, 0 };
  vtkIdType NumberOfCells = 0;
};

/// The polygon faces of one 3D cell by the rules above (global ids), appended; `fromPolyhedron`
/// gets one flag per face (polyhedron faces with 5+ nodes are triangulated by
/// PolyhedronTetrahedralizer::TriangulateFace, all others by the smallest-id fan).
inline bool AppendCellFaces(const CellKindInfo& info, const std::vector<std::int64_t>& ids,
  const std::vector<std::int64_t>& polyFaceIds, const std::vector<std::int64_t>& polyFaceOffsets,
  std::vector<std::int64_t>& faceIds, std::vector<std::int64_t>& faceOffsets,
  std::vector<char>& fromPolyhedron)
{
  if (faceOffsets.empty())
  {
    faceOffsets.push_back(0);
  }
  switch (info.Kind)
  {
    case CellKind::Linear:
    {
      const std::vector<int>* nodes;
      const std::vector<int>* offsets;
      if (!CellSplitter::FaceTable(info.LinearType, nodes, offsets))
      {
        return false;
      }
      for (std::size_t f = 0; f + 1 < offsets->size(); ++f)
      {
        for (int k = (*offsets)[f]; k < (*offsets)[f + 1]; ++k)
        {
          faceIds.push_back(ids[(*nodes)[k]]);
        }
        faceOffsets.push_back(static_cast<std::int64_t>(faceIds.size()));
        fromPolyhedron.push_back(0);
      }
      return true;
    }
    case CellKind::QuadraticTetra:
      for (const auto& t : QuadraticTetTriangles())
      {
        faceIds.insert(faceIds.end(), { ids[t[0]], ids[t[1]], ids[t[2]] });
        faceOffsets.push_back(static_cast<std::int64_t>(faceIds.size()));
        fromPolyhedron.push_back(0);
      }
      return true;
    case CellKind::Polyhedron:
      for (std::size_t f = 0; f + 1 < polyFaceOffsets.size(); ++f)
      {
        faceIds.insert(faceIds.end(), polyFaceIds.begin() + polyFaceOffsets[f],
          polyFaceIds.begin() + polyFaceOffsets[f + 1]);
        faceOffsets.push_back(static_cast<std::int64_t>(faceIds.size()));
        fromPolyhedron.push_back(1);
      }
      return polyFaceOffsets.size() > 1;
    default:
      return false;
  }
}

/// Triangulates one polygon face by the filter's rule (orientation kept), appending 3 ids per
/// triangle.
inline void TriangulateFaceByRule(const std::int64_t* face, int n, bool fromPolyhedron,
  const double* points, std::vector<std::int64_t>& triangles)
{
  if (fromPolyhedron && n > 4)
  {
    PolyhedronTetrahedralizer::TriangulateFace(face, n, points, triangles);
  }
  else
  {
    CellSplitter::AppendFanTriangulation(face, n, triangles);
  }
}

/// The dataset's point coordinates as 3 doubles per point id: the array itself when it already is
/// a contiguous vtkDoubleArray, else a (threaded) copy into `storage`.
inline const double* CoordinatesAsDoubles(vtkDataSet* input, std::vector<double>& storage)
{
  const vtkIdType n = input->GetNumberOfPoints();
  if (auto* ps = vtkPointSet::SafeDownCast(input))
  {
    vtkPoints* points = ps->GetPoints();
    if (!points)
    {
      return nullptr;
    }
    if (auto* d = vtkDoubleArray::FastDownCast(points->GetData()))
    {
      return d->GetPointer(0);
    }
    storage.resize(3 * static_cast<std::size_t>(n));
    vtkDataArray* data = points->GetData();
    vtkSMPTools::For(0, n,
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType i = begin; i < end; ++i)
        {
          data->GetTuple(i, storage.data() + 3 * i);
        }
      });
    return storage.data();
  }
  storage.resize(3 * static_cast<std::size_t>(n));
  if (n > 0)
  {
    double x[3];
    input->GetPoint(0, x); // the first call from one thread, as vtkDataSet::GetPoint asks
  }
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType i = begin; i < end; ++i)
      {
        input->GetPoint(i, storage.data() + 3 * i);
      }
    });
  return storage.data();
}

/// map[i] = the smallest id of the points with exactly the coordinates of point i. Returns the
/// number of points that are not their own representative (0: no duplicates, map left empty).
/// Points are bucketed by a hash of their coordinate bits and sorted as integers, which is much
/// cheaper than sorting by coordinates; equal coordinates are then compared within a bucket.
inline vtkIdType ExactCoincidenceMap(
  const double* points, vtkIdType n, std::vector<std::int64_t>& map)
{
  map.clear();
  std::vector<std::pair<std::uint64_t, std::int64_t>> keys(static_cast<std::size_t>(n));
  vtkSMPTools::For(0, n,
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType i = begin; i < end; ++i)
      {
        std::uint64_t h = 0x9E3779B97F4A7C15ull;
        for (int k = 0; k < 3; ++k)
        {
          double x = points[3 * i + k];
          x = x == 0.0 ? 0.0 : x; // -0 and +0 are the same point
          std::uint64_t bits;
          std::memcpy(&bits, &x, sizeof(bits));
          h ^= bits + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
          h *= 0xff51afd7ed558ccdull;
          h ^= h >> 33;
        }
        keys[i] = { h, i };
      }
    });
  vtkSMPTools::Sort(keys.begin(), keys.end());
  vtkIdType duplicates = 0;
  std::vector<std::int64_t> result;
  const auto same = [points](std::int64_t a, std::int64_t b)
  {
    const double* p = points + 3 * a;
    const double* q = points + 3 * b;
    return p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
  };
  for (std::size_t i = 0; i < keys.size();)
  {
    std::size_t j = i + 1;
    while (j < keys.size() && keys[j].first == keys[i].first)
    {
      ++j;
    }
    // Within a bucket ids ascend, so the first equal point met is the smallest id.
    for (std::size_t a = i + 1; a < j; ++a)
    {
      for (std::size_t b = i; b < a; ++b)
      {
        if (same(keys[a].second, keys[b].second))
        {
          if (result.empty())
          {
            result.resize(static_cast<std::size_t>(n));
            std::iota(result.begin(), result.end(), 0);
          }
          result[keys[a].second] = result[keys[b].second];
          ++duplicates;
          break;
        }
      }
    }
    i = j;
  }
  map.swap(result);
  return duplicates;
}

/// The "collapse" map: coincident points are identified (to their smallest id) only where two of
/// them belong to one cell, i.e. the collapsed edges and faces of degenerate cells (the singular
/// lines of structured grids). Seams, whose copies never meet in a cell, stay apart. Empty when
/// nothing collapses; returns the number of points mapped onto another.
inline vtkIdType CollapseMap(const CellSource& cells, const std::vector<std::int64_t>& coincidence,
  std::vector<std::int64_t>& map)
{
  map.clear();
  if (coincidence.empty())
  {
    return 0;
  }
  std::vector<char> duplicated(coincidence.size(), 0), collapse(coincidence.size(), 0);
  for (std::size_t i = 0; i < coincidence.size(); ++i)
  {
    if (coincidence[i] != static_cast<std::int64_t>(i))
    {
      duplicated[i] = 1;
      duplicated[coincidence[i]] = 1;
    }
  }
  vtkNew<vtkIdList> scratch;
  std::vector<std::int64_t> ids, reps;
  bool any = false;
  for (vtkIdType c = 0; c < cells.GetNumberOfCells(); ++c)
  {
    cells.GetCell(c, scratch, nullptr, ids);
    reps.clear();
    for (std::int64_t id : ids)
    {
      if (duplicated[id])
      {
        reps.push_back(coincidence[id]);
      }
    }
    if (reps.size() < 2)
    {
      continue;
    }
    std::sort(reps.begin(), reps.end());
    for (std::size_t k = 1; k < reps.size(); ++k)
    {
      if (reps[k] == reps[k - 1])
      {
        collapse[reps[k]] = 1;
        any = true;
      }
    }
  }
  if (!any)
  {
    return 0;
  }
  vtkIdType collapsed = 0;
  map.resize(coincidence.size());
  for (std::size_t i = 0; i < coincidence.size(); ++i)
  {
    map[i] = collapse[coincidence[i]] ? coincidence[i] : static_cast<std::int64_t>(i);
    collapsed += map[i] != static_cast<std::int64_t>(i);
  }
  return collapsed;
}

/// The polygon faces of all 3D cells that occur once (compared by their sets of distinct ids),
/// i.e. the input's boundary. Only cells for which `keep(cellId, ids)` is true are used.
struct BoundaryFaces
{
  std::vector<std::int64_t> FaceIds;
  std::vector<std::int64_t> FaceOffsets{ 0 };
  std::vector<char> FromPolyhedron;
  std::int64_t NumberOfFaces() const { return static_cast<std::int64_t>(FaceOffsets.size()) - 1; }
};

template <typename Keep>
void CollectBoundaryFaces(
  const CellSource& cells, const std::int64_t* map, Keep keep, BoundaryFaces& out)
{
  std::vector<std::int64_t> faceIds, faceOffsets{ 0 }, ids, polyIds, polyOffsets;
  std::vector<char> fromPoly;
  vtkNew<vtkIdList> scratch;
  for (vtkIdType c = 0; c < cells.GetNumberOfCells(); ++c)
  {
    if (!cells.IsVisible(c))
    {
      continue;
    }
    const int type = cells.GetCell(c, scratch, map, ids, &polyIds, &polyOffsets);
    if (!keep(c, ids))
    {
      continue;
    }
    const CellKindInfo info = ClassifyCell(type, static_cast<vtkIdType>(ids.size()));
    AppendCellFaces(info, ids, polyIds, polyOffsets, faceIds, faceOffsets, fromPoly);
  }
  const std::size_t nf = faceOffsets.size() - 1;
  // Key: the face's distinct ids, sorted; a collapsed quad (a,a,b,c) matches its neighbour's
  // triangle.
  std::vector<std::vector<std::int64_t>> keys(nf);
  for (std::size_t f = 0; f < nf; ++f)
  {
    auto& key = keys[f];
    key.assign(faceIds.begin() + faceOffsets[f], faceIds.begin() + faceOffsets[f + 1]);
    std::sort(key.begin(), key.end());
    key.erase(std::unique(key.begin(), key.end()), key.end());
  }
  std::vector<std::size_t> order(nf);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
    [&](std::size_t a, std::size_t b) { return keys[a] != keys[b] ? keys[a] < keys[b] : a < b; });
  for (std::size_t i = 0; i < nf;)
  {
    std::size_t j = i + 1;
    while (j < nf && keys[order[j]] == keys[order[i]])
    {
      ++j;
    }
    if (j - i == 1 && keys[order[i]].size() >= 3)
    {
      const std::size_t f = order[i];
      out.FaceIds.insert(
        out.FaceIds.end(), faceIds.begin() + faceOffsets[f], faceIds.begin() + faceOffsets[f + 1]);
      out.FaceOffsets.push_back(static_cast<std::int64_t>(out.FaceIds.size()));
      out.FromPolyhedron.push_back(fromPoly[f]);
    }
    i = j;
  }
}
}
}

#endif
