#include "vtkMarchedVolumeReference.h"

#include "uvrShading.h"
#include "uvrVTKShading.h"

#include "vtkCamera.h"
#include "vtkCell.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkFloatArray.h"
#include "vtkGenericCell.h"
#include "vtkGeometryFilter.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkLightCollection.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSMPThreadLocalObject.h"
#include "vtkSMPTools.h"
#include "vtkStaticCellLocator.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

vtkStandardNewMacro(vtkMarchedVolumeReference);

vtkMarchedVolumeReference::vtkMarchedVolumeReference() = default;
vtkMarchedVolumeReference::~vtkMarchedVolumeReference() = default;

namespace
{
struct MarchRows;

// The order-independent blend modes from samples: each sample stands for `h` of the ray (the
// midpoint rule); the extremes take every sample, also those of no length at the pieces' ends.
struct SampledBlend
{
  explicit SampledBlend(const MarchRows& march)
    : March(march)
  {
  }
  void Sample(double scalar, double h);
  void Result(double rgba[4]) const;
  const MarchRows& March;
  bool Hit = false;
  double Extreme = 0.0;
  double Sum = 0.0;
  double Length = 0.0;
};

struct MarchRows
{
  vtkDataSet* Mesh;
  vtkStaticCellLocator* Locator;
  vtkStaticCellLocator* SurfaceLocator; // the mesh's boundary faces
  vtkSMPThreadLocalObject<vtkPoints> Crossings;
  vtkSMPThreadLocalObject<vtkIdList> CrossedFaces;
  vtkSMPThreadLocalObject<vtkGenericCell> SurfaceCells;
  vtkDataArray* Scalars;
  bool CellScalars;
  vtkColorTransferFunction* Color;
  vtkPiecewiseFunction* Opacity;
  double UnitDistance;
  double Step;
  double Bounds[6];
  double Background[3];
  int Width, Height;
  const double* NDCToWorld; // row-major 4x4
  vtkDataArray* OpaqueDistance;
  float* RGB;
  float* Alpha;
  float* Coverage;
  vtkSMPThreadLocalObject<vtkGenericCell> Cells;
  int BlendMode;                       // vtkVolumeRayCaster::BlendModes
  const uvr::ShadingSettings* Shading; // lighting and gradient opacity (composite modes)
  double ScalarRange[2];
  double AverageRange[2];

  std::function<double(vtkIdType)> ScalarOf;

  void Unproject(double x, double y, double z, double out[3]) const
  {
    const double* m = this->NDCToWorld;
    double h[4];
    for (int r = 0; r < 4; ++r)
    {
      h[r] = m[4 * r] * x + m[4 * r + 1] * y + m[4 * r + 2] * z + m[4 * r + 3];
    }
    for (int r = 0; r < 3; ++r)
    {
      out[r] = h[r] / h[3];
    }
  }

