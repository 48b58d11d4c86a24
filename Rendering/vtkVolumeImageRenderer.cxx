#include "vtkVolumeImageRenderer.h"

#include "uvrSMPScope.h"
#include "uvrVTKScalars.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSMPTools.h"
#include "vtkTimerLog.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

vtkVolumeImageRenderer::vtkVolumeImageRenderer() = default;
vtkVolumeImageRenderer::~vtkVolumeImageRenderer() = default;

void vtkVolumeImageRenderer::SetInputData(vtkDataSet* input)
{
  this->Input = input;
  this->Modified();
}
vtkDataSet* vtkVolumeImageRenderer::GetInput()
{
  return this->Input;
}
void vtkVolumeImageRenderer::SetVolumeProperty(vtkVolumeProperty* property)
{
  this->VolumeProperty = property;
  this->Modified();
}
vtkVolumeProperty* vtkVolumeImageRenderer::GetVolumeProperty()
{
  return this->VolumeProperty;
}
void vtkVolumeImageRenderer::SetCamera(vtkCamera* camera)
{
  this->Camera = camera;
  this->Modified();
}
vtkCamera* vtkVolumeImageRenderer::GetCamera()
{
  return this->Camera;
}
void vtkVolumeImageRenderer::SetOpaqueDistance(vtkImageData* distances)
{
  if (this->OpaqueDistance != distances)
  {
    this->OpaqueDistance = distances;
    this->Modified();
  }
}

vtkImageData* vtkVolumeImageRenderer::GetOpaqueDistance()
{
  return this->OpaqueDistance;
}

bool vtkVolumeImageRenderer::GetOpaqueDistanceValues(vtkDataArray*& values)
{
  values = nullptr;
  if (!this->OpaqueDistance)
  {
    return true;
  }
  values = this->OpaqueDistance->GetPointData()->GetScalars();
  const vtkIdType pixels = static_cast<vtkIdType>(this->Size[0]) * this->Size[1];
  if (!values || values->GetNumberOfTuples() != pixels || values->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro("OpaqueDistance must hold one value per pixel ("
      << this->Size[0] << " x " << this->Size[1] << ") in its point scalars.");
    values = nullptr;
    return false;
  }
  return true;
}

vtkImageData* vtkVolumeImageRenderer::GetOutput()
{
  return this->Output;
}

double vtkVolumeImageRenderer::ScalarValue(vtkDataArray* scalars, vtkIdType id) const
{
  return uvr::ScalarAt(scalars, id, this->ArrayComponent);
}

bool vtkVolumeImageRenderer::Render()
{
  bool ok = false;
  this->LastNumberOfThreads = uvr::RunOnAllCores([&] { ok = this->RenderOnCores(); });
  return ok;
}

