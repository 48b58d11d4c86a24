#include "uvrVTKCellWalk.h"

#include "uvrVTKSampleView.h"
#include "uvrVTKScalars.h"
#include "uvrVTKVolumeInput.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkMatrix4x4.h"
#include "vtkPoints.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uvr
{
namespace
{
// Square tiles: the rays of a tile walk mostly the same cells, which stay in cache between them.
constexpr int kTileSize = 16;

template <class Kernel>
struct RenderTileRange
{
  const Kernel* Caster;
  float* Image;
  int TilesX;
  vtkSMPThreadLocal<RayCastStats> Stats;
  void operator()(vtkIdType begin, vtkIdType end)
  {
    RayCastStats& stats = this->Stats.Local();
    for (vtkIdType tile = begin; tile < end; ++tile)
    {
      const int x0 = static_cast<int>(tile % this->TilesX) * kTileSize;
      const int y0 = static_cast<int>(tile / this->TilesX) * kTileSize;
      stats.Add(this->Caster->RenderTile(x0, x0 + kTileSize, y0, y0 + kTileSize, this->Image));
    }
  }
};

struct TransformToWorld
{
  const double* In;
  double* Out;
  const double* M;
  void operator()(vtkIdType begin, vtkIdType end)
  {
    for (vtkIdType i = begin; i < end; ++i)
    {
      const double* p = this->In + 3 * i;
      double h[4];
      for (int r = 0; r < 4; ++r)
      {
        h[r] = this->M[4 * r] * p[0] + this->M[4 * r + 1] * p[1] + this->M[4 * r + 2] * p[2] +
          this->M[4 * r + 3];
      }
      for (int r = 0; r < 3; ++r)
      {
        this->Out[3 * i + r] = h[r] / h[3];
      }
    }
  }
};

bool IsIdentity(const double* m)
{
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      if (m[4 * r + c] != (r == c ? 1.0 : 0.0))
      {
        return false;
      }
    }
  }
  return true;
}
}

bool NativeWalkApplies(vtkDataSet* input)
{
  auto* grid = vtkUnstructuredGrid::SafeDownCast(input);
  if (!grid || grid->GetNumberOfCells() == 0 || !grid->GetCellTypesArray())
  {
    return false;
  }
  bool other = false;
  for (const auto type : vtk::DataArrayValueRange<1>(grid->GetCellTypesArray()))
  {
    if (!IsNativeCellType(type))
    {
      return false;
    }
    other = other || type != VTK_TETRA;
  }
  return other;
}

bool VTKCellWalk::SetNativeInput(vtkUnstructuredGrid* grid, vtkDataArray* scalars, bool cellScalars,
  int component, const double* modelToWorld, std::string& error)
{
  static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  const double* matrix = modelToWorld ? modelToWorld : identity;
  vtkCellArray* cells = grid->GetCells();
  const vtkMTimeType geometryTime = std::max(
    { grid->GetPoints()->GetMTime(), cells->GetMTime(), grid->GetCellTypesArray()->GetMTime() });
  const bool sameMesh = this->NativeGrid == grid && this->NativeGeometryTime == geometryTime &&
    std::equal(matrix, matrix + 16, this->NativeMatrix);
  if (!sameMesh)
  {
    this->NativeGrid = nullptr;
    this->NativeScalars = nullptr;
    const vtkIdType nPoints = grid->GetNumberOfPoints(), nCells = grid->GetNumberOfCells();
    std::vector<double> points(3 * static_cast<std::size_t>(nPoints));
    for (vtkIdType p = 0; p < nPoints; ++p)
    {
      grid->GetPoints()->GetPoint(p, &points[3 * p]);
    }
    if (!IsIdentity(matrix))
    {
      std::vector<double> world(points.size());
      TransformToWorld transform{ points.data(), world.data(), matrix };
      vtkSMPTools::For(0, nPoints, 16384, transform);
      points.swap(world);
    }
    std::vector<std::int64_t> offsets(static_cast<std::size_t>(nCells) + 1);
    std::vector<std::int64_t> connectivity(
      static_cast<std::size_t>(cells->GetNumberOfConnectivityIds()));
    const auto offsetRange = vtk::DataArrayValueRange<1>(cells->GetOffsetsArray());
    std::copy(offsetRange.begin(), offsetRange.begin() + offsets.size(), offsets.begin());
    const auto idRange = vtk::DataArrayValueRange<1>(cells->GetConnectivityArray());
    std::copy(idRange.begin(), idRange.begin() + connectivity.size(), connectivity.begin());
    NativeMeshView mesh;
    mesh.NumberOfPoints = nPoints;
    mesh.Points = points.data();
    mesh.NumberOfCells = nCells;
    mesh.Types = grid->GetCellTypesArray()->GetPointer(0);
    mesh.Offsets = offsets.data();
    mesh.Connectivity = connectivity.data();
    error = this->NativeCaster.SetMesh(mesh);
    if (!error.empty())
    {
      return false;
    }
    this->NativeGrid = grid;
    this->NativeGeometryTime = geometryTime;
    std::copy(matrix, matrix + 16, this->NativeMatrix);
  }
  if (this->NativeScalars != scalars || this->NativeScalarsTime != scalars->GetMTime() ||
    this->NativeComponent != component || this->NativeCellScalars != cellScalars)
  {
    const vtkIdType n = cellScalars ? grid->GetNumberOfCells() : grid->GetNumberOfPoints();
    if (scalars->GetNumberOfTuples() < n)
    {
      error = "The scalar array has " + std::to_string(scalars->GetNumberOfTuples()) +
        " tuples for " + std::to_string(n) + (cellScalars ? " cells." : " points.");
      return false;
    }
    std::vector<double> values;
    ConvertScalars(scalars, n, component, values);
    if (cellScalars)
    {
      this->NativeCaster.SetCellScalars(values.data());
    }
    else
    {
      this->NativeCaster.SetCellScalars(nullptr);
      this->NativeCaster.SetPointScalars(values.data());
    }
    this->NativeScalars = scalars;
    this->NativeScalarsTime = scalars->GetMTime();
    this->NativeComponent = component;
    this->NativeCellScalars = cellScalars;
  }
  this->Native = true;
  return true;
}

