#include "vtkCrackFreeTetrahedralize.h"

#include "uvrCellSplit.h"
#include "uvrCoincidentFaces.h"
#include "uvrDataSetCells.h"
#include "uvrExactPredicates.h"
#include "uvrPolyhedronTetrahedralizer.h"
#include "uvrSMPScope.h"
#include "vtkTetMeshVerifier.h"

#include "vtkArrayListTemplate.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkStaticPointLocator.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <array>
#include <sstream>

vtkStandardNewMacro(vtkCrackFreeTetrahedralize);

namespace
{
using uvr::vtkinternal::CellKind;
using uvr::vtkinternal::CellKindInfo;
using uvr::vtkinternal::CellSource;

// Cells per block: blocks are the unit of work and of deterministic concatenation.
constexpr vtkIdType kBlockSize = 2048;
// Cell ids listed in a warning.
constexpr std::size_t kListedCells = 8;

struct Counters
{
  vtkIdType Inverted = 0, Mirrored = 0, Zero = 0, Fallback = 0, Failed = 0, Dropped = 0;
  void Add(const Counters& o)
  {
    Inverted += o.Inverted;
    Mirrored += o.Mirrored;
    Zero += o.Zero;
    Fallback += o.Fallback;
    Failed += o.Failed;
    Dropped += o.Dropped;
  }
};

struct Block
{
  std::vector<std::int64_t> Tets; // global ids; -1-k is Steiner[k] of this block
  std::vector<vtkIdType> CellOfTet;
  std::vector<uvr::SteinerPoint> Steiner;
  Counters Count;
  std::vector<vtkIdType> FailedCells;   // the first few
  std::vector<vtkIdType> FallbackCells; // the first few
};

struct Scratch
{
  vtkSmartPointer<vtkIdList> IdList = vtkSmartPointer<vtkIdList>::New();
  std::vector<std::int64_t> Ids, FaceIds, FaceOffsets, Triangles, SavedTets;
  std::vector<uvr::SteinerPoint> SavedSteiner;
};

void Note(std::vector<vtkIdType>& list, vtkIdType cellId)
{
  if (list.size() < kListedCells)
  {
    list.push_back(cellId);
  }
}

// The 6 tets of the cube around its diagonal 0-6, in uvr::CellSplitter's order for the cone from
// node 0 (faces z+, x+, y+), so the structured fast path equals the general path exactly.
constexpr int kKuhnTets[6][4] = { { 0, 4, 5, 6 }, { 0, 4, 6, 7 }, { 0, 1, 2, 6 }, { 0, 1, 6, 5 },
  { 0, 3, 7, 6 }, { 0, 3, 6, 2 } };

// Quadratic tet: 4 corner tets, then the octahedron of the 6 edge nodes cut along one of its three
// diagonals. Orders are made positive on the straight reference tet once.
struct QuadraticTetTables
{
  std::array<std::array<int, 4>, 4> Corners;
  std::array<std::array<int, 2>, 3> Diagonals;
  std::array<std::array<std::array<int, 4>, 4>, 3> Octahedron;

  QuadraticTetTables()
  {
    using uvr::vtkinternal::QuadraticTetMid;
    double ref[10][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
    for (int a = 0; a < 4; ++a)
    {
      for (int b = a + 1; b < 4; ++b)
      {
        for (int k = 0; k < 3; ++k)
        {
          ref[QuadraticTetMid(a, b)][k] = 0.5 * (ref[a][k] + ref[b][k]);
        }
      }
    }
    const auto positive = [&](std::array<int, 4> t)
    {
      if (uvr::Orient3D(ref[t[0]], ref[t[1]], ref[t[2]], ref[t[3]]) < 0)
      {
        std::swap(t[2], t[3]);
      }
      return t;
    };
    for (int v = 0; v < 4; ++v)
    {
      std::array<int, 4> t;
      for (int k = 0; k < 4; ++k)
      {
        t[k] = k == v ? v : QuadraticTetMid(v, k);
      }
      this->Corners[v] = positive(t);
    }
    // Opposite edge nodes, and the 4-cycle around each diagonal.
    const int diagonals[3][2] = { { 4, 9 }, { 5, 7 }, { 6, 8 } };
    const int rings[3][4] = { { 5, 6, 7, 8 }, { 4, 6, 9, 8 }, { 4, 5, 9, 7 } };
    for (int d = 0; d < 3; ++d)
    {
      this->Diagonals[d] = { diagonals[d][0], diagonals[d][1] };
      for (int r = 0; r < 4; ++r)
      {
        this->Octahedron[d][r] =
          positive({ diagonals[d][0], diagonals[d][1], rings[d][r], rings[d][(r + 1) % 4] });
      }
    }
  }
};

const QuadraticTetTables& QuadraticTables()
{
  static const QuadraticTetTables tables;
  return tables;
}

class SplitWorker
{
public:
  SplitWorker(const CellSource& cells, const double* points, const std::int64_t* map, bool tetgen,
    std::vector<Block>& blocks, vtkIdType numberOfCells)
    : Cells(cells)
    , Points(points)
    , Map(map)
    , TetGen(tetgen)
    , Blocks(blocks)
    , NumberOfCells(numberOfCells)
  {
  }

