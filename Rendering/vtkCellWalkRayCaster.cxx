#include "vtkCellWalkRayCaster.h"

#include "uvrCellWalkRayCaster.h"
#include "uvrVTKScalars.h"
#include "uvrVTKTetMesh.h"
#include "uvrVTKTransferFunction.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkVolumeProperty.h"

#include <cmath>
#include <memory>
#include <vector>

vtkStandardNewMacro(vtkCellWalkRayCaster);

// Kept between renders: the mesh with its adjacency, the scalars as doubles, and the kernel with
// its packed copy of both, each redone only when what it comes from changes.
struct vtkCellWalkRayCaster::MeshCache
{
  uvr::VTKTetMesh Mesh;
  std::vector<double> Scalars;
  vtkDataArray* ScalarArray = nullptr; ///< identity only, with ScalarTime (MTimes grow globally)
  vtkMTimeType ScalarTime = 0;
  int ScalarComponent = 0;
  bool CellScalars = false;
  uvr::CellWalkRayCaster Caster;
  bool CasterCurrent = false;  ///< the kernel holds this mesh
  bool ScalarsCurrent = false; ///< and these scalars
};

vtkCellWalkRayCaster::vtkCellWalkRayCaster()
  : Cache(std::make_unique<MeshCache>())
{
}

vtkCellWalkRayCaster::~vtkCellWalkRayCaster() = default;

bool vtkCellWalkRayCaster::UpdateMesh()
{
  uvr::VTKTetMesh& mesh = this->Cache->Mesh;
  if (!mesh.Update(this->Input))
  {
    vtkErrorMacro(<< mesh.Error());
    return false;
  }
  this->AdjacencyBuildTime = mesh.GetAdjacencyBuildTime();
  if (mesh.WasRebuilt() && !mesh.Warnings().empty())
  {
    vtkWarningMacro(<< mesh.Warnings());
  }
  return true;
}

namespace
{
// Square tiles: the rays of a tile walk mostly the same cells, which stay in cache between them.
constexpr int kTileSize = 16;

struct RenderTileRange
{
  const uvr::CellWalkRayCaster* Caster;
  float* Image;
  int TilesX;
  vtkSMPThreadLocal<uvr::RayCastStats> Stats;
  void operator()(vtkIdType begin, vtkIdType end)
  {
    uvr::RayCastStats& stats = this->Stats.Local();
    for (vtkIdType tile = begin; tile < end; ++tile)
    {
      const int x0 = static_cast<int>(tile % this->TilesX) * kTileSize;
      const int y0 = static_cast<int>(tile / this->TilesX) * kTileSize;
      stats.Add(this->Caster->RenderTile(x0, x0 + kTileSize, y0, y0 + kTileSize, this->Image));
    }
  }
};
}

bool vtkCellWalkRayCaster::ConvertCamera(vtkCamera* source, uvr::Camera& camera)
{
  source->GetPosition(camera.Position);
  source->GetFocalPoint(camera.FocalPoint);
  source->GetViewUp(camera.ViewUp);
  camera.ViewAngle = source->GetViewAngle();
  camera.ParallelProjection = source->GetParallelProjection() != 0;
  camera.ParallelScale = source->GetParallelScale();
  source->GetClippingRange(camera.ClippingRange);
  const double* center = source->GetWindowCenter();
  const double* shear = source->GetViewShear();
  return !source->GetUseHorizontalViewAngle() && !source->GetUseOffAxisProjection() && center[0] == 0.0 &&
    center[1] == 0.0 && shear[0] == 0.0 && shear[1] == 0.0;
}

uvr::RayCastStats vtkCellWalkRayCaster::RenderTiles(
  const uvr::CellWalkRayCaster& caster, float* image, vtkCellWalkRayCaster* progress)
{
  const int tilesX = (caster.GetWidth() + kTileSize - 1) / kTileSize;
  const int tilesY = (caster.GetHeight() + kTileSize - 1) / kTileSize;
  RenderTileRange tiles{ &caster, image, tilesX, {} };
  const vtkIdType count = static_cast<vtkIdType>(tilesX) * tilesY;
  if (progress)
  {
    progress->ForInBands(count, [&](vtkIdType begin, vtkIdType end) { tiles(begin, end); });
  }
  else
  {
    vtkSMPTools::For(0, count, 1, tiles);
  }
  uvr::RayCastStats total;
  for (const auto& stats : tiles.Stats)
  {
    total.Add(stats);
  }
  return total;
}