void VTKCellWalk::SetFrameSettings(const FrameSettings& settings)
{
  auto common = [&settings](auto& caster)
  {
    caster.SetTransferFunction(*settings.TF);
    caster.SetBlend(settings.Blend);
    caster.SetIntegrationMode(settings.Integration);
    caster.SetBackground(settings.Background[0], settings.Background[1], settings.Background[2]);
    caster.SetTerminationAlpha(settings.TerminationAlpha);
  };
  if (this->Native)
  {
    common(this->NativeCaster);
    this->NativeCaster.SetTolerance(settings.NativeTolerance);
  }
  else
  {
    common(this->Caster);
    this->Caster.SetShading(settings.Shading ? *settings.Shading : ShadingSettings());
  }
}

void VTKCellWalk::SetInput(const VTKVolumeInput& input, const double* modelToWorld)
{
  this->Native = false;
  static const double identity[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  const double* matrix = modelToWorld ? modelToWorld : identity;
  const VTKTetMesh& tets = input.GetMesh();
  if (this->MeshVersion != input.GetMeshVersion() || !std::equal(matrix, matrix + 16, this->Matrix))
  {
    TetMeshView mesh = tets.View();
    if (!IsIdentity(matrix))
    {
      this->WorldPoints.resize(3 * static_cast<std::size_t>(mesh.NumberOfPoints));
      TransformToWorld transform{ mesh.Points, this->WorldPoints.data(), matrix };
      vtkSMPTools::For(0, static_cast<vtkIdType>(mesh.NumberOfPoints), 16384, transform);
      mesh.Points = this->WorldPoints.data();
    }
    this->Caster.SetMesh(
      mesh, tets.Adjacency().Neighbors(), input.GetPointScalarValues(), tets.JoinedTets());
    std::vector<double>().swap(this->WorldPoints); // the kernel keeps its own packed copy
    std::copy(matrix, matrix + 16, this->Matrix);
    this->MeshVersion = input.GetMeshVersion();
    this->ScalarsVersion = input.GetScalarsVersion();
  }
  else if (this->ScalarsVersion != input.GetScalarsVersion())
  {
    this->Caster.SetPointScalars(input.GetPointScalarValues());
    this->ScalarsVersion = input.GetScalarsVersion();
  }
  this->Caster.SetCellScalars(input.GetCellScalarValues());
}

bool VTKCellWalk::SetCamera(
  vtkCamera* camera, int width, int height, std::string& error, double aspect)
{
  if (!(aspect > 0.0) && height > 0)
  {
    aspect = static_cast<double>(width) / height;
  }
  SampleView view;
  if (!ComputeSampleView(camera, nullptr, aspect, width, height, view, error))
  {
    SampleView none;
    none.Width = 0;
    this->Caster.SetView(none); // renders nothing until a camera is accepted
    this->NativeCaster.SetView(none);
    return false;
  }
  if (!(this->Native ? this->NativeCaster.SetView(view) : this->Caster.SetView(view)))
  {
    error = "Degenerate camera: its projection matrix is singular.";
    return false;
  }
  const double* projection = *camera->GetProjectionTransformMatrix(aspect, -1.0, 1.0)->Element;
  std::copy(projection + 8, projection + 16, this->DepthRows);
  return true;
}

void VTKCellWalk::SetFarLimits(const std::function<float(int, int, std::size_t)>& limitOfPixel)
{
  const int width = this->Native ? this->NativeCaster.GetWidth() : this->Caster.GetWidth();
  const int height = this->Native ? this->NativeCaster.GetHeight() : this->Caster.GetHeight();
  this->FarLimits.resize(static_cast<std::size_t>(width) * height);
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      const std::size_t p = static_cast<std::size_t>(j) * width + i;
      this->FarLimits[p] = limitOfPixel(i, j, p);
    }
  }
  this->Caster.SetPixelFarLimits(this->Native ? nullptr : this->FarLimits.data());
  this->NativeCaster.SetPixelFarLimits(this->Native ? this->FarLimits.data() : nullptr);
}