  void Initialize() {}

  void operator()(vtkIdType beginBlock, vtkIdType endBlock)
  {
    Scratch& scratch = this->Local.Local();
    for (vtkIdType b = beginBlock; b < endBlock; ++b)
    {
      Block& block = this->Blocks[b];
      block.Tets.reserve(4 * 6 * kBlockSize); // a hexahedral block's usual need: no regrowth
      block.CellOfTet.reserve(6 * kBlockSize);
      const vtkIdType end = std::min(this->NumberOfCells, (b + 1) * kBlockSize);
      for (vtkIdType c = b * kBlockSize; c < end; ++c)
      {
        this->SplitCell(c, block, scratch);
        block.CellOfTet.resize(block.Tets.size() / 4, c);
      }
    }
  }

  void Reduce() {}

private:
  const double* P(std::int64_t id) const { return this->Points + 3 * id; }

  void SplitCell(vtkIdType c, Block& block, Scratch& s)
  {
    if (!this->Cells.IsVisible(c))
    {
      return; // blanked: not part of the dataset
    }
    if (this->Cells.IsStructured())
    {
      if (!this->Cells.IsStructured3D())
      {
        ++block.Count.Dropped;
        return;
      }
      std::int64_t hex[8];
      this->Cells.StructuredHex(c, hex);
      // A cube touched by merging loses the lexicographic order the fast path relies on.
      const bool unmapped = !this->Map ||
        std::all_of(hex, hex + 8, [this](std::int64_t id) { return this->Map[id] == id; });
      if (unmapped && this->KuhnSplit(hex, block))
      {
        return;
      }
    }
    const int type = this->Cells.GetCell(c, s.IdList, this->Map, s.Ids, &s.FaceIds, &s.FaceOffsets);
    const CellKindInfo info =
      uvr::vtkinternal::ClassifyCell(type, static_cast<vtkIdType>(s.Ids.size()));
    switch (info.Kind)
    {
      case CellKind::LowerDimension:
        ++block.Count.Dropped;
        return;
      case CellKind::Unsupported:
        ++block.Count.Failed;
        Note(block.FailedCells, c);
        return;
      case CellKind::Linear:
        this->SplitLinear(c, info.LinearType, s.Ids.data(), block, s);
        return;
      case CellKind::QuadraticTetra:
        this->SplitQuadraticTet(c, s.Ids.data(), block, s);
        return;
      case CellKind::Polyhedron:
        this->SplitPolyhedron(c, block, s);
        return;
    }
  }

  // Structured fast path: the smallest id of a lexicographic grid cube is node 0, so the rule's
  // split is the cone from node 0; accepted when its 6 tets share one strict sign.
  bool KuhnSplit(const std::int64_t hex[8], Block& block) const
  {
    int signs[6];
    int positive = 0, negative = 0;
    for (int t = 0; t < 6; ++t)
    {
      const int* k = kKuhnTets[t];
      signs[t] = uvr::Orient3D(
        this->P(hex[k[0]]), this->P(hex[k[1]]), this->P(hex[k[2]]), this->P(hex[k[3]]));
      positive += signs[t] > 0;
      negative += signs[t] < 0;
    }
    if (positive != 6 && negative != 6)
    {
      return false;
    }
    for (const auto& k : kKuhnTets)
    {
      if (negative == 6)
      {
        block.Tets.insert(block.Tets.end(), { hex[k[0]], hex[k[2]], hex[k[1]], hex[k[3]] });
      }
      else
      {
        block.Tets.insert(block.Tets.end(), { hex[k[0]], hex[k[1]], hex[k[2]], hex[k[3]] });
      }
    }
    if (negative == 6)
    {
      block.Count.Inverted += 6;
      ++block.Count.Mirrored;
    }
    return true;
  }

