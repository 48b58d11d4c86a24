#include "vtkCellWalkRayCaster.h"

#include "uvrCellWalkRayCaster.h"
#include "uvrVTKBlend.h"
#include "uvrVTKCellWalk.h"
#include "uvrVTKShading.h"
#include "uvrVTKTransferFunction.h"
#include "uvrVTKVolumeInput.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkLightCollection.h"
#include "vtkObjectFactory.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkCellWalkRayCaster);

// Kept between renders: the mesh, its adjacency and scalars, and the kernel set up over them.
struct vtkCellWalkRayCaster::Internals
{
  uvr::VTKVolumeInput Input;
  uvr::VTKCellWalk Walk;
};

vtkCellWalkRayCaster::vtkCellWalkRayCaster()
  : Impl(std::make_unique<Internals>())
{
}

vtkCellWalkRayCaster::~vtkCellWalkRayCaster() = default;

bool vtkCellWalkRayCaster::RenderImage(
  vtkDataArray* scalars, bool cellScalars, float* rgb, float* alpha)
{
  Internals& impl = *this->Impl;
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
  uvr::BlendSettings blend;
  if (!this->GetBlendSettings(blend))
  {
    return false;
  }
  const uvr::ShadingSettings shading =
    uvr::ConvertShading(this->VolumeProperty, this->Lights, this->Camera);
  const bool native = !this->SplitCells && !shading.Shade && !shading.GradientOpacity &&
    uvr::NativeWalkApplies(this->Input);
  this->LastRenderNative = native;
  this->AdjacencyBuildTime = 0.0;
  if (native)
  {
    std::string error;
    if (!impl.Walk.SetNativeInput(vtkUnstructuredGrid::SafeDownCast(this->Input), scalars,
          cellScalars, this->DrawnComponent, nullptr, error))
    {
      vtkErrorMacro(<< error);
      return false;
    }
  }
  else
  {
    if (!impl.Input.UpdateMesh(this->Input, true))
    {
      vtkErrorMacro(<< impl.Input.GetError());
      return false;
    }
    if (impl.Input.GetMesh().View().NumberOfTets == 0 && this->Input->GetNumberOfCells() > 0)
    {
      vtkErrorMacro("The input's " << this->Input->GetNumberOfCells()
                                   << " cells include no 3D cell to render.");
      return false;
    }
    this->AdjacencyBuildTime = impl.Input.GetMesh().GetAdjacencyBuildTime();
    if (!impl.Input.GetWarnings().empty())
    {
      vtkWarningMacro(<< impl.Input.GetWarnings());
    }
    if (!impl.Input.UpdateScalars(scalars, cellScalars, this->DrawnComponent))
    {
      vtkErrorMacro(<< impl.Input.GetError());
      return false;
    }
    impl.Walk.SetInput(impl.Input);
  }
  uvr::VTKCellWalk::FrameSettings settings;
  settings.TF = &tf;
  settings.Blend = blend;
  settings.Integration = this->IntegrationMode == AVERAGED ? uvr::IntegrationMode::Averaged
                                                           : uvr::IntegrationMode::Exact;
  std::copy(this->Background, this->Background + 3, settings.Background);
  settings.TerminationAlpha = this->TerminationOpacity;
  settings.NativeTolerance = this->NativeTolerance;
  settings.Shading = &shading;
  impl.Walk.SetFrameSettings(settings);

  const int width = this->Size[0], height = this->Size[1];
  std::string message;
  if (!impl.Walk.SetCamera(this->Camera, width, height, message))
  {
    vtkErrorMacro(<< message);
    return false;
  }

  vtkDataArray* opaque = nullptr;
  if (!this->GetOpaqueDistanceValues(opaque))
  {
    return false;
  }
  impl.Walk.SetFarLimitsFromNearPlaneDistances(opaque);
  std::vector<float> image(4 * static_cast<std::size_t>(width) * height);
  const uvr::RayCastStats total = impl.Walk.Render(image.data(),
    [this](vtkIdType count, const std::function<void(vtkIdType, vtkIdType)>& body)
    { this->ForInBands(count, body); });
  this->WalkMemorySize = static_cast<vtkIdType>(
    impl.Walk.GetKernelMemorySize() + (native ? 0 : impl.Input.GetMemorySize()));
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
  os << indent << "IntegrationMode: " << (this->IntegrationMode == EXACT ? "Exact" : "Averaged")
     << "\n";
  os << indent << "TerminationOpacity: " << this->TerminationOpacity << "\n";
  os << indent << "NumberOfRays: " << this->NumberOfRays << "\n";
  os << indent << "NumberOfSteps: " << this->NumberOfSteps << "\n";
  os << indent << "NumberOfDeadEnds: " << this->NumberOfDeadEnds << "\n";
  os << indent << "NumberOfGuardHits: " << this->NumberOfGuardHits << "\n";
  os << indent << "AdjacencyBuildTime: " << this->AdjacencyBuildTime << "\n";
  os << indent << "SplitCells: " << this->SplitCells << "\n";
  os << indent << "NativeTolerance: " << this->NativeTolerance << "\n";
  os << indent << "LastRenderNative: " << this->LastRenderNative << "\n";
  os << indent << "WalkMemorySize: " << this->WalkMemorySize << "\n";
}