void VTKCellWalk::SetFarLimitsFromViewDepths(const float* depths, int depthWidth, int depthHeight)
{
  if (!depths)
  {
    this->Caster.SetPixelFarLimits(nullptr);
    this->NativeCaster.SetPixelFarLimits(nullptr);
    return;
  }
  const int width = this->Native ? this->NativeCaster.GetWidth() : this->Caster.GetWidth();
  const int height = this->Native ? this->NativeCaster.GetHeight() : this->Caster.GetHeight();
  if (depthWidth <= 0 || depthHeight <= 0)
  {
    depthWidth = width;
    depthHeight = height;
  }
  const bool sameGrid = depthWidth == width && depthHeight == height;
  this->SetFarLimits(
    [&](int i, int j, std::size_t p)
    {
      if (!sameGrid)
      {
        // The finer grid's pixel under this ray's centre.
        const int x = std::min(depthWidth - 1, static_cast<int>((i + 0.5) * depthWidth / width));
        const int y = std::min(depthHeight - 1, static_cast<int>((j + 0.5) * depthHeight / height));
        p = static_cast<std::size_t>(y) * depthWidth + x;
      }
      if (!std::isfinite(depths[p]))
      {
        return std::numeric_limits<float>::infinity();
      }
      // View space looks down -z: the depth d is at z = -d.
      const double* r = this->DepthRows;
      const double z = -depths[p];
      const double ndc = (r[2] * z + r[3]) / (r[6] * z + r[7]);
      return static_cast<float>(this->Native ? this->NativeCaster.DistanceOfDepth(i, j, ndc)
                                             : this->Caster.DistanceOfDepth(i, j, ndc));
    });
}

void VTKCellWalk::SetFarLimitsFromNearPlaneDistances(vtkDataArray* distances)
{
  if (!distances)
  {
    this->Caster.SetPixelFarLimits(nullptr);
    this->NativeCaster.SetPixelFarLimits(nullptr);
    return;
  }
  // The kernel's far limits are these distances already; NaN and +inf stay what they are: no
  // limit.
  this->SetFarLimits([&](int, int, std::size_t p)
    { return static_cast<float>(distances->GetComponent(static_cast<vtkIdType>(p), 0)); });
}

namespace
{
template <class Kernel>
RayCastStats RenderTiles(const Kernel& caster, float* image, const VTKCellWalk::RangeRunner& runner)
{
  const int tilesX = (caster.GetWidth() + kTileSize - 1) / kTileSize;
  const int tilesY = (caster.GetHeight() + kTileSize - 1) / kTileSize;
  RenderTileRange<Kernel> tiles{ &caster, image, tilesX, {} };
  const vtkIdType count = static_cast<vtkIdType>(tilesX) * tilesY;
  if (runner)
  {
    runner(count, [&](vtkIdType begin, vtkIdType end) { tiles(begin, end); });
  }
  else
  {
    vtkSMPTools::For(0, count, 1, tiles);
  }
  RayCastStats total;
  for (const auto& stats : tiles.Stats)
  {
    total.Add(stats);
  }
  return total;
}
}

RayCastStats VTKCellWalk::Render(float* image, const RangeRunner& runner) const
{
  return this->Native ? RenderTiles(this->NativeCaster, image, runner)
                      : RenderTiles(this->Caster, image, runner);
}
}