  void Save(const Block& block, std::size_t tets, std::size_t steiner, Scratch& s) const
  {
    s.SavedTets.assign(block.Tets.begin() + tets, block.Tets.end());
    s.SavedSteiner.assign(block.Steiner.begin() + steiner, block.Steiner.end());
  }

  static void Truncate(Block& block, std::size_t tets, std::size_t steiner)
  {
    block.Tets.resize(tets);
    block.Steiner.resize(steiner);
  }

  static void Restore(Block& block, std::size_t tets, std::size_t steiner, Scratch& s)
  {
    Truncate(block, tets, steiner);
    block.Tets.insert(block.Tets.end(), s.SavedTets.begin(), s.SavedTets.end());
    block.Steiner.insert(block.Steiner.end(), s.SavedSteiner.begin(), s.SavedSteiner.end());
  }

  void SplitLinear(
    vtkIdType c, uvr::LinearCellType type, const std::int64_t* ids, Block& block, Scratch& s)
  {
    const std::size_t nt = block.Tets.size(), ns = block.Steiner.size();
    const uvr::CellSplitReport report =
      this->Splitter.Split(type, ids, this->Points, block.Tets, block.Steiner);
    if (!report.Ok)
    {
      ++block.Count.Failed;
      Note(block.FailedCells, c);
      return;
    }
    if (report.SelfIntersecting && this->TetGen)
    {
      this->Save(block, nt, ns, s);
      Truncate(block, nt, ns);
      ++block.Count.Fallback;
      Note(block.FallbackCells, c);
      const uvr::PolyhedronReport fallback =
        this->TetGenSplitter.TetrahedralizeCell(type, ids, this->Points, block.Tets, block.Steiner);
      if (fallback.Ok)
      {
        block.Count.Inverted += fallback.InvertedFixed;
        return;
      }
      Restore(block, nt, ns, s);
    }
    block.Count.Inverted += report.InvertedFixed;
    block.Count.Zero += report.ZeroVolumeDropped;
    block.Count.Mirrored += report.Mirrored ? 1 : 0;
    if (report.SelfIntersecting)
    {
      ++block.Count.Failed;
      Note(block.FailedCells, c);
    }
  }

  void SplitQuadraticTet(vtkIdType c, const std::int64_t* ids, Block& block, Scratch& s)
  {
    const QuadraticTetTables& q = QuadraticTables();
    // The rule: diagonals in the order of their smallest global id (then their other id).
    std::array<int, 3> order = { 0, 1, 2 };
    const auto key = [&](int d)
    {
      const std::int64_t a = ids[q.Diagonals[d][0]], b = ids[q.Diagonals[d][1]];
      return std::make_pair(std::min(a, b), std::max(a, b));
    };
    std::sort(order.begin(), order.end(), [&](int x, int y) { return key(x) < key(y); });

    const auto sign = [&](const std::array<int, 4>& t)
    {
      return uvr::Orient3D(
        this->P(ids[t[0]]), this->P(ids[t[1]]), this->P(ids[t[2]]), this->P(ids[t[3]]));
    };
    int cornerSigns[4];
    for (int v = 0; v < 4; ++v)
    {
      cornerSigns[v] = sign(q.Corners[v]);
    }
    int best = -1, bestBad = 1 << 30, bestMajority = 1;
    int signs[3][8];
    for (int d : order)
    {
      int positive = 0, negative = 0, zero = 0;
      for (int t = 0; t < 8; ++t)
      {
        signs[d][t] = t < 4 ? cornerSigns[t] : sign(q.Octahedron[d][t - 4]);
        positive += signs[d][t] > 0;
        negative += signs[d][t] < 0;
        zero += signs[d][t] == 0;
      }
      const int bad = std::min(positive, negative) + zero;
      if (bad < bestBad)
      {
        best = d;
        bestBad = bad;
        bestMajority = negative > positive ? -1 : 1;
      }
      if (bad == 0)
      {
        break;
      }
    }

    if (bestBad > 0 && this->TetGen)
    {
      // Curved enough to fold: TetGen on the 16 boundary triangles (no new boundary points).
      ++block.Count.Fallback;
      Note(block.FallbackCells, c);
      s.FaceIds.clear();
      s.FaceOffsets.assign(1, 0);
      for (const auto& t : uvr::vtkinternal::QuadraticTetTriangles())
      {
        s.FaceIds.insert(s.FaceIds.end(), { ids[t[0]], ids[t[1]], ids[t[2]] });
        s.FaceOffsets.push_back(static_cast<std::int64_t>(s.FaceIds.size()));
      }
      const uvr::PolyhedronReport fallback = this->TetGenSplitter.Tetrahedralize(
        s.FaceIds.data(), s.FaceOffsets.data(), 16, this->Points, block.Tets, block.Steiner);
      if (fallback.Ok)
      {
        block.Count.Inverted += fallback.InvertedFixed;
        return;
      }
    }
    if (bestBad > 0)
    {
      ++block.Count.Failed;
      Note(block.FailedCells, c);
    }
    if (bestMajority < 0 && bestBad == 0)
    {
      ++block.Count.Mirrored;
    }
    for (int t = 0; t < 8; ++t)
    {
      const auto& local = t < 4 ? q.Corners[t] : q.Octahedron[best][t - 4];
      const int sg = signs[best][t];
      if (sg == 0)
      {
        ++block.Count.Zero;
        continue;
      }
      if (sg < 0)
      {
        block.Tets.insert(
          block.Tets.end(), { ids[local[0]], ids[local[2]], ids[local[1]], ids[local[3]] });
        ++block.Count.Inverted;
      }
      else
      {
        block.Tets.insert(
          block.Tets.end(), { ids[local[0]], ids[local[1]], ids[local[2]], ids[local[3]] });
      }
    }
  }

