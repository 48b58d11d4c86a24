#include "vtkMPVOVisibilitySort.h"

#include "uvrFaceAdjacency.h"
#include "uvrMPVOSort.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDataSet.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <vector>

vtkStandardNewMacro(vtkMPVOVisibilitySort);

namespace
{
// The first cell that is not a tetrahedron, if any.
struct BadCell
{
  vtkIdType Id = -1;
  int Type = VTK_EMPTY_CELL;
};

// Copies the points (as doubles) and the 4 point ids of every tet; the kernel reads plain arrays.
bool ExtractTets(vtkDataSet* data, std::vector<double>& points, std::vector<std::int64_t>& tets, BadCell& bad)
{
  const vtkIdType ncells = data->GetNumberOfCells();
  tets.resize(4 * static_cast<std::size_t>(ncells));
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (grid && grid->GetCells())
  {
    // Fast path: walk the connectivity directly instead of a virtual call per cell.
    auto iterator = vtk::TakeSmartPointer(grid->GetCells()->NewIterator());
    vtkIdType c = 0;
    for (iterator->GoToFirstCell(); !iterator->IsDoneWithTraversal(); iterator->GoToNextCell(), ++c)
    {
      vtkIdType npts;
      const vtkIdType* ids;
      iterator->GetCurrentCell(npts, ids);
      if (grid->GetCellType(c) != VTK_TETRA || npts != 4)
      {
        bad.Id = c;
        bad.Type = grid->GetCellType(c);
        return false;
      }
      std::copy(ids, ids + 4, tets.begin() + 4 * c);
    }
  }
  else
  {
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < ncells; ++c)
    {
      data->GetCellPoints(c, ids);
      if (data->GetCellType(c) != VTK_TETRA || ids->GetNumberOfIds() != 4)
      {
        bad.Id = c;
        bad.Type = data->GetCellType(c);
        return false;
      }
      for (int k = 0; k < 4; ++k)
      {
        tets[4 * c + k] = ids->GetId(k);
      }
    }
  }
  const vtkIdType npoints = data->GetNumberOfPoints();
  points.resize(3 * static_cast<std::size_t>(npoints));
  for (vtkIdType p = 0; p < npoints; ++p)
  {
    data->GetPoint(p, points.data() + 3 * p);
  }
  return true;
}

const char* CellTypeName(int type)
{
  const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
  return name ? name : "unknown";
}

// The face tests of one frame over face ranges, counting the faces seen edge-on.
struct FaceTests
{
  const uvr::FaceAdjacency* Adjacency;
  const double* ViewPoint;
  bool Parallel;
  std::uint8_t* FaceOrder;
  vtkSMPThreadLocal<vtkIdType> EdgeOn;

  void Initialize() { this->EdgeOn.Local() = 0; }
  void operator()(vtkIdType begin, vtkIdType end)
  {
    uvr::MPVOSort::ComputeFaceOrder(*this->Adjacency, this->ViewPoint, this->Parallel, begin, end, this->FaceOrder);
    vtkIdType& edgeOn = this->EdgeOn.Local();
    for (vtkIdType i = begin; i < end; ++i)
    {
      edgeOn += this->FaceOrder[i] == uvr::MPVOSort::NoOrder;
    }
  }
  void Reduce() {}
};
}

struct vtkMPVOVisibilitySort::Internals
{
  // The mesh the adjacency was built from: identity and modification time.
  vtkDataSet* Mesh = nullptr;
  vtkMTimeType MeshTime = 0;
  std::vector<double> Points;
  std::vector<std::int64_t> Tets;
  uvr::FaceAdjacency Adjacency;

  uvr::MPVOSort Sort;
  std::vector<std::uint8_t> FaceOrders;
  std::vector<std::int64_t> Order; // back to front, whatever the Direction
  bool OrderValid = false;
  double ViewPoint[3] = { 0.0, 0.0, 0.0 };
  bool Parallel = false;