bool vtkCellWalkRayCaster::RenderImage(vtkDataArray* scalars, bool cellScalars, float* rgb, float* alpha)
{
  if (!this->UpdateMesh())
  {
    return false;
  }
  MeshCache& cache = *this->Cache;
  const uvr::TetMeshView view = cache.Mesh.View();
  if (cache.Mesh.WasRebuilt())
  {
    cache.CasterCurrent = false;
  }
  if (cache.ScalarArray != scalars || cache.ScalarTime != scalars->GetMTime() ||
    cache.ScalarComponent != this->ArrayComponent || cache.CellScalars != cellScalars || !cache.CasterCurrent ||
    !cache.ScalarsCurrent)
  {
    const vtkIdType nvalues = cellScalars ? this->Input->GetNumberOfCells() : view.NumberOfPoints;
    uvr::ConvertScalars(scalars, nvalues, this->ArrayComponent, cache.Scalars);
    cache.ScalarArray = scalars;
    cache.ScalarTime = scalars->GetMTime();
    cache.ScalarComponent = this->ArrayComponent;
    cache.CellScalars = cellScalars;
    cache.ScalarsCurrent = false;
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

  uvr::CellWalkRayCaster& caster = cache.Caster;
  const double* pointScalars = cellScalars ? nullptr : cache.Scalars.data();
  if (!cache.CasterCurrent)
  {
    caster.SetMesh(view, cache.Mesh.Adjacency().Neighbors(), pointScalars, cache.Mesh.JoinedTets());
    cache.CasterCurrent = cache.ScalarsCurrent = true;
  }
  else if (!cache.ScalarsCurrent)
  {
    caster.SetPointScalars(pointScalars);
    cache.ScalarsCurrent = true;
  }
  caster.SetCellScalars(cellScalars ? cache.Scalars.data() : nullptr);
  caster.SetTransferFunction(tf);
  caster.SetIntegrationMode(
    this->IntegrationMode == AVERAGED ? uvr::IntegrationMode::Averaged : uvr::IntegrationMode::Exact);
  caster.SetBackground(this->Background[0], this->Background[1], this->Background[2]);
  caster.SetTerminationAlpha(this->TerminationOpacity);

  uvr::Camera camera;
  if (!vtkCellWalkRayCaster::ConvertCamera(this->Camera, camera))
  {
    vtkWarningMacro("Horizontal view angles, off-axis projections, window centres and view shears are not "
                    "supported; rendering with a plain vertical view angle.");
  }
  const int width = this->Size[0], height = this->Size[1];
  if (!caster.SetCamera(camera, width, height))
  {
    vtkErrorMacro("Degenerate camera (position on the focal point, or a zero view angle).");
    return false;
  }

  vtkDataArray* opaque = nullptr;
  if (!this->GetOpaqueDistanceValues(opaque))
  {
    return false;
  }
  std::vector<float> farLimits;
  if (opaque)
  {
    // The kernel's ray parameter starts at the eye (perspective) or at the eye's plane (parallel);
    // OpaqueDistance starts at the near plane, which lies at DistanceOfViewDepth(near) on the ray.
    farLimits.resize(static_cast<std::size_t>(width) * height);
    for (int j = 0; j < height; ++j)
    {
      for (int i = 0; i < width; ++i)
      {
        const vtkIdType p = static_cast<vtkIdType>(j) * width + i;
        const double distance = opaque->GetComponent(p, 0);
        // NaN and +inf stay what they are: no limit.
        farLimits[p] = static_cast<float>(caster.DistanceOfViewDepth(i, j, camera.ClippingRange[0]) + distance);
      }
    }
  }
  caster.SetPixelFarLimits(opaque ? farLimits.data() : nullptr);
  std::vector<float> image(4 * static_cast<std::size_t>(width) * height);
  const uvr::RayCastStats total = vtkCellWalkRayCaster::RenderTiles(caster, image.data(), this);
  caster.SetPixelFarLimits(nullptr); // farLimits goes out of scope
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