  void SplitPolyhedron(vtkIdType c, Block& block, Scratch& s)
  {
    const std::int64_t numberOfFaces = static_cast<std::int64_t>(s.FaceOffsets.size()) - 1;
    if (numberOfFaces < 4)
    {
      ++block.Count.Failed;
      Note(block.FailedCells, c);
      return;
    }
    s.Triangles.clear();
    for (std::int64_t f = 0; f < numberOfFaces; ++f)
    {
      uvr::vtkinternal::TriangulateFaceByRule(s.FaceIds.data() + s.FaceOffsets[f],
        static_cast<int>(s.FaceOffsets[f + 1] - s.FaceOffsets[f]), true, this->Points, s.Triangles);
    }
    std::vector<std::int64_t> nodes(s.Triangles);
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    const int numberOfTriangles = static_cast<int>(s.Triangles.size() / 3);

    // Small polyhedra: the table's cone split on the same face triangles, when it is valid.
    if (nodes.size() >= 4 && nodes.size() <= 12 && numberOfTriangles <= 24)
    {
      std::array<int, 72> local{};
      bool distinct = true;
      for (int t = 0; t < numberOfTriangles; ++t)
      {
        for (int k = 0; k < 3; ++k)
        {
          local[3 * t + k] = static_cast<int>(
            std::lower_bound(nodes.begin(), nodes.end(), s.Triangles[3 * t + k]) - nodes.begin());
        }
        distinct = distinct && local[3 * t] != local[3 * t + 1] &&
          local[3 * t + 1] != local[3 * t + 2] && local[3 * t] != local[3 * t + 2];
      }
      const std::size_t nt = block.Tets.size(), ns = block.Steiner.size();
      if (distinct)
      {
        const uvr::CellSplitReport report =
          this->Splitter.SplitTriangulatedCell(nodes.data(), static_cast<int>(nodes.size()),
            local.data(), numberOfTriangles, this->Points, block.Tets, block.Steiner);
        if (report.Ok && !report.SelfIntersecting)
        {
          block.Count.Inverted += report.InvertedFixed;
          block.Count.Zero += report.ZeroVolumeDropped;
          block.Count.Mirrored += report.Mirrored ? 1 : 0;
          return;
        }
        Truncate(block, nt, ns);
      }
    }

    if (this->TetGen)
    {
      ++block.Count.Fallback;
      Note(block.FallbackCells, c);
      const uvr::PolyhedronReport report = this->TetGenSplitter.Tetrahedralize(s.FaceIds.data(),
        s.FaceOffsets.data(), numberOfFaces, this->Points, block.Tets, block.Steiner);
      if (report.Ok)
      {
        block.Count.Inverted += report.InvertedFixed;
        return;
      }
    }

    // Last resort: every face triangle coned to the centroid, reoriented one by one.
    ++block.Count.Failed;
    Note(block.FailedCells, c);
    uvr::SteinerPoint centre;
    for (std::int64_t id : nodes)
    {
      for (int k = 0; k < 3; ++k)
      {
        centre.Position[k] += this->P(id)[k] / static_cast<double>(nodes.size());
      }
    }
    centre.PointIds = nodes;
    centre.Weights.assign(nodes.size(), 1.0 / static_cast<double>(nodes.size()));
    const std::int64_t steinerId = -1 - static_cast<std::int64_t>(block.Steiner.size());
    bool used = false;
    for (int t = 0; t < numberOfTriangles; ++t)
    {
      const std::int64_t* v = &s.Triangles[3 * t];
      const int sg = uvr::Orient3D(centre.Position, this->P(v[0]), this->P(v[1]), this->P(v[2]));
      if (sg == 0)
      {
        ++block.Count.Zero;
        continue;
      }
      used = true;
      if (sg < 0)
      {
        block.Tets.insert(block.Tets.end(), { steinerId, v[0], v[2], v[1] });
        ++block.Count.Inverted;
      }
      else
      {
        block.Tets.insert(block.Tets.end(), { steinerId, v[0], v[1], v[2] });
      }
    }
    if (used)
    {
      block.Steiner.push_back(std::move(centre));
    }
  }