  // Traversal state: the next position in Order, and the direction fixed at InitTraversal.
  std::size_t Next = 0;
  bool Reversed = false;
  vtkNew<vtkIdTypeArray> Batch;

  uvr::TetMeshView View() const
  {
    return uvr::TetMeshView{ this->Points.data(), static_cast<std::int64_t>(this->Points.size() / 3),
      this->Tets.data(), static_cast<std::int64_t>(this->Tets.size() / 4) };
  }
};

vtkMPVOVisibilitySort::vtkMPVOVisibilitySort()
  : Internal(new Internals)
{
}

vtkMPVOVisibilitySort::~vtkMPVOVisibilitySort() = default;

const char* vtkMPVOVisibilitySort::GetSortModeAsString()
{
  switch (this->SortMode)
  {
    case MPVO:
      return "MPVO";
    case MPVONC:
      return "MPVONC";
    default:
      return "MPVONC_DEFER_BOUNDARY";
  }
}

bool vtkMPVOVisibilitySort::UpdateMesh()
{
  Internals& in = *this->Internal;
  vtkDataSet* data = this->Input;
  // The MTime is global and increasing, so a new object at a freed address has a newer time.
  vtkMTimeType time = data->GetMTime();
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data))
  {
    if (grid->GetPoints())
    {
      time = std::max(time, grid->GetPoints()->GetMTime());
    }
    if (grid->GetCells())
    {
      time = std::max(time, grid->GetCells()->GetMTime());
    }
  }
  this->AdjacencyBuildTime = 0.0;
  if (in.Mesh == data && in.MeshTime == time)
  {
    return true;
  }
  in.Mesh = nullptr;
  in.OrderValid = false;
  BadCell bad;
  if (!ExtractTets(data, in.Points, in.Tets, bad))
  {
    vtkErrorMacro("Cell " << bad.Id << " is a " << CellTypeName(bad.Type) << " (type " << bad.Type
                          << "), not a tetrahedron: split the mesh into tetrahedra first "
                             "(vtkDataSetTriangleFilter). No cells are returned.");
    return false;
  }
  const double start = vtkTimerLog::GetUniversalTime();
  try
  {
    in.Adjacency.Build(in.View());
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Cannot build the face adjacency: " << e.what());
    return false;
  }
  this->AdjacencyBuildTime = vtkTimerLog::GetUniversalTime() - start;

  const uvr::FaceAdjacency& adj = in.Adjacency;
  this->NumberOfNonManifoldFaces = adj.GetNumberOfNonManifoldFaces();
  this->NumberOfDuplicateBoundaryFaces = adj.GetNumberOfDuplicateBoundaryFaces();
  this->AdjacencyMemorySize = static_cast<vtkIdType>(adj.Neighbors().size() * sizeof(std::int64_t) +
    adj.Neighbors32().size() * sizeof(std::int32_t) +
    adj.TetFaceToInteriorFace().size() * sizeof(std::int32_t) +
    adj.InteriorFaceCells().size() * sizeof(std::int64_t) +
    adj.InteriorFacePlanes().size() * sizeof(uvr::FacePlane) +
    adj.InteriorFaceErrorExponents().size() + adj.TetStatuses().size());
  // Warned here, so once per mesh rather than once per frame.
  if (this->NumberOfNonManifoldFaces > 0)
  {
    vtkWarningMacro(<< this->NumberOfNonManifoldFaces
                    << " faces are used by more than two tets (non-manifold); they are treated as "
                       "boundary, and the order may be wrong near them.");
  }
  if (this->NumberOfDuplicateBoundaryFaces > 0)
  {
    vtkWarningMacro(<< this->NumberOfDuplicateBoundaryFaces
                    << " boundary faces coincide with another boundary face (duplicate, unmerged "
                       "points): no order relation crosses them. Merge the points "
                       "(vtkStaticCleanUnstructuredGrid).");
  }
  if (adj.GetNumberOfDegenerateTets() > 0)
  {
    vtkDebugMacro(<< adj.GetNumberOfDegenerateTets() << " degenerate tets: ordered by depth only.");
  }
  in.Mesh = data;
  in.MeshTime = time;
  return true;
}

