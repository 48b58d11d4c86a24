#include "uvrVTKCellWalk.h"

#include "uvrVTKSampleView.h"
#include "uvrVTKVolumeInput.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkMatrix4x4.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace uvr
{
namespace
{
// Square tiles: the rays of a tile walk mostly the same cells, which stay in cache between them.
constexpr int kTileSize = 16;

struct RenderTileRange
{
  const CellWalkRayCaster* Caster;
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

void VTKCellWalk::SetInput(const VTKVolumeInput& input, const double* modelToWorld)
{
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
    return false;
  }
  if (!this->Caster.SetView(view))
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
  const int width = this->Caster.GetWidth(), height = this->Caster.GetHeight();
  this->FarLimits.resize(static_cast<std::size_t>(width) * height);
  for (int j = 0; j < height; ++j)
  {
    for (int i = 0; i < width; ++i)
    {
      const std::size_t p = static_cast<std::size_t>(j) * width + i;
      this->FarLimits[p] = limitOfPixel(i, j, p);
    }
  }
  this->Caster.SetPixelFarLimits(this->FarLimits.data());
}

void VTKCellWalk::SetFarLimitsFromViewDepths(const float* depths, int depthWidth, int depthHeight)
{
  if (!depths)
  {
    this->Caster.SetPixelFarLimits(nullptr);
    return;
  }
  const int width = this->Caster.GetWidth(), height = this->Caster.GetHeight();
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
      return static_cast<float>(this->Caster.DistanceOfDepth(i, j, ndc));
    });
}

void VTKCellWalk::SetFarLimitsFromNearPlaneDistances(vtkDataArray* distances)
{
  if (!distances)
  {
    this->Caster.SetPixelFarLimits(nullptr);
    return;
  }
  // The kernel's far limits are these distances already; NaN and +inf stay what they are: no
  // limit.
  this->SetFarLimits([&](int, int, std::size_t p)
    { return static_cast<float>(distances->GetComponent(static_cast<vtkIdType>(p), 0)); });
}

RayCastStats VTKCellWalk::Render(float* image, const RangeRunner& runner) const
{
  const int tilesX = (this->Caster.GetWidth() + kTileSize - 1) / kTileSize;
  const int tilesY = (this->Caster.GetHeight() + kTileSize - 1) / kTileSize;
  RenderTileRange tiles{ &this->Caster, image, tilesX, {} };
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