  const CellSource& Cells;
  const double* Points;
  const std::int64_t* Map;
  bool TetGen;
  std::vector<Block>& Blocks;
  vtkIdType NumberOfCells;
  uvr::CellSplitter Splitter;
  uvr::PolyhedronTetrahedralizer TetGenSplitter;
  vtkSMPThreadLocal<Scratch> Local;
};

std::string ListCells(const std::vector<vtkIdType>& ids, vtkIdType total)
{
  std::ostringstream os;
  for (std::size_t i = 0; i < ids.size(); ++i)
  {
    os << (i ? ", " : "") << ids[i];
  }
  if (total > static_cast<vtkIdType>(ids.size()))
  {
    os << ", ...";
  }
  return os.str();
}

// Boundary faces (polygons used once by id) of the cells touching a duplicated point, whose
// coordinates equal those of another boundary face: the two sides of an unmerged seam.
vtkIdType CountCoincidentBoundaryFaces(const CellSource& cells,
  const std::vector<std::int64_t>& duplicateMap, const std::vector<std::int64_t>& collapse)
{
  std::vector<char> duplicated(duplicateMap.size(), 0);
  for (std::size_t i = 0; i < duplicateMap.size(); ++i)
  {
    if (duplicateMap[i] != static_cast<std::int64_t>(i))
    {
      duplicated[i] = 1;
      duplicated[duplicateMap[i]] = 1;
    }
  }
  // Only a face holding a duplicated point can lie on a face with other ids, and any face sharing
  // its ids holds that point too, so the restricted boundary is exact for those faces.
  uvr::vtkinternal::BoundaryFaces boundary;
  uvr::vtkinternal::CollectBoundaryFaces(
    cells, collapse.empty() ? nullptr : collapse.data(),
    [&](vtkIdType, const std::vector<std::int64_t>& ids)
    {
      return std::any_of(
        ids.begin(), ids.end(), [&](std::int64_t id) { return duplicated[id] != 0; });
    },
    boundary);
  return uvr::CountCoincidentFaces(boundary.FaceIds.data(), boundary.FaceOffsets.data(),
    boundary.NumberOfFaces(), duplicateMap.data(), true);
}
}

vtkCrackFreeTetrahedralize::vtkCrackFreeTetrahedralize() = default;

int vtkCrackFreeTetrahedralize::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

std::string vtkCrackFreeTetrahedralize::GetReport()
{
  std::ostringstream os;
  os << this->NumberOfInputCells << " cells -> " << this->NumberOfOutputTets
     << " tets; inverted fixed " << this->NumberOfInvertedTetsFixed << ", mirrored cells "
     << this->NumberOfMirroredCells << ", zero-volume dropped "
     << this->NumberOfZeroVolumeTetsDropped << ", Steiner points " << this->NumberOfSteinerPoints
     << ", fallback cells " << this->NumberOfFallbackCells << ", failed cells "
     << this->NumberOfFailedCells << ", dropped lower-dimensional cells "
     << this->NumberOfDroppedCells << ", merged points " << this->NumberOfMergedPoints
     << ", duplicate points " << this->NumberOfDuplicatePoints << ", collapsed points "
     << this->NumberOfCollapsedPoints << ", coincident boundary faces "
     << this->NumberOfCoincidentBoundaryFaces;
  return os.str();
}

std::string vtkCrackFreeTetrahedralize::Verify(vtkUnstructuredGrid* tets, vtkDataSet* original)
{
  vtkNew<vtkTetMeshVerifier> verifier;
  verifier->Verify(tets, original);
  return verifier->GetSummary();
}

int vtkCrackFreeTetrahedralize::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // Every core by default (uvrSMPScope.h), the host's SMP configuration restored after.
  int result = 0;
  uvr::RunOnAllCores([&] { result = this->Split(inputVector, outputVector); });
  return result;
}