bool vtkMPVOVisibilitySort::ComputeViewPoint(double viewPoint[3], bool& parallel)
{
  if (!this->Camera)
  {
    vtkErrorMacro("No camera: call SetCamera before InitTraversal.");
    return false;
  }
  // The model matrix is read here, not through the superclass's cached inverse, so a matrix
  // edited in place is still honoured.
  const double* model = *this->ModelTransform->Element;
  if (vtkMatrix4x4::Determinant(model) == 0.0)
  {
    vtkErrorMacro("The model transform is singular.");
    return false;
  }
  double inverse[16];
  vtkMatrix4x4::Invert(model, inverse);
  parallel = this->Camera->GetParallelProjection() != 0;
  if (parallel)
  {
    // A direction: the linear part only.
    const double* d = this->Camera->GetDirectionOfProjection();
    for (int i = 0; i < 3; ++i)
    {
      viewPoint[i] = inverse[4 * i] * d[0] + inverse[4 * i + 1] * d[1] + inverse[4 * i + 2] * d[2];
    }
    return true;
  }
  double eye[4] = { 0.0, 0.0, 0.0, 1.0 };
  this->Camera->GetPosition(eye);
  double m[4];
  vtkMatrix4x4::MultiplyPoint(inverse, eye, m);
  if (m[3] == 0.0)
  {
    vtkErrorMacro("The model transform sends the eye to infinity.");
    return false;
  }
  for (int i = 0; i < 3; ++i)
  {
    viewPoint[i] = m[i] / m[3];
  }
  return true;
}

void vtkMPVOVisibilitySort::InitTraversal()
{
  Internals& in = *this->Internal;
  in.Order.clear();
  in.OrderValid = false;
  in.Next = 0;
  in.Reversed = this->Direction == FRONT_TO_BACK;
  this->NumberOfCycleBreaks = 0;
  this->NumberOfEdgeOnFaces = 0;
  this->SortSeconds = 0.0;
  if (!this->Input)
  {
    vtkErrorMacro("No input: call SetInput before InitTraversal.");
    return;
  }
  if (!this->UpdateMesh())
  {
    return;
  }
  const double start = vtkTimerLog::GetUniversalTime();
  if (!this->ComputeViewPoint(in.ViewPoint, in.Parallel))
  {
    return;
  }
  const uvr::TetMeshView view = in.View();
  const vtkIdType nfaces = in.Adjacency.GetNumberOfInteriorFaces();
  in.FaceOrders.resize(nfaces);
  FaceTests tests{ &in.Adjacency, in.ViewPoint, in.Parallel, in.FaceOrders.data(), {} };
  // Large grains: a face test is a few flops, so small meshes stay on one thread.
  vtkSMPTools::For(0, nfaces, 1 << 16, tests);
  for (vtkIdType edgeOn : tests.EdgeOn)
  {
    this->NumberOfEdgeOnFaces += edgeOn;
  }
  switch (this->SortMode)
  {
    case MPVO:
      in.Sort.SetMode(uvr::MPVOSort::MPVO);
      break;
    case MPVONC:
      in.Sort.SetMode(uvr::MPVOSort::MPVONC);
      break;
    default:
      in.Sort.SetMode(uvr::MPVOSort::MPVONCDeferBoundary);
  }
  try
  {
    in.Sort.OrderCells(view, in.Adjacency, in.FaceOrders.data(), in.ViewPoint, in.Parallel, in.Order);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("The sort failed: " << e.what());
    in.Order.clear();
    return;
  }
  in.OrderValid = true;
  this->NumberOfCycleBreaks = in.Sort.GetNumberOfCycleBreaks();
  this->SortSeconds = vtkTimerLog::GetUniversalTime() - start;
  this->LastSortTime.Modified();
}