  // Slab test: the part [t0, t1] of origin + t * direction inside the bounds.
  bool ClipToBounds(const double o[3], const double d[3], double& t0, double& t1) const
  {
    for (int a = 0; a < 3; ++a)
    {
      const double lo = this->Bounds[2 * a], hi = this->Bounds[2 * a + 1];
      if (std::fabs(d[a]) < 1e-300)
      {
        if (o[a] < lo || o[a] > hi)
        {
          return false;
        }
        continue;
      }
      double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
      if (ta > tb)
      {
        std::swap(ta, tb);
      }
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    return t0 < t1;
  }

  void operator()(vtkIdType rowBegin, vtkIdType rowEnd)
  {
    const bool compositing = this->BlendMode == vtkVolumeRayCaster::COMPOSITE_BLEND ||
      this->BlendMode == vtkVolumeRayCaster::ABSORPTION_BLEND;
    vtkGenericCell* cell = this->Cells.Local();
    std::vector<double> weights(VTK_CELL_SIZE);
    std::vector<double> breakpoints;
    std::vector<double> values;
    for (vtkIdType j = rowBegin; j < rowEnd; ++j)
    {
      for (int i = 0; i < this->Width; ++i)
      {
        const vtkIdType pixel = i + j * static_cast<vtkIdType>(this->Width);
        const double x = 2.0 * (i + 0.5) / this->Width - 1.0;
        const double y = 2.0 * (j + 0.5) / this->Height - 1.0;
        double nearPoint[3], farPoint[3], direction[3];
        this->Unproject(x, y, -1.0, nearPoint);
        this->Unproject(x, y, 1.0, farPoint);
        double length = 0;
        for (int a = 0; a < 3; ++a)
        {
          direction[a] = farPoint[a] - nearPoint[a];
          length += direction[a] * direction[a];
        }
        length = std::sqrt(length);
        for (double& component : direction)
        {
          component /= length;
        }
        double t0 = 0.0, t1 = length;
        if (this->OpaqueDistance)
        {
          t1 = std::min(t1, this->OpaqueDistance->GetComponent(pixel, 0));
        }
        double color[3] = { 0, 0, 0 };
        double transmittance = 1.0;
        bool covered = false;
        SampledBlend blend(*this);
        if (this->ClipToBounds(nearPoint, direction, t0, t1))
        {
          // Split the ray where it crosses the boundary surface, so that no step straddles
          // the boundary and the midpoint rule stays second order everywhere.
          std::vector<double>& breaks = breakpoints;
          breaks.assign(1, t0);
          const double a[3] = { nearPoint[0] + t0 * direction[0], nearPoint[1] + t0 * direction[1],
            nearPoint[2] + t0 * direction[2] };
          const double b[3] = { nearPoint[0] + t1 * direction[0], nearPoint[1] + t1 * direction[1],
            nearPoint[2] + t1 * direction[2] };
          vtkPoints* crossings = this->Crossings.Local();
          vtkIdList* faces = this->CrossedFaces.Local();
          crossings->Reset();
          faces->Reset();
          this->SurfaceLocator->IntersectWithLine(
            a, b, 0.0, crossings, faces, this->SurfaceCells.Local());
          for (vtkIdType k = 0; k < crossings->GetNumberOfPoints(); ++k)
          {
            double x[3];
            crossings->GetPoint(k, x);
            const double t = (x[0] - nearPoint[0]) * direction[0] +
              (x[1] - nearPoint[1]) * direction[1] + (x[2] - nearPoint[2]) * direction[2];
            if (t > t0 && t < t1)
            {
              breaks.push_back(t);
            }
          }
          breaks.push_back(t1);
          std::sort(breaks.begin(), breaks.end());
          vtkIdType lastCell = -1;
          for (std::size_t piece = 0; piece + 1 < breaks.size() && transmittance > 1e-6; ++piece)
          {
            const double begin = breaks[piece], end = breaks[piece + 1];
            if (end - begin <= 0)
            {
              continue;
            }
            const int steps = static_cast<int>(std::ceil((end - begin) / this->Step));
            const double h = (end - begin) / steps;
            // The extreme modes also look just inside the ends of each piece, where the extreme
            // often lies (the field rising towards the boundary).
            const bool extreme = this->BlendMode == vtkVolumeRayCaster::MAXIMUM_INTENSITY_BLEND ||
              this->BlendMode == vtkVolumeRayCaster::MINIMUM_INTENSITY_BLEND;
            const int first = extreme ? -1 : 0, last = extreme ? steps + 1 : steps;
            for (int s = first; s < last && transmittance > 1e-6; ++s)
            {
              const double t =
                s < 0 ? begin + 1e-9 * h : (s == steps ? end - 1e-9 * h : begin + (s + 0.5) * h);
              double p[3] = { nearPoint[0] + t * direction[0], nearPoint[1] + t * direction[1],
                nearPoint[2] + t * direction[2] };
              double pcoords[3], closest[3], dist2;
              int subId;
              vtkIdType cellId = -1;
              // Most samples fall in the cell of the previous one: try it before the locator.
              if (lastCell >= 0)
              {
                this->Mesh->GetCell(lastCell, cell);
                if (cell->EvaluatePosition(p, closest, subId, pcoords, dist2, weights.data()) == 1)
                {
                  cellId = lastCell;
                }
              }
              if (cellId < 0)
              {
                cellId = this->Locator->FindCell(p, 0.0, cell, subId, pcoords, weights.data());
              }
              lastCell = cellId;
              if (cellId < 0)
              {
                continue;
              }
              covered = true;
              double scalar = 0;
              if (this->CellScalars)
              {
                scalar = this->ScalarOf(cellId);
              }
              else
              {
                for (vtkIdType k = 0; k < cell->GetNumberOfPoints(); ++k)
                {
                  scalar += weights[k] * this->ScalarOf(cell->GetPointId(k));
                }
              }
              if (!std::isfinite(scalar))
              {
                continue; // NaN and infinite scalars are transparent
              }
              if (!compositing)
              {
                blend.Sample(scalar, s < 0 || s == steps ? 0.0 : h);
                continue;
              }
              double tau = this->Opacity->GetValue(scalar) / this->UnitDistance;
              double gradient[3] = { 0.0, 0.0, 0.0 };
              const uvr::ShadingSettings& shading = *this->Shading;
              if ((shading.Shade || shading.GradientOpacity) && !this->CellScalars)
              {
                // The cell's own derivatives at the sample (constant in a linear tet).
                const vtkIdType n = cell->GetNumberOfPoints();
                values.resize(static_cast<std::size_t>(n));
                for (vtkIdType k = 0; k < n; ++k)
                {
                  values[static_cast<std::size_t>(k)] = this->ScalarOf(cell->GetPointId(k));
                }
                cell->Derivatives(subId, pcoords, values.data(), 1, gradient);
              }
              if (shading.GradientOpacity)
              {
                tau *=
                  shading.GradientOpacityFunction.Evaluate(std::sqrt(gradient[0] * gradient[0] +
                    gradient[1] * gradient[1] + gradient[2] * gradient[2]));
              }
              if (tau <= 0)
              {
                continue;
              }
              double rgb[3] = { 0.0, 0.0, 0.0 };
              if (this->BlendMode != vtkVolumeRayCaster::ABSORPTION_BLEND)
              {
                this->Color->GetColor(scalar, rgb);
              }
              if (shading.Shade)
              {
                double a[3], b[3];
                uvr::ShadingFactors(shading, gradient, direction, a, b);
                for (int c = 0; c < 3; ++c)
                {
                  rgb[c] = a[c] * rgb[c] + b[c];
                }
              }
              const double alpha = 1.0 - std::exp(-tau * h);
              for (int c = 0; c < 3; ++c)
              {
                color[c] += transmittance * alpha * rgb[c];
              }
              transmittance *= 1.0 - alpha;
            }
          }
        }
        if (!compositing)
        {
          double rgba[4];
          blend.Result(rgba);
          std::copy(rgba, rgba + 3, color);
          transmittance = 1.0 - rgba[3];
        }
        for (int c = 0; c < 3; ++c)
        {
          this->RGB[3 * pixel + c] =
            static_cast<float>(color[c] + transmittance * this->Background[c]);
        }
        this->Alpha[pixel] = static_cast<float>(1.0 - transmittance);
        this->Coverage[pixel] = covered ? 1.0f : 0.0f;
      }
    }
  }
  void Initialize() {}
  void Reduce() {}
};

void SampledBlend::Sample(double scalar, double h)
{
  const MarchRows& m = this->March;
  const int mode = m.BlendMode;
  if (mode == vtkVolumeRayCaster::MAXIMUM_INTENSITY_BLEND ||
    mode == vtkVolumeRayCaster::MINIMUM_INTENSITY_BLEND)
  {
    const bool larger = mode == vtkVolumeRayCaster::MAXIMUM_INTENSITY_BLEND;
    if (!this->Hit || (larger ? scalar > this->Extreme : scalar < this->Extreme))
    {
      this->Extreme = scalar;
    }
    this->Hit = true;
    return;
  }
  this->Hit = true;
  const double width = m.ScalarRange[1] - m.ScalarRange[0];
  const double normalised = width > 0.0 ? (scalar - m.ScalarRange[0]) / width : 0.0;
  const double opacity = m.Opacity->GetValue(scalar);
  if (mode == vtkVolumeRayCaster::AVERAGE_INTENSITY_BLEND)
  {
    const double lo = std::min(m.AverageRange[0], m.AverageRange[1]);
    const double hi = std::max(m.AverageRange[0], m.AverageRange[1]);
    if (scalar >= lo && scalar <= hi)
    {
      this->Sum += opacity * normalised * h;
      this->Length += h;
    }
    return;
  }
  this->Sum += opacity / m.UnitDistance * normalised * h; // ADDITIVE_BLEND
}

void SampledBlend::Result(double rgba[4]) const
{
  const MarchRows& m = this->March;
  std::fill(rgba, rgba + 4, 0.0);
  if (!this->Hit)
  {
    return;
  }
  if (m.BlendMode == vtkVolumeRayCaster::MAXIMUM_INTENSITY_BLEND ||
    m.BlendMode == vtkVolumeRayCaster::MINIMUM_INTENSITY_BLEND)
  {
    const double a = std::min(1.0, std::max(0.0, m.Opacity->GetValue(this->Extreme)));
    m.Color->GetColor(this->Extreme, rgba);
    for (int c = 0; c < 3; ++c)
    {
      rgba[c] *= a;
    }
    rgba[3] = a;
    return;
  }
  double grey = this->Sum;
  if (m.BlendMode == vtkVolumeRayCaster::AVERAGE_INTENSITY_BLEND)
  {
    if (!(this->Length > 0.0))
    {
      return;
    }
    grey /= this->Length;
  }
  grey = std::min(1.0, std::max(0.0, grey));
  rgba[0] = rgba[1] = rgba[2] = grey;
  rgba[3] = 1.0;
}
}

bool vtkMarchedVolumeReference::RenderImage(
  vtkDataArray* scalars, bool cellScalars, float* rgbOut, float* alphaOut)
{
  vtkNew<vtkStaticCellLocator> locator;
  locator->SetDataSet(this->Input);
  locator->BuildLocator();
  vtkNew<vtkGeometryFilter> boundary;
  boundary->SetInputData(this->Input);
  boundary->Update();
  vtkNew<vtkStaticCellLocator> surfaceLocator;
  surfaceLocator->SetDataSet(boundary->GetOutput());
  surfaceLocator->BuildLocator();

  const int width = this->Size[0], height = this->Size[1];
  vtkNew<vtkMatrix4x4> ndcToWorld;
  ndcToWorld->DeepCopy(this->Camera->GetCompositeProjectionTransformMatrix(
    static_cast<double>(width) / height, -1.0, 1.0));
  ndcToWorld->Invert();
  const vtkIdType pixels = static_cast<vtkIdType>(width) * height;
  vtkNew<vtkFloatArray> coverage;
  coverage->SetName("Coverage");
  coverage->SetNumberOfTuples(pixels);
  this->Output->GetPointData()->AddArray(coverage);

  vtkDataArray* opaque = nullptr;
  if (!this->GetOpaqueDistanceValues(opaque))
  {
    return false;
  }

  MarchRows march;
  march.Mesh = this->Input;
  march.Locator = locator;
  march.SurfaceLocator = surfaceLocator;
  march.Scalars = scalars;
  march.CellScalars = cellScalars;
  march.ScalarOf = [this, scalars](vtkIdType id) { return this->ScalarValue(scalars, id); };
  march.Color = this->VolumeProperty->GetRGBTransferFunction(0);
  march.Opacity = this->VolumeProperty->GetScalarOpacity(0);
  march.UnitDistance = this->VolumeProperty->GetScalarOpacityUnitDistance(0);
  march.BlendMode = this->BlendMode;
  const uvr::ShadingSettings shading =
    uvr::ConvertShading(this->VolumeProperty, this->Lights, this->Camera);
  march.Shading = &shading;
  std::copy(this->DrawnScalarRange, this->DrawnScalarRange + 2, march.ScalarRange);
  std::copy(this->AverageIPScalarRange, this->AverageIPScalarRange + 2, march.AverageRange);
  this->Input->GetBounds(march.Bounds);
  const double diagonal = std::sqrt(std::pow(march.Bounds[1] - march.Bounds[0], 2) +
    std::pow(march.Bounds[3] - march.Bounds[2], 2) +
    std::pow(march.Bounds[5] - march.Bounds[4], 2));
  march.Step = diagonal / this->StepsPerDiagonal;
  std::copy(this->Background, this->Background + 3, march.Background);
  march.Width = width;
  march.Height = height;
  march.NDCToWorld = &ndcToWorld->GetData()[0];
  march.OpaqueDistance = opaque;
  march.RGB = rgbOut;
  march.Alpha = alphaOut;
  march.Coverage = coverage->GetPointer(0);
  // The transfer functions build their internal state lazily: do it before threads read them.
  double unused[3];
  march.Color->GetColor(0.0, unused);
  march.Opacity->GetValue(0.0);
  // Also the mesh's lazily built links and cell types, read by GetCell from every thread.
  vtkNew<vtkGenericCell> warm;
  this->Input->GetCell(0, warm);

  this->ForInBands(height, [&](vtkIdType begin, vtkIdType end) { march(begin, end); });
  return true;
}

void vtkMarchedVolumeReference::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "StepsPerDiagonal: " << this->StepsPerDiagonal << "\n";
}