int vtkCrackFreeTetrahedralize::Split(
  vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  this->NumberOfInputCells = this->NumberOfOutputTets = this->NumberOfInvertedTetsFixed = 0;
  this->NumberOfMirroredCells = this->NumberOfZeroVolumeTetsDropped = this->NumberOfSteinerPoints =
    0;
  this->NumberOfFallbackCells = this->NumberOfFailedCells = this->NumberOfDroppedCells = 0;
  this->NumberOfMergedPoints = this->NumberOfDuplicatePoints =
    this->NumberOfCoincidentBoundaryFaces = 0;
  this->NumberOfCollapsedPoints = 0;
  if (!input || !output)
  {
    vtkErrorMacro("No input dataset or no output grid.");
    return 0;
  }
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  const vtkIdType numberOfCells = input->GetNumberOfCells();
  this->NumberOfInputCells = numberOfCells;
  if (numberOfPoints == 0 || numberOfCells == 0)
  {
    return 1;
  }

  std::vector<double> coordinateStorage;
  const double* points = uvr::vtkinternal::CoordinatesAsDoubles(input, coordinateStorage);
  if (!points)
  {
    vtkErrorMacro("The input has cells but no points.");
    return 0;
  }

  const CellSource cells(input);
  // Exactly coincident points: merged (MergePoints), or identified only inside collapsed cells.
  // The exact map is not needed when a tolerance merges the points.
  std::vector<std::int64_t> coincidence, map;
  const bool mergeWithTolerance = this->MergePoints && this->MergeTolerance > 0.0;
  const vtkIdType duplicates = mergeWithTolerance
    ? 0
    : uvr::vtkinternal::ExactCoincidenceMap(points, numberOfPoints, coincidence);
  if (this->MergePoints)
  {
    if (mergeWithTolerance)
    {
      vtkNew<vtkStaticPointLocator> locator;
      locator->SetDataSet(input);
      locator->BuildLocator();
      std::vector<vtkIdType> merge(static_cast<std::size_t>(numberOfPoints));
      locator->MergePoints(this->MergeTolerance, merge.data());
      map.assign(merge.begin(), merge.end());
      for (vtkIdType i = 0; i < numberOfPoints; ++i)
      {
        this->NumberOfMergedPoints += map[i] != i;
      }
    }
    else
    {
      this->NumberOfMergedPoints = duplicates;
      map.swap(coincidence);
    }
  }
  else
  {
    this->NumberOfDuplicatePoints = duplicates;
    this->NumberOfCollapsedPoints = uvr::vtkinternal::CollapseMap(cells, coincidence, map);
    if (this->ReportCoincidentFaces && duplicates > 0)
    {
      this->NumberOfCoincidentBoundaryFaces = CountCoincidentBoundaryFaces(cells, coincidence, map);
    }
  }
  this->UpdateProgress(0.05);

  const vtkIdType numberOfBlocks = (numberOfCells + kBlockSize - 1) / kBlockSize;
  std::vector<Block> blocks(static_cast<std::size_t>(numberOfBlocks));
  SplitWorker worker(cells, points, map.empty() ? nullptr : map.data(), this->UseTetGenFallback,
    blocks, numberOfCells);
  // A few serial rounds of threaded blocks: progress and abort are handled between rounds, from
  // this thread only.
  const vtkIdType rounds = std::min<vtkIdType>(numberOfBlocks, 20);
  for (vtkIdType r = 0; r < rounds; ++r)
  {
    const vtkIdType begin = numberOfBlocks * r / rounds, end = numberOfBlocks * (r + 1) / rounds;
    vtkSMPTools::For(begin, end, 1, worker);
    this->UpdateProgress(0.05 + 0.75 * (r + 1) / rounds);
    if (this->CheckAbort())
    {
      return 1;
    }
  }

  // Block offsets, in block order: the output does not depend on the threads.
  std::vector<vtkIdType> tetOffset(blocks.size() + 1, 0), steinerOffset(blocks.size() + 1, 0);
  Counters total;
  std::vector<vtkIdType> failed, fallback;
  for (std::size_t b = 0; b < blocks.size(); ++b)
  {
    tetOffset[b + 1] = tetOffset[b] + static_cast<vtkIdType>(blocks[b].Tets.size() / 4);
    steinerOffset[b + 1] = steinerOffset[b] + static_cast<vtkIdType>(blocks[b].Steiner.size());
    total.Add(blocks[b].Count);
    for (vtkIdType id : blocks[b].FailedCells)
    {
      Note(failed, id);
    }
    for (vtkIdType id : blocks[b].FallbackCells)
    {
      Note(fallback, id);
    }
  }
  const vtkIdType numberOfTets = tetOffset.back();
  const vtkIdType numberOfSteiner = steinerOffset.back();
  this->NumberOfOutputTets = numberOfTets;
  this->NumberOfInvertedTetsFixed = total.Inverted;
  this->NumberOfMirroredCells = total.Mirrored;
  this->NumberOfZeroVolumeTetsDropped = total.Zero;
  this->NumberOfSteinerPoints = numberOfSteiner;
  this->NumberOfFallbackCells = total.Fallback;
  this->NumberOfFailedCells = total.Failed;
  this->NumberOfDroppedCells = total.Dropped;

  // Points: the input's (shared when possible), then the Steiner points in double precision.
  vtkPointSet* pointSet = vtkPointSet::SafeDownCast(input);
  if (numberOfSteiner == 0 && pointSet && pointSet->GetPoints())
  {
    output->SetPoints(pointSet->GetPoints());
  }
  else
  {
    vtkNew<vtkPoints> outPoints;
    outPoints->SetDataTypeToDouble();
    outPoints->SetNumberOfPoints(numberOfPoints + numberOfSteiner);
    double* out = vtkDoubleArray::FastDownCast(outPoints->GetData())->GetPointer(0);
    std::copy(points, points + 3 * numberOfPoints, out);
    for (std::size_t b = 0; b < blocks.size(); ++b)
    {
      for (std::size_t k = 0; k < blocks[b].Steiner.size(); ++k)
      {
        const double* x = blocks[b].Steiner[k].Position;
        std::copy(
          x, x + 3, out + 3 * (numberOfPoints + steinerOffset[b] + static_cast<vtkIdType>(k)));
      }
    }
    output->SetPoints(outPoints);
  }

  vtkNew<vtkIdTypeArray> connectivity, offsets, originalIds;
  connectivity->SetNumberOfValues(4 * numberOfTets);
  offsets->SetNumberOfValues(numberOfTets + 1);
  originalIds->SetName("vtkOriginalCellIds");
  originalIds->SetNumberOfValues(numberOfTets);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(numberOfTets);
  vtkIdType* conn = connectivity->GetPointer(0);
  vtkIdType* offs = offsets->GetPointer(0);
  vtkIdType* orig = originalIds->GetPointer(0);
  unsigned char* typ = types->GetPointer(0);
  vtkSMPTools::For(0, static_cast<vtkIdType>(blocks.size()),
    [&](vtkIdType begin, vtkIdType end)
    {
      for (vtkIdType b = begin; b < end; ++b)
      {
        const Block& block = blocks[b];
        const vtkIdType first = tetOffset[b];
        const vtkIdType steinerBase = numberOfPoints + steinerOffset[b];
        for (std::size_t i = 0; i < block.Tets.size(); ++i)
        {
          const std::int64_t id = block.Tets[i];
          conn[4 * first + static_cast<vtkIdType>(i)] = id >= 0 ? id : steinerBase + (-1 - id);
        }
        const vtkIdType n = static_cast<vtkIdType>(block.CellOfTet.size());
        for (vtkIdType t = 0; t < n; ++t)
        {
          offs[first + t] = 4 * (first + t);
          orig[first + t] = block.CellOfTet[t];
          typ[first + t] = VTK_TETRA;
        }
      }
    });
  offs[numberOfTets] = 4 * numberOfTets;
  vtkNew<vtkCellArray> cellArray;
  cellArray->SetData(offsets, connectivity);
  output->SetCells(types, cellArray);
  this->UpdateProgress(0.9);

  // Cell data: every tet takes its cell's values.
  vtkCellData* inCD = input->GetCellData();
  vtkCellData* outCD = output->GetCellData();
  outCD->CopyAllocate(inCD, numberOfTets);
  {
    ArrayList cellArrays;
    cellArrays.AddArrays(numberOfTets, inCD, outCD, 0.0, false);
    vtkSMPTools::For(0, numberOfTets,
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType t = begin; t < end; ++t)
        {
          cellArrays.Copy(orig[t], t);
        }
      });
  }
  outCD->AddArray(originalIds);

  // Point data: passed; Steiner points interpolated with their weights.
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  if (numberOfSteiner == 0)
  {
    outPD->PassData(inPD);
  }
  else
  {
    outPD->CopyAllocate(inPD, numberOfPoints + numberOfSteiner);
    ArrayList pointArrays;
    pointArrays.AddArrays(numberOfPoints + numberOfSteiner, inPD, outPD, 0.0, false);
    vtkSMPTools::For(0, numberOfPoints,
      [&](vtkIdType begin, vtkIdType end)
      {
        for (vtkIdType i = begin; i < end; ++i)
        {
          pointArrays.Copy(i, i);
        }
      });
    std::vector<vtkIdType> ids;
    for (std::size_t b = 0; b < blocks.size(); ++b)
    {
      for (std::size_t k = 0; k < blocks[b].Steiner.size(); ++k)
      {
        const uvr::SteinerPoint& sp = blocks[b].Steiner[k];
        ids.assign(sp.PointIds.begin(), sp.PointIds.end());
        pointArrays.Interpolate(static_cast<int>(ids.size()), ids.data(), sp.Weights.data(),
          numberOfPoints + steinerOffset[b] + static_cast<vtkIdType>(k));
      }
    }
  }
  this->UpdateProgress(1.0);

  if (this->NumberOfFailedCells > 0)
  {
    vtkWarningMacro(
      << this->NumberOfFailedCells
      << " cell(s) have no valid split into tetrahedra (self-intersecting or unsupported; cells "
      << ListCells(failed, this->NumberOfFailedCells)
      << "); their least overlapping split was kept.");
  }
  if (this->NumberOfCoincidentBoundaryFaces > 0)
  {
    vtkWarningMacro(<< this->NumberOfCoincidentBoundaryFaces
                    << " boundary faces lie on other boundary faces through "
                    << this->NumberOfDuplicatePoints
                    << " duplicated points: an unmerged seam, a crack for whatever matches faces "
                       "by point id (VTK's own "
                       "mappers, most filters; UVR's renderers join it by coordinates). Turn "
                       "MergePoints on to close it.");
  }
  vtkDebugMacro(<< this->GetReport() << "; fallback cells "
                << ListCells(fallback, this->NumberOfFallbackCells));
  return 1;
}