vtkIdTypeArray* vtkMPVOVisibilitySort::GetNextCells()
{
  Internals& in = *this->Internal;
  const std::size_t total = in.Order.size();
  if (in.Next >= total)
  {
    return nullptr;
  }
  const std::size_t count =
    std::min(total - in.Next, static_cast<std::size_t>(std::max(this->MaxCellsReturned, 1)));
  in.Batch->SetNumberOfTuples(static_cast<vtkIdType>(count));
  vtkIdType* out = in.Batch->GetPointer(0);
  if (in.Reversed)
  {
    const std::int64_t* from = in.Order.data() + (total - in.Next);
    for (std::size_t i = 0; i < count; ++i)
    {
      out[i] = *--from;
    }
  }
  else
  {
    const std::int64_t* from = in.Order.data() + in.Next;
    for (std::size_t i = 0; i < count; ++i)
    {
      out[i] = from[i];
    }
  }
  in.Next += count;
  return in.Batch;
}

vtkIdType vtkMPVOVisibilitySort::CountOrderViolations()
{
  Internals& in = *this->Internal;
  if (!in.OrderValid || !in.Mesh)
  {
    vtkErrorMacro("No valid order: call InitTraversal first.");
    return -1;
  }
  return uvr::CountOrderViolations(in.View(), in.Adjacency, in.ViewPoint, in.Parallel, in.Order);
}

vtkIdType vtkMPVOVisibilitySort::CountOrderViolationsOf(
  vtkUnstructuredGrid* grid, vtkIdTypeArray* order, const double eye[3], bool parallel)
{
  if (!grid || !order || !eye)
  {
    vtkGenericWarningMacro("CountOrderViolationsOf: a grid, an order and an eye are needed.");
    return -1;
  }
  std::vector<double> points;
  std::vector<std::int64_t> tets;
  BadCell bad;
  if (!ExtractTets(grid, points, tets, bad))
  {
    vtkGenericWarningMacro("CountOrderViolationsOf: cell " << bad.Id << " is a " << CellTypeName(bad.Type)
                                                           << ", not a tetrahedron.");
    return -1;
  }
  const uvr::TetMeshView view{ points.data(), static_cast<std::int64_t>(points.size() / 3), tets.data(),
    static_cast<std::int64_t>(tets.size() / 4) };
  std::vector<std::int64_t> cells(order->GetNumberOfValues());
  for (vtkIdType i = 0; i < order->GetNumberOfValues(); ++i)
  {
    cells[i] = order->GetValue(i);
  }
  try
  {
    uvr::FaceAdjacency adjacency;
    adjacency.Build(view);
    return uvr::CountOrderViolations(view, adjacency, eye, parallel, cells);
  }
  catch (const std::exception& e)
  {
    vtkGenericWarningMacro("CountOrderViolationsOf: " << e.what());
    return -1;
  }
}

void vtkMPVOVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SortMode: " << this->GetSortModeAsString() << "\n";
  os << indent << "NumberOfCycleBreaks: " << this->NumberOfCycleBreaks << "\n";
  os << indent << "NumberOfEdgeOnFaces: " << this->NumberOfEdgeOnFaces << "\n";
  os << indent << "LastSortTime (s): " << this->SortSeconds << "\n";
  os << indent << "AdjacencyBuildTime (s): " << this->AdjacencyBuildTime << "\n";
  os << indent << "AdjacencyMemorySize (bytes): " << this->AdjacencyMemorySize << "\n";
  os << indent << "NumberOfNonManifoldFaces: " << this->NumberOfNonManifoldFaces << "\n";
  os << indent << "NumberOfDuplicateBoundaryFaces: " << this->NumberOfDuplicateBoundaryFaces << "\n";
}