bool vtkVolumeImageRenderer::RenderOnCores()
{
  if (!this->Input || this->Input->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("No input, or an input with no cells.");
    return false;
  }
  if (!this->VolumeProperty || !this->Camera)
  {
    vtkErrorMacro("A volume property and a camera are required.");
    return false;
  }
  if (this->Size[0] < 1 || this->Size[1] < 1)
  {
    vtkErrorMacro("Size must be at least 1 x 1, not " << this->Size[0] << " x " << this->Size[1]);
    return false;
  }
  if (this->VolumeProperty->GetScalarOpacityUnitDistance(0) <= 0)
  {
    vtkErrorMacro("ScalarOpacityUnitDistance must be positive.");
    return false;
  }
  vtkDataArray* scalars = nullptr;
  bool cellScalars = false;
  vtkPointData* pd = this->Input->GetPointData();
  vtkCellData* cd = this->Input->GetCellData();
  if (!this->ArrayName.empty())
  {
    scalars = pd->GetArray(this->ArrayName.c_str());
    if (!scalars)
    {
      scalars = cd->GetArray(this->ArrayName.c_str());
      cellScalars = scalars != nullptr;
    }
  }
  else
  {
    scalars = pd->GetScalars();
    if (!scalars)
    {
      scalars = cd->GetScalars();
      cellScalars = scalars != nullptr;
    }
  }
  if (!scalars)
  {
    vtkErrorMacro("No scalar array "
      << (this->ArrayName.empty() ? "(no active scalars)" : this->ArrayName) << " on the input.");
    return false;
  }
  if (this->ArrayComponent >= scalars->GetNumberOfComponents())
  {
    vtkErrorMacro("Array '" << (scalars->GetName() ? scalars->GetName() : "")
                            << "' has no component " << this->ArrayComponent << ".");
    return false;
  }

  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  vtkNew<vtkImageData> image;
  image->SetDimensions(this->Size[0], this->Size[1], 1);
  const vtkIdType pixels = static_cast<vtkIdType>(this->Size[0]) * this->Size[1];
  vtkNew<vtkFloatArray> rgb;
  rgb->SetName("RGB");
  rgb->SetNumberOfComponents(3);
  rgb->SetNumberOfTuples(pixels);
  vtkNew<vtkFloatArray> alpha;
  alpha->SetName("Alpha");
  alpha->SetNumberOfTuples(pixels);
  image->GetPointData()->SetScalars(rgb);
  image->GetPointData()->AddArray(alpha);
  this->Output = image;
  this->InvokeEvent(vtkCommand::StartEvent);
  this->ReportProgress(0.0);
  const bool ok = this->RenderImage(scalars, cellScalars, rgb->GetPointer(0), alpha->GetPointer(0));
  if (ok)
  {
    this->ReportProgress(1.0);
  }
  this->InvokeEvent(vtkCommand::EndEvent);
  timer->StopTimer();
  this->LastRenderTime = timer->GetElapsedTime();
  return ok;
}

void vtkVolumeImageRenderer::ReportProgress(double fraction)
{
  this->Progress = fraction;
  this->InvokeEvent(vtkCommand::ProgressEvent, &fraction);
}

void vtkVolumeImageRenderer::ForInBands(
  vtkIdType count, const std::function<void(vtkIdType, vtkIdType)>& body)
{
  // Events only from this thread, between bands: up to 20 of them, each at least 8 items a
  // thread, so that the threads stay balanced within a band.
  constexpr vtkIdType kBands = 20;
  const vtkIdType perThread = 8 * std::max(1, vtkSMPTools::GetEstimatedNumberOfThreads());
  const vtkIdType band = std::max<vtkIdType>(perThread, (count + kBands - 1) / kBands);
  for (vtkIdType begin = 0; begin < count; begin += band)
  {
    const vtkIdType end = std::min(count, begin + band);
    vtkSMPTools::For(begin, end, 1, [&](vtkIdType b, vtkIdType e) { body(b, e); });
    if (end < count)
    {
      this->ReportProgress(static_cast<double>(end) / static_cast<double>(count));
    }
  }
}

void vtkVolumeImageRenderer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Input: " << this->Input.Get() << "\n";
  os << indent << "VolumeProperty: " << this->VolumeProperty.Get() << "\n";
  os << indent << "Camera: " << this->Camera.Get() << "\n";
  os << indent << "Size: " << this->Size[0] << " x " << this->Size[1] << "\n";
  os << indent << "Background: " << this->Background[0] << ", " << this->Background[1] << ", "
     << this->Background[2] << "\n";
  os << indent << "ArrayName: " << this->ArrayName << "\n";
  os << indent << "ArrayComponent: " << this->ArrayComponent << "\n";
  os << indent << "OpaqueDistance: " << this->OpaqueDistance.Get() << "\n";
  os << indent << "LastRenderTime: " << this->LastRenderTime << "\n";
  os << indent << "LastNumberOfThreads: " << this->LastNumberOfThreads << "\n";
  os << indent << "Progress: " << this->Progress << "\n";
}