void vtkCrackFreeTetrahedralize::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MergePoints: " << (this->MergePoints ? "On" : "Off") << "\n";
  os << indent << "MergeTolerance: " << this->MergeTolerance << "\n";
  os << indent << "ReportCoincidentFaces: " << (this->ReportCoincidentFaces ? "On" : "Off") << "\n";
  os << indent << "UseTetGenFallback: " << (this->UseTetGenFallback ? "On" : "Off") << "\n";
  os << indent << "NumberOfInputCells: " << this->NumberOfInputCells << "\n";
  os << indent << "NumberOfOutputTets: " << this->NumberOfOutputTets << "\n";
  os << indent << "NumberOfInvertedTetsFixed: " << this->NumberOfInvertedTetsFixed << "\n";
  os << indent << "NumberOfMirroredCells: " << this->NumberOfMirroredCells << "\n";
  os << indent << "NumberOfZeroVolumeTetsDropped: " << this->NumberOfZeroVolumeTetsDropped << "\n";
  os << indent << "NumberOfSteinerPoints: " << this->NumberOfSteinerPoints << "\n";
  os << indent << "NumberOfFallbackCells: " << this->NumberOfFallbackCells << "\n";
  os << indent << "NumberOfFailedCells: " << this->NumberOfFailedCells << "\n";
  os << indent << "NumberOfDroppedCells: " << this->NumberOfDroppedCells << "\n";
  os << indent << "NumberOfMergedPoints: " << this->NumberOfMergedPoints << "\n";
  os << indent << "NumberOfDuplicatePoints: " << this->NumberOfDuplicatePoints << "\n";
  os << indent << "NumberOfCollapsedPoints: " << this->NumberOfCollapsedPoints << "\n";
  os << indent << "NumberOfCoincidentBoundaryFaces: " << this->NumberOfCoincidentBoundaryFaces
     << "\n";
}
