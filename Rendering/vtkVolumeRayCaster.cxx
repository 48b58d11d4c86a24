#include "vtkVolumeRayCaster.h"

#include "uvrSMPScope.h"
#include "uvrVTKBlend.h"
#include "uvrVTKScalars.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkLightCollection.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTimerLog.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>

static_assert(
  vtkVolumeRayCaster::COMPONENT_FROM_TRANSFER_FUNCTION == uvr::kComponentFromTransferFunction,
  "one value for 'the colour transfer function's component'");

vtkVolumeRayCaster::vtkVolumeRayCaster() = default;
vtkVolumeRayCaster::~vtkVolumeRayCaster() = default;

void vtkVolumeRayCaster::SetVolumeProperty(vtkVolumeProperty* property)
{
  this->VolumeProperty = property;
  this->Modified();
}
vtkVolumeProperty* vtkVolumeRayCaster::GetVolumeProperty()
{
  return this->VolumeProperty;
}
void vtkVolumeRayCaster::SetCamera(vtkCamera* camera)
{
  this->Camera = camera;
  this->Modified();
}
vtkCamera* vtkVolumeRayCaster::GetCamera()
{
  return this->Camera;
}
void vtkVolumeRayCaster::SetLights(vtkLightCollection* lights)
{
  this->Lights = lights;
  this->Modified();
}
vtkLightCollection* vtkVolumeRayCaster::GetLights()
{
  return this->Lights;
}
void vtkVolumeRayCaster::SetOpaqueDistance(vtkImageData* distances)
{
  if (this->OpaqueDistance != distances)
  {
    this->OpaqueDistance = distances;
    this->Modified();
  }
}

vtkImageData* vtkVolumeRayCaster::GetOpaqueDistance()
{
  return this->OpaqueDistance;
}

bool vtkVolumeRayCaster::GetOpaqueDistanceValues(vtkDataArray*& values)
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

vtkMTimeType vtkVolumeRayCaster::GetMTime()
{
  vtkMTimeType time = this->Superclass::GetMTime();
  for (vtkObject* parameter : { static_cast<vtkObject*>(this->VolumeProperty.Get()),
         static_cast<vtkObject*>(this->Camera.Get()), static_cast<vtkObject*>(this->Lights.Get()),
         static_cast<vtkObject*>(this->OpaqueDistance.Get()) })
  {
    if (parameter)
    {
      time = std::max(time, parameter->GetMTime());
    }
  }
  return time;
}

int vtkVolumeRayCaster::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  // Optional so that a missing input gets this class's own message.
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkVolumeRayCaster::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int extent[6] = { 0, std::max(this->Size[0], 1) - 1, 0, std::max(this->Size[1], 1) - 1, 0,
    0 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  const double origin[3] = { 0.0, 0.0, 0.0 }, spacing[3] = { 1.0, 1.0, 1.0 };
  outInfo->Set(vtkDataObject::ORIGIN(), origin, 3);
  outInfo->Set(vtkDataObject::SPACING(), spacing, 3);
  // Downstream imaging filters take their scalar type from here: "RGB", 3 floats a pixel.
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 3);
  return 1;
}

int vtkVolumeRayCaster::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  this->Input = vtkDataSet::GetData(inputVector[0], 0);
  this->Output = vtkImageData::GetData(outputVector, 0);
  this->Output->Initialize();
  bool ok = false;
  this->LastNumberOfThreads = uvr::RunOnAllCores([&] { ok = this->RenderOnCores(); });
  if (!ok)
  {
    this->Output->Initialize();
  }
  this->LastRenderSucceeded = ok;
  this->Input = nullptr;
  this->Output = nullptr;
  // A failure has said why in one message and left the image empty; returning 0 would add the
  // executive's dump of the request to it.
  return 1;
}

bool vtkVolumeRayCaster::GetBlendSettings(uvr::BlendSettings& out)
{
  std::string error;
  if (!uvr::ConvertBlendMode(this->BlendMode, this->AverageIPScalarRange, this->DrawnScalarRange,
        this->VolumeProperty->GetScalarOpacityUnitDistance(0), out, error))
  {
    vtkErrorMacro(<< error);
    return false;
  }
  return true;
}

double vtkVolumeRayCaster::ScalarValue(vtkDataArray* scalars, vtkIdType id) const
{
  return uvr::ScalarAt(scalars, id, this->DrawnComponent);
}

bool vtkVolumeRayCaster::Render()
{
  this->LastRenderSucceeded = false;
  this->Modified();
  this->Update();
  return this->LastRenderSucceeded;
}

bool vtkVolumeRayCaster::RenderOnCores()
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
  this->DrawnComponent = uvr::EffectiveComponent(this->ArrayComponent, this->VolumeProperty);
  if (this->DrawnComponent >= scalars->GetNumberOfComponents())
  {
    vtkErrorMacro("Array '" << (scalars->GetName() ? scalars->GetName() : "")
                            << "' has no component " << this->DrawnComponent << ".");
    return false;
  }

  uvr::FiniteScalarRange(scalars, this->DrawnComponent, this->DrawnScalarRange);
  uvr::BlendSettings blend;
  if (!this->GetBlendSettings(blend))
  {
    return false;
  }

  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  vtkImageData* image = this->Output;
  image->SetExtent(0, this->Size[0] - 1, 0, this->Size[1] - 1, 0, 0);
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
  // The executive reports the progress of 0 before and 1 after, and StartEvent and EndEvent.
  const bool ok = this->RenderImage(scalars, cellScalars, rgb->GetPointer(0), alpha->GetPointer(0));
  timer->StopTimer();
  this->LastRenderTime = timer->GetElapsedTime();
  return ok;
}

void vtkVolumeRayCaster::ForInBands(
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
      this->UpdateProgress(static_cast<double>(end) / static_cast<double>(count));
    }
  }
}

void vtkVolumeRayCaster::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "VolumeProperty: " << this->VolumeProperty.Get() << "\n";
  os << indent << "Camera: " << this->Camera.Get() << "\n";
  os << indent << "Lights: " << this->Lights.Get() << "\n";
  os << indent << "Size: " << this->Size[0] << " x " << this->Size[1] << "\n";
  os << indent << "Background: " << this->Background[0] << ", " << this->Background[1] << ", "
     << this->Background[2] << "\n";
  os << indent << "ArrayName: " << this->ArrayName << "\n";
  os << indent << "ArrayComponent: " << this->ArrayComponent << "\n";
  os << indent << "DrawnComponent: " << this->DrawnComponent << "\n";
  os << indent << "BlendMode: " << this->BlendMode << "\n";
  os << indent << "AverageIPScalarRange: " << this->AverageIPScalarRange[0] << ", "
     << this->AverageIPScalarRange[1] << "\n";
  os << indent << "OpaqueDistance: " << this->OpaqueDistance.Get() << "\n";
  os << indent << "LastRenderTime: " << this->LastRenderTime << "\n";
  os << indent << "LastNumberOfThreads: " << this->LastNumberOfThreads << "\n";
  os << indent << "LastRenderSucceeded: " << this->LastRenderSucceeded << "\n";
}
