#include "vtkMPVOVisibilitySort.h"

#include "uvrSMPScope.h"
#include "uvrVTKSampleView.h"
#include "uvrVTKTetMesh.h"
#include "uvrVTKVisibilityOrder.h"
#include "uvrVisibilityOrderCheck.h"

#include "vtkCamera.h"
#include "vtkDataSet.h"
#include "vtkIdTypeArray.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <vector>

vtkStandardNewMacro(vtkMPVOVisibilitySort);

// SortMode's values are the kernel's modes.
static_assert(int(vtkMPVOVisibilitySort::MPVO) == int(uvr::MPVOSort::MPVO) &&
    int(vtkMPVOVisibilitySort::MPVONC) == int(uvr::MPVOSort::MPVONC) &&
    int(vtkMPVOVisibilitySort::MPVONC_DEFER_BOUNDARY) == int(uvr::MPVOSort::MPVONCDeferBoundary) &&
    int(vtkMPVOVisibilitySort::IMAGE_SPACE_EXACT) == int(uvr::MPVOSort::ImageSpaceExact),
  "sort modes");

struct vtkMPVOVisibilitySort::Internals
{
  uvr::VTKTetMesh Mesh;
  uvr::MPVOSort Sort;
  std::vector<std::int64_t> Order; // back to front, whatever the Direction
  bool OrderValid = false;
  uvr::SampleView View; // of the last InitTraversal: the eye or direction in model coordinates

  // Traversal state: the next position in Order, and the direction fixed at InitTraversal.
  std::size_t Next = 0;
  bool Reversed = false;
  vtkNew<vtkIdTypeArray> Batch;
};

vtkMPVOVisibilitySort::vtkMPVOVisibilitySort()
  : Internal(std::make_unique<Internals>())
{
}

vtkMPVOVisibilitySort::~vtkMPVOVisibilitySort() = default;

const char* vtkMPVOVisibilitySort::GetSortModeName(int mode)
{
  switch (mode)
  {
    case MPVO:
      return "MPVO";
    case MPVONC:
      return "MPVONC";
    case MPVONC_DEFER_BOUNDARY:
      return "MPVONC_DEFER_BOUNDARY";
    case IMAGE_SPACE_EXACT:
      return "IMAGE_SPACE_EXACT";
    default:
      return "unknown";
  }
}

bool vtkMPVOVisibilitySort::UpdateMesh()
{
  Internals& in = *this->Internal;
  uvr::VTKTetMesh& mesh = in.Mesh;
  if (!mesh.Update(this->Input))
  {
    vtkErrorMacro(<< mesh.Error() << " No cells are returned.");
    in.OrderValid = false;
    return false;
  }
  this->AdjacencyBuildTime = mesh.GetAdjacencyBuildTime();
  if (!mesh.WasRebuilt())
  {
    return true;
  }
  in.OrderValid = false;
  const uvr::FaceAdjacency& adj = mesh.Adjacency();
  this->NumberOfNonManifoldFaces = adj.GetNumberOfNonManifoldFaces();
  this->NumberOfDuplicateBoundaryFaces = adj.GetNumberOfDuplicateBoundaryFaces();
  this->AdjacencyMemorySize = static_cast<vtkIdType>(mesh.GetAdjacencyMemorySize());
  // Warned here, so once per mesh rather than once per frame.
  if (!mesh.Warnings().empty())
  {
    vtkWarningMacro(<< mesh.Warnings());
  }
  if (adj.GetNumberOfDegenerateTets() > 0)
  {
    vtkDebugMacro(<< adj.GetNumberOfDegenerateTets() << " degenerate tets: ordered by depth only.");
  }
  return true;
}

