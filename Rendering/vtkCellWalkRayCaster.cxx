#include "vtkCellWalkRayCaster.h"

#include "uvrCellWalkRayCaster.h"
#include "uvrFaceAdjacency.h"
#include "uvrVTKTransferFunction.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <vector>

vtkStandardNewMacro(vtkCellWalkRayCaster);

struct vtkCellWalkRayCaster::MeshCache
{
  vtkUnstructuredGrid* Grid = nullptr;
  vtkMTimeType Time = 0;
  std::vector<double> Points;
  std::vector<std::int64_t> Tets;
  uvr::FaceAdjacency Adjacency;
  std::vector<double> Scalars;
};

vtkCellWalkRayCaster::vtkCellWalkRayCaster()
  : Cache(new MeshCache)
{
}

vtkCellWalkRayCaster::~vtkCellWalkRayCaster() = default;

bool vtkCellWalkRayCaster::UpdateMesh()
{
  auto* grid = vtkUnstructuredGrid::SafeDownCast(this->Input);
  if (!grid)
  {
    vtkErrorMacro("Input is a " << this->Input->GetClassName()
                                << ", not a vtkUnstructuredGrid of tetrahedra; split it first "
                                   "(vtkDataSetTriangleFilter).");
    return false;
  }
  MeshCache& cache = *this->Cache;
  const vtkMTimeType time = std::max(grid->GetMTime(), grid->GetPoints() ? grid->GetPoints()->GetMTime() : 0);
  if (cache.Grid == grid && cache.Time == time)
  {
    this->AdjacencyBuildTime = 0.0;
    return true;
  }
  const vtkIdType cells = grid->GetNumberOfCells();
  cache.Tets.resize(4 * static_cast<std::size_t>(cells));
  vtkCellArray* connectivity = grid->GetCells();
  auto iterator = vtk::TakeSmartPointer(connectivity->NewIterator());
  vtkIdType c = 0;
  for (iterator->GoToFirstCell(); !iterator->IsDoneWithTraversal(); iterator->GoToNextCell(), ++c)
  {
    vtkIdType npts;
    const vtkIdType* ids;
    iterator->GetCurrentCell(npts, ids);
    if (grid->GetCellType(c) != VTK_TETRA || npts != 4)
    {
      vtkErrorMacro("Cell " << c << " is of type " << grid->GetCellType(c)
                            << ", not a tetrahedron: split the mesh into tetrahedra first.");
      cache.Grid = nullptr;
      return false;
    }
    std::copy(ids, ids + 4, cache.Tets.begin() + 4 * c);
  }
  const vtkIdType npoints = grid->GetNumberOfPoints();
  cache.Points.resize(3 * static_cast<std::size_t>(npoints));
  for (vtkIdType p = 0; p < npoints; ++p)
  {
    grid->GetPoint(p, cache.Points.data() + 3 * p);
  }
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  uvr::TetMeshView view{ cache.Points.data(), npoints, cache.Tets.data(), cells };
  cache.Adjacency.Build(view);
  timer->StopTimer();
  this->AdjacencyBuildTime = timer->GetElapsedTime();
  if (cache.Adjacency.GetNumberOfNonManifoldFaces() > 0)
  {
    vtkWarningMacro(<< cache.Adjacency.GetNumberOfNonManifoldFaces()
                    << " faces are used by more than two tets; they are treated as boundary.");
  }
  if (cache.Adjacency.HasDuplicatePoints())
  {
    vtkWarningMacro(<< cache.Adjacency.GetNumberOfDuplicateBoundaryFaces()
                    << " boundary faces coincide with another one (duplicate, unmerged points): "
                       "the mesh is cracked there. Merge its points (vtkStaticCleanUnstructuredGrid).");
  }
  cache.Grid = grid;
  cache.Time = time;
  return true;
}

namespace
{
struct RenderRowRanges
{
  const uvr::CellWalkRayCaster* Caster;
  float* Image;
  vtkSMPThreadLocal<uvr::RayCastStats> Stats;
  void operator()(vtkIdType begin, vtkIdType end)
  {
    this->Stats.Local().Add(
      this->Caster->RenderRows(static_cast<int>(begin), static_cast<int>(end), this->Image));
  }
};
}

bool vtkCellWalkRayCaster::RenderImage(vtkDataArray* scalars, bool cellScalars, float* rgb, float* alpha)
{
  if (!this->UpdateMesh())
  {
    return false;
  }
  MeshCache& cache = *this->Cache;
  const vtkIdType npoints = this->Input->GetNumberOfPoints();
  const vtkIdType nvalues = cellScalars ? this->Input->GetNumberOfCells() : npoints;
  cache.Scalars.resize(nvalues);
  for (vtkIdType id = 0; id < nvalues; ++id)
  {
    cache.Scalars[id] = this->ScalarValue(scalars, id);
  }
  uvr::TransferFunction tf;
  bool approximated = false;
  if (!uvr::ConvertTransferFunction(this->VolumeProperty, tf, &approximated))
  {
    vtkErrorMacro("The volume property has no colour or no opacity transfer function.");
    return false;
  }
  if (approximated)
  {
    vtkDebugMacro("Non-linear transfer function (colour space, midpoint or sharpness): sampled.");
  }

  uvr::CellWalkRayCaster caster;
  uvr::TetMeshView view{ cache.Points.data(), npoints, cache.Tets.data(),
    static_cast<std::int64_t>(cache.Tets.size() / 4) };
  caster.SetMesh(view, cache.Adjacency.Neighbors(), cellScalars ? nullptr : cache.Scalars.data());
  caster.SetCellScalars(cellScalars ? cache.Scalars.data() : nullptr);
  caster.SetTransferFunction(tf);
  caster.SetIntegrationMode(
    this->IntegrationMode == AVERAGED ? uvr::IntegrationMode::Averaged : uvr::IntegrationMode::Exact);
  caster.SetBackground(this->Background[0], this->Background[1], this->Background[2]);
  caster.SetTerminationAlpha(this->TerminationOpacity);

  uvr::Camera camera;
  this->Camera->GetPosition(camera.Position);
  this->Camera->GetFocalPoint(camera.FocalPoint);
  this->Camera->GetViewUp(camera.ViewUp);
  camera.ViewAngle = this->Camera->GetViewAngle();
  camera.ParallelProjection = this->Camera->GetParallelProjection() != 0;
  camera.ParallelScale = this->Camera->GetParallelScale();
  this->Camera->GetClippingRange(camera.ClippingRange);
  if (this->Camera->GetUseHorizontalViewAngle() || this->Camera->GetUseOffAxisProjection())
  {
    vtkWarningMacro("Horizontal view angles and off-axis projections are not supported; "
                    "rendering with a vertical view angle.");
  }
  const int width = this->Size[0], height = this->Size[1];
  if (!caster.SetCamera(camera, width, height))
  {
    vtkErrorMacro("Degenerate camera (position on the focal point, or a zero view angle).");
    return false;
  }

  std::vector<float> image(4 * static_cast<std::size_t>(width) * height);
  RenderRowRanges rows{ &caster, image.data(), {} };
  vtkSMPTools::For(0, height, 1, rows);
  uvr::RayCastStats total;
  for (const auto& stats : rows.Stats)
  {
    total.Add(stats);
  }
  this->NumberOfRays = total.Rays;
  this->NumberOfSteps = total.Steps;
  this->NumberOfDeadEnds = total.DeadEnds;
  this->NumberOfGuardHits = total.GuardHits;
  for (std::size_t p = 0; p < image.size() / 4; ++p)
  {
    rgb[3 * p] = image[4 * p];
    rgb[3 * p + 1] = image[4 * p + 1];
    rgb[3 * p + 2] = image[4 * p + 2];
    alpha[p] = image[4 * p + 3];
  }
  return true;
}

void vtkCellWalkRayCaster::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntegrationMode: " << (this->IntegrationMode == EXACT ? "Exact" : "Averaged") << "\n";
  os << indent << "TerminationOpacity: " << this->TerminationOpacity << "\n";
  os << indent << "NumberOfRays: " << this->NumberOfRays << "\n";
  os << indent << "NumberOfSteps: " << this->NumberOfSteps << "\n";
  os << indent << "NumberOfDeadEnds: " << this->NumberOfDeadEnds << "\n";
  os << indent << "NumberOfGuardHits: " << this->NumberOfGuardHits << "\n";
  os << indent << "AdjacencyBuildTime: " << this->AdjacencyBuildTime << "\n";
}