bool vtkMPVOVisibilitySort::ComputeSampleView()
{
  Internals& in = *this->Internal;
  if (!this->Camera)
  {
    vtkErrorMacro("No camera: call SetCamera before InitTraversal.");
    return false;
  }
  if (this->SampleResolution[0] < 1 || this->SampleResolution[1] < 1)
  {
    vtkErrorMacro("SampleResolution must be at least 1 x 1.");
    return false;
  }
  // The camera's projection for the sample grid's aspect.
  std::string error;
  if (!uvr::ComputeSampleView(this->Camera, this->ModelTransform,
        static_cast<double>(this->SampleResolution[0]) / this->SampleResolution[1],
        this->SampleResolution[0], this->SampleResolution[1], in.View, error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  return true;
}

void vtkMPVOVisibilitySort::InitTraversal()
{
  this->LastNumberOfThreads = uvr::RunOnAllCores([&] { this->SortOnCores(); });
}

void vtkMPVOVisibilitySort::SortOnCores()
{
  Internals& in = *this->Internal;
  in.Order.clear();
  in.OrderValid = false;
  in.Next = 0;
  in.Reversed = this->Direction == FRONT_TO_BACK;
  this->NumberOfCycleBreaks = 0;
  this->NumberOfEdgeOnFaces = 0;
  this->NumberOfExtraRelations = 0;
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
  if (!this->ComputeSampleView())
  {
    return;
  }
  in.Sort.SetMode(static_cast<uvr::MPVOSort::Mode>(this->SortMode));
  try
  {
    this->NumberOfEdgeOnFaces += uvr::SortBackToFront(in.Mesh, in.Sort, in.View, in.Order);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("The sort failed: " << e.what());
    in.Order.clear();
    return;
  }
  in.OrderValid = true;
  this->NumberOfCycleBreaks = in.Sort.GetNumberOfCycleBreaks();
  this->NumberOfExtraRelations = in.Sort.GetNumberOfExtraRelations();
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
  if (!in.OrderValid)
  {
    vtkErrorMacro("No valid order: call InitTraversal first.");
    return -1;
  }
  return uvr::CountOrderViolations(
    in.Mesh.View(), in.Mesh.Adjacency(), in.View.ViewPoint, in.View.Parallel, in.Order);
}

vtkIdType vtkMPVOVisibilitySort::CountOrderViolationsOf(
  vtkUnstructuredGrid* grid, vtkIdTypeArray* order, const double eye[3], bool parallel)
{
  if (!grid || !order || !eye)
  {
    vtkGenericWarningMacro("CountOrderViolationsOf: a grid, an order and an eye are needed.");
    return -1;
  }
  uvr::VTKTetMesh mesh;
  if (!mesh.Update(grid))
  {
    vtkGenericWarningMacro("CountOrderViolationsOf: " << mesh.Error());
    return -1;
  }
  std::vector<std::int64_t> cells(order->GetNumberOfValues());
  for (vtkIdType i = 0; i < order->GetNumberOfValues(); ++i)
  {
    cells[i] = order->GetValue(i);
  }
  return uvr::CountOrderViolations(mesh.View(), mesh.Adjacency(), eye, parallel, cells);
}

vtkIdType vtkMPVOVisibilitySort::CountRayOrderViolations(int columns, int rows)
{
  Internals& in = *this->Internal;
  this->RayCheckPairs = 0;
  this->RayCheckHits = 0;
  if (!in.OrderValid)
  {
    vtkErrorMacro("No valid order: call InitTraversal first.");
    return -1;
  }
  try
  {
    const uvr::RayOrderCheckResult result =
      uvr::CheckRayOrder(in.Mesh.View(), uvr::SampleRays(in.View, columns, rows), in.Order);
    this->RayCheckPairs = result.Pairs;
    this->RayCheckHits = result.Hits;
    return result.Violations;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("The ray check failed: " << e.what());
    return -1;
  }
}

void vtkMPVOVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SortMode: " << this->GetSortModeAsString() << "\n";
  os << indent << "SampleResolution: " << this->SampleResolution[0] << " x "
     << this->SampleResolution[1] << "\n";
  os << indent << "NumberOfExtraRelations: " << this->NumberOfExtraRelations << "\n";
  os << indent << "NumberOfCycleBreaks: " << this->NumberOfCycleBreaks << "\n";
  os << indent << "NumberOfEdgeOnFaces: " << this->NumberOfEdgeOnFaces << "\n";
  os << indent << "LastSortTime (s): " << this->SortSeconds << "\n";
  os << indent << "AdjacencyBuildTime (s): " << this->AdjacencyBuildTime << "\n";
  os << indent << "AdjacencyMemorySize (bytes): " << this->AdjacencyMemorySize << "\n";
  os << indent << "NumberOfNonManifoldFaces: " << this->NumberOfNonManifoldFaces << "\n";
  os << indent << "NumberOfDuplicateBoundaryFaces: " << this->NumberOfDuplicateBoundaryFaces
     << "\n";
  os << indent << "LastNumberOfThreads: " << this->LastNumberOfThreads << "\n";
}
