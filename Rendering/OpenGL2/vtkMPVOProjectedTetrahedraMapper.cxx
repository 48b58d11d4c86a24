#include "vtkMPVOProjectedTetrahedraMapper.h"

#include "vtkMPVOVisibilitySort.h"

#include "uvrCellWalkRayCaster.h"
#include "uvrMPVOSort.h"
#include "uvrOpenGLTetDrawer.h"
#include "uvrOpenGLVolumeCompositor.h"
#include "uvrOpenGLVolumeFrame.h"
#include "uvrSMPScope.h"
#include "uvrVTKBlend.h"
#include "uvrVTKCellWalk.h"
#include "uvrVTKScalars.h"
#include "uvrVTKShading.h"
#include "uvrVTKTransferFunction.h"
#include "uvrVTKVolumeInput.h"

#include "vtkCamera.h"
#include "vtkDataArray.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLError.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkRenderer.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkMPVOProjectedTetrahedraMapper);

// SortMode's values are the kernel's modes.
static_assert(int(vtkMPVOProjectedTetrahedraMapper::MPVO) == int(uvr::MPVOSort::MPVO) &&
    int(vtkMPVOProjectedTetrahedraMapper::MPVONC) == int(uvr::MPVOSort::MPVONC) &&
    int(vtkMPVOProjectedTetrahedraMapper::MPVONC_DEFER_BOUNDARY) ==
      int(uvr::MPVOSort::MPVONCDeferBoundary) &&
    int(vtkMPVOProjectedTetrahedraMapper::IMAGE_SPACE_EXACT) == int(uvr::MPVOSort::ImageSpaceExact),
  "sort modes");
static_assert(
  int(vtkMPVOProjectedTetrahedraMapper::COMPOSITE_BLEND) == int(uvr::BlendMode::Composite) &&
    int(vtkMPVOProjectedTetrahedraMapper::MAXIMUM_INTENSITY_BLEND) ==
      int(uvr::BlendMode::MaximumIntensity) &&
    int(vtkMPVOProjectedTetrahedraMapper::MINIMUM_INTENSITY_BLEND) ==
      int(uvr::BlendMode::MinimumIntensity) &&
    int(vtkMPVOProjectedTetrahedraMapper::AVERAGE_INTENSITY_BLEND) ==
      int(uvr::BlendMode::AverageIntensity) &&
    int(vtkMPVOProjectedTetrahedraMapper::ADDITIVE_BLEND) == int(uvr::BlendMode::Additive) &&
    int(vtkMPVOProjectedTetrahedraMapper::ABSORPTION_BLEND) == int(uvr::BlendMode::Absorption),
  "blend modes");
static_assert(vtkMPVOProjectedTetrahedraMapper::COMPONENT_FROM_TRANSFER_FUNCTION ==
    uvr::kComponentFromTransferFunction,
  "one value for 'the colour transfer function's component'");

namespace
{
bool IsSoftwareRendererName(const std::string& name)
{
  std::string lower = name;
  std::transform(
    lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower.find("llvmpipe") != std::string::npos ||
    lower.find("softpipe") != std::string::npos || lower.find("swrast") != std::string::npos;
}
}

struct vtkMPVOProjectedTetrahedraMapper::Internals
{
  uvr::VTKVolumeInput Input;
  uvr::OpenGLTetDrawer Drawer;
  uvr::VTKCellWalk Walk;
  std::vector<float> CPUImage;
  uvr::OpenGLVolumeCompositor Compositor;
  vtkOpenGLRenderWindow* Context = nullptr;
  // Backend choice: the context's GL_RENDERER, read once; -1 until read.
  int SoftwareRenderer = -1;
  std::string RendererString;
  bool WarnedTextureBuffer = false;
  bool WarnedDepth = false;
  bool WarnedShadingBackend = false;
  uvr::BlendSettings Blend;     ///< this frame's
  uvr::ShadingSettings Shading; ///< this frame's
  // The native walk's frame (the CPU backend over the input's own cells): its scalars.
  bool Native = false;
  vtkDataArray* NativeScalars = nullptr;
  bool NativeCellScalars = false;
  int NativeComponent = 0;
  double NativeRange[2] = { 0.0, 1.0 };

  bool IsSoftwareRenderer()
  {
    if (this->SoftwareRenderer < 0)
    {
      const GLubyte* name = glGetString(GL_RENDERER);
      this->RendererString = name ? reinterpret_cast<const char*>(name) : "";
      this->SoftwareRenderer = IsSoftwareRendererName(this->RendererString) ? 1 : 0;
    }
    return this->SoftwareRenderer == 1;
  }

  void Release(vtkWindow* window)
  {
    this->Drawer.ReleaseGraphicsResources(window);
    this->Compositor.ReleaseGraphicsResources(window);
    this->SoftwareRenderer = -1;
    this->Context = nullptr;
  }
};

vtkMPVOProjectedTetrahedraMapper::vtkMPVOProjectedTetrahedraMapper()
  : Impl(std::make_unique<Internals>())
{
}

vtkMPVOProjectedTetrahedraMapper::~vtkMPVOProjectedTetrahedraMapper()
{
  this->ReleaseGraphicsResources(nullptr);
}

void vtkMPVOProjectedTetrahedraMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Impl->Release(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

bool vtkMPVOProjectedTetrahedraMapper::UpdateInput(vtkVolumeProperty* property)
{
  uvr::VTKVolumeInput& input = this->Impl->Input;
  auto* grid = vtkUnstructuredGrid::SafeDownCast(this->GetInput());
  if (!grid)
  {
    vtkErrorMacro("The input is a "
      << (this->GetInput() ? this->GetInput()->GetClassName() : "null")
      << ", not a vtkUnstructuredGrid of tetrahedra.");
    return false;
  }
  if (this->Impl->Native)
  {
    return this->UpdateNativeInput(grid, property);
  }
  // Hexahedra, wedges, polyhedra...: split crack-free once, and again only when the input changes.
  const bool meshOk = input.UpdateMesh(grid, true);
  this->AdjacencyBuildTime = input.GetMesh().GetAdjacencyBuildTime();
  this->SplitTime = input.GetSplitTime();
  if (!input.GetSplitReport().empty())
  {
    vtkDebugMacro(<< "Split the non-tetrahedral input: " << input.GetSplitReport());
  }
  if (!meshOk)
  {
    vtkErrorMacro(<< input.GetError());
    return false;
  }
  if (!input.GetWarnings().empty())
  {
    vtkWarningMacro(<< input.GetWarnings());
  }

  bool cellScalars = false;
  int component = 0;
  vtkDataArray* scalars =
    this->SelectScalars(input.GetTetrahedra(), property, cellScalars, component);
  if (!scalars)
  {
    return false;
  }
  if (!input.UpdateScalars(scalars, cellScalars, component))
  {
    vtkErrorMacro(<< input.GetError());
    return false;
  }
  return true;
}

vtkDataArray* vtkMPVOProjectedTetrahedraMapper::SelectScalars(
  vtkDataSet* data, vtkVolumeProperty* property, bool& cellScalars, int& component)
{
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    data, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("No scalars to render: the input has no scalars"
      << (this->ArrayName ? std::string(" and no array named '") + this->ArrayName + "'"
                          : std::string())
      << ".");
    return nullptr;
  }
  if (cellFlag == 2)
  {
    vtkErrorMacro("The scalars '" << (scalars->GetName() ? scalars->GetName() : "")
                                  << "' are field data; this mapper needs point or cell data.");
    return nullptr;
  }
  component = uvr::EffectiveComponent(this->ScalarComponent, property);
  this->LastScalarComponent = component;
  if (component >= scalars->GetNumberOfComponents())
  {
    vtkErrorMacro("Component " << component << " does not exist: the array '"
                               << (scalars->GetName() ? scalars->GetName() : "") << "' has "
                               << scalars->GetNumberOfComponents() << " components.");
    return nullptr;
  }
  cellScalars = cellFlag == 1;
  return scalars;
}

bool vtkMPVOProjectedTetrahedraMapper::UpdateNativeInput(
  vtkUnstructuredGrid* grid, vtkVolumeProperty* property)
{
  Internals& impl = *this->Impl;
  this->AdjacencyBuildTime = 0.0;
  this->SplitTime = 0.0;
  vtkDataArray* scalars =
    this->SelectScalars(grid, property, impl.NativeCellScalars, impl.NativeComponent);
  if (!scalars)
  {
    return false;
  }
  impl.NativeScalars = scalars;
  uvr::FiniteScalarRange(scalars, impl.NativeComponent, impl.NativeRange);
  return true;
}

const char* vtkMPVOProjectedTetrahedraMapper::GetOpenGLRenderer()
{
  return this->Impl->RendererString.c_str();
}

int vtkMPVOProjectedTetrahedraMapper::ResolveBackend()
{
  Internals& impl = *this->Impl;
  const bool software = impl.IsSoftwareRenderer();
  if (impl.Native)
  {
    return CPU;
  }
  if ((impl.Shading.Shade || impl.Shading.GradientOpacity) &&
    !uvr::OpenGLTetDrawer::CanShade(impl.Shading))
  {
    if (this->Backend == OPENGL && !impl.WarnedShadingBackend)
    {
      vtkWarningMacro("The OpenGL backend takes at most "
        << uvr::OpenGLTetDrawer::MaxLights << " lights and "
        << uvr::OpenGLTetDrawer::MaxGradientOpacityNodes
        << " gradient opacity nodes: the volume is drawn by the CPU backend.");
      impl.WarnedShadingBackend = true;
    }
    return CPU;
  }
  if (this->Backend != AUTO)
  {
    return this->Backend;
  }
  // On a software OpenGL, rasterizing millions of fragments is slower than casting rays.
  if (software)
  {
    return CPU;
  }
  // A mesh the OpenGL backend cannot hold (its buffer textures) goes to the CPU backend.
  const uvr::TetMeshView mesh = impl.Input.GetMesh().View();
  if (!impl.Drawer.FitsTextureBuffers(mesh))
  {
    if (!impl.WarnedTextureBuffer)
    {
      vtkWarningMacro("The mesh (" << mesh.NumberOfPoints << " points, " << mesh.NumberOfTets
                                   << " tets) exceeds this OpenGL's texture buffer size ("
                                   << impl.Drawer.GetMaxTextureBufferSize()
                                   << "): rendering with the CPU backend.");
      impl.WarnedTextureBuffer = true;
    }
    return CPU;
  }
  return OPENGL;
}

void vtkMPVOProjectedTetrahedraMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  this->LastNumberOfThreads = uvr::RunOnAllCores([&] { this->RenderFrame(renderer, volume); });
}

void vtkMPVOProjectedTetrahedraMapper::RenderFrame(vtkRenderer* renderer, vtkVolume* volume)
{
  vtkOpenGLClearErrorMacro();
  this->NumberOfTetsDrawn = 0;
  this->SortTime = this->DrawTime = this->SubmitTime = 0.0;
  this->LastUploadBytes = 0;
  this->LastFrameUsedOpaqueDepth = false;
  Internals& impl = *this->Impl;
  auto* renWin = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!renWin)
  {
    vtkErrorMacro("This mapper needs an OpenGL render window (vtkOpenGLRenderWindow).");
    return;
  }
  if (!this->GetInput() || this->GetInput()->GetNumberOfCells() == 0 ||
    this->GetInput()->GetNumberOfPoints() == 0)
  {
    return;
  }
  vtkVolumeProperty* property = volume->GetProperty();
  if (impl.Context && impl.Context != renWin)
  {
    impl.Release(impl.Context);
  }
  impl.Context = renWin;
  // The CPU backend walks voxels, hexahedra, wedges and pyramids as they are (no split), unless
  // asked to split or to shade (the native walk does not shade).
  impl.Shading = uvr::ConvertShading(property, renderer->GetLights(), renderer->GetActiveCamera());
  impl.Native = !this->SplitCells && !impl.Shading.Shade && !impl.Shading.GradientOpacity &&
    (this->Backend == CPU || (this->Backend == AUTO && impl.IsSoftwareRenderer())) &&
    uvr::NativeWalkApplies(this->GetInput());
  this->LastRenderNative = impl.Native;
  if (!this->UpdateInput(property))
  {
    return;
  }
  uvr::OpenGLVolumeFrame frame;
  if (!property || !uvr::ConvertTransferFunction(property, frame.TF))
  {
    vtkErrorMacro("The volume property has no colour or no opacity transfer function.");
    return;
  }
  if (frame.TF.GetNumberOfNodes() == 0)
  {
    return;
  }
  std::string blendError;
  if (!uvr::ConvertBlendMode(this->BlendMode, this->AverageIPScalarRange,
        impl.Native ? impl.NativeRange : impl.Input.GetScalarRange(),
        property->GetScalarOpacityUnitDistance(0), impl.Blend, blendError))
  {
    vtkErrorMacro(<< blendError);
    return;
  }
  if (impl.Blend.Mode == uvr::BlendMode::Absorption)
  {
    frame.TF = uvr::AbsorptionOnly(frame.TF); // both backends: attenuation, no emission
  }
  int originX = 0, originY = 0;
  renderer->GetTiledSizeAndOrigin(&frame.Width, &frame.Height, &originX, &originY);
  if (frame.Width < 1 || frame.Height < 1)
  {
    return;
  }
  const int backend = this->ResolveBackend();
  this->LastBackend = backend;
  this->LastImageSampleDistance = backend == CPU ? this->AdjustImageSampleDistance(volume) : 1.0f;
  this->LastRayCastTime = 0.0;

  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();
  frame.Window = renWin;
  frame.State = renWin->GetState();
  frame.Camera = renderer->GetActiveCamera();
  volume->GetModelToWorldMatrix(frame.ModelToWorld);
  // The aspect of the tile drawn, as vtkOpenGLCamera does (not the transposed GL form).
  double aspect[2] = { 1.0, 1.0 };
  renderer->ComputeAspect();
  renderer->GetAspect(aspect);
  frame.Aspect = aspect[0] / aspect[1];
  frame.Projection = frame.Camera->GetProjectionTransformMatrix(frame.Aspect, -1.0, 1.0);
  frame.State->vtkglGetIntegerv(GL_VIEWPORT, frame.Viewport);
  std::string message;
  if (!impl.Compositor.ReadOpaqueDepth(frame, message) && !impl.WarnedDepth)
  {
    vtkWarningMacro(<< message);
    impl.WarnedDepth = true;
  }
  this->LastFrameUsedOpaqueDepth = !frame.OpaqueDepth.empty();

  {
    vtkOpenGLState::ScopedglEnableDisable blendSaver(frame.State, GL_BLEND);
    vtkOpenGLState::ScopedglEnableDisable depthSaver(frame.State, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglEnableDisable cullSaver(frame.State, GL_CULL_FACE);
    vtkOpenGLState::ScopedglEnableDisable scissorSaver(frame.State, GL_SCISSOR_TEST);
    vtkOpenGLState::ScopedglBlendFuncSeparate blendFuncSaver(frame.State);
    vtkOpenGLState::ScopedglClearColor clearSaver(frame.State);
    vtkOpenGLState::ScopedglDepthMask depthMaskSaver(frame.State);
    vtkTextureObject* image = backend == CPU ? this->RenderCPU(frame) : this->RenderOpenGL(frame);
    frame.State->vtkglViewport(
      frame.Viewport[0], frame.Viewport[1], frame.Viewport[2], frame.Viewport[3]);
    if (image && !impl.Compositor.Composite(frame, image, message))
    {
      vtkErrorMacro(<< message);
    }
  }
  timer->StopTimer();
  this->TimeToDraw = timer->GetElapsedTime();
  this->DrawTime = this->TimeToDraw - this->SortTime;
  vtkOpenGLCheckErrorMacro("failed after Render");
}

float vtkMPVOProjectedTetrahedraMapper::AdjustImageSampleDistance(vtkVolume* volume)
{
  // As vtkUnstructuredGridVolumeRayCastMapper: the rays cost ~ 1 / distance^2, so scaling the
  // distance by sqrt(their last time / the time they may take) aims the next frame at the
  // allotted time. The rest of the frame (depth read-back, upload, compositing) does not shrink
  // with the rays: it is taken off the allotment first.
  if (this->AutoAdjustSampleDistances)
  {
    // 80% of the allotment: the window's own work in the frame (clearing, swapping, other props)
    // is not in the volume's measured time.
    const double allotted = 0.8 * volume->GetAllocatedRenderTime();
    if (this->TimeToDraw > 0.0 && allotted > 0.0)
    {
      double scale = std::sqrt(this->TimeToDraw / allotted); // VTK's rule, for a frame without rays
      if (this->LastRayCastTime > 0.0)
      {
        const double forRays = allotted - std::max(0.0, this->TimeToDraw - this->LastRayCastTime);
        scale = forRays > 0.0 ? std::sqrt(this->LastRayCastTime / forRays) : 1e30;
      }
      this->ImageSampleDistance = static_cast<float>(
        std::min<double>(this->MaximumImageSampleDistance, this->ImageSampleDistance * scale));
    }
    this->ImageSampleDistance = std::min(this->MaximumImageSampleDistance,
      std::max(this->MinimumImageSampleDistance, this->ImageSampleDistance));
  }
  return std::max(1.0f, this->ImageSampleDistance);
}

vtkTextureObject* vtkMPVOProjectedTetrahedraMapper::RenderOpenGL(uvr::OpenGLVolumeFrame& frame)
{
  Internals& impl = *this->Impl;
  uvr::OpenGLTetDrawer::Settings settings;
  settings.SortMode = static_cast<uvr::MPVOSort::Mode>(this->SortMode);
  settings.ShirleyTuchman = this->ProjectionMethod == SHIRLEY_TUCHMAN;
  settings.Averaged = this->IntegrationMode == AVERAGED;
  settings.BatchSize = this->BatchSize;
  settings.Blend = impl.Blend;
  settings.Shading = impl.Shading;
  uvr::OpenGLTetDrawer::Stats stats;
  std::string error, warning;
  vtkTextureObject* image = impl.Drawer.Draw(frame, impl.Input, settings, stats, error, warning);
  if (error.empty() && !uvr::IsCompositing(impl.Blend.Mode) &&
    impl.Drawer.ResolveBlend(frame, frame.TF, impl.Blend, impl.CPUImage))
  {
    image = impl.Compositor.UploadImage(frame, impl.CPUImage.data(), frame.Width, frame.Height);
  }
  this->SortTime = stats.SortTime;
  this->SubmitTime = stats.SubmitTime;
  this->NumberOfCycleBreaks = stats.CycleBreaks;
  this->NumberOfTetsDrawn = stats.TetsDrawn;
  this->LastUploadBytes = stats.UploadBytes;
  if (!warning.empty())
  {
    vtkWarningMacro(<< warning);
  }
  if (!error.empty())
  {
    vtkErrorMacro(<< error);
    return nullptr;
  }
  if (image)
  {
    this->LastProjectionMethod = stats.ShirleyTuchman ? SHIRLEY_TUCHMAN : BACK_FACES;
  }
  return image;
}

vtkTextureObject* vtkMPVOProjectedTetrahedraMapper::RenderCPU(uvr::OpenGLVolumeFrame& frame)
{
  Internals& impl = *this->Impl;
  const uvr::IntegrationMode integration = this->IntegrationMode == AVERAGED
    ? uvr::IntegrationMode::Averaged
    : uvr::IntegrationMode::Exact;
  if (impl.Native)
  {
    std::string error;
    if (!impl.Walk.SetNativeInput(vtkUnstructuredGrid::SafeDownCast(this->GetInput()),
          impl.NativeScalars, impl.NativeCellScalars, impl.NativeComponent,
          frame.ModelToWorld->GetData(), error))
    {
      vtkErrorMacro(<< error);
      return nullptr;
    }
  }
  else
  {
    impl.Walk.SetInput(impl.Input, frame.ModelToWorld->GetData());
    // The walk still crosses fully transparent tets but skips their integration.
    impl.Walk.GetCaster().SetTetVisibility(impl.Input.GetVisibility(frame.TF).data());
  }
  uvr::VTKCellWalk::FrameSettings settings; // the image is the premultiplied volume: background 0
  settings.TF = &frame.TF;
  settings.Blend = impl.Blend;
  settings.Integration = integration;
  settings.TerminationAlpha = 0.999;
  settings.NativeTolerance = this->NativeTolerance;
  settings.Shading = &impl.Shading;
  impl.Walk.SetFrameSettings(settings);
  // One ray per pixel at distance 1 (the exact image); fewer at a larger distance, over the same
  // view (the window's aspect), composited with bilinear filtering.
  const float distance = this->LastImageSampleDistance;
  int width = frame.Width, height = frame.Height;
  if (distance > 1.0f)
  {
    width = std::max(1, static_cast<int>(std::lround(frame.Width / distance)));
    height = std::max(1, static_cast<int>(std::lround(frame.Height / distance)));
  }
  std::string message;
  if (!impl.Walk.SetCamera(frame.Camera, width, height, message, frame.Aspect))
  {
    vtkErrorMacro(<< message);
    return nullptr;
  }
  impl.Walk.SetFarLimitsFromViewDepths(
    frame.OpaqueDepth.empty() ? nullptr : frame.OpaqueDepth.data(), frame.Width, frame.Height);
  impl.CPUImage.resize(4 * static_cast<std::size_t>(width) * height);
  vtkNew<vtkTimerLog> rays;
  rays->StartTimer();
  impl.Walk.Render(impl.CPUImage.data());
  rays->StopTimer();
  this->LastRayCastTime = rays->GetElapsedTime();
  impl.Walk.SetFarLimitsFromViewDepths(nullptr);
  this->NumberOfTetsDrawn =
    impl.Native ? this->GetInput()->GetNumberOfCells() : impl.Input.GetNumberOfFiniteTets();
  vtkTextureObject* image = impl.Compositor.UploadImage(frame, impl.CPUImage.data(), width, height);
  if (!image)
  {
    vtkErrorMacro("Cannot upload the ray-cast image as a floating-point texture.");
  }
  return image;
}

void vtkMPVOProjectedTetrahedraMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "IntegrationMode: " << (this->IntegrationMode == EXACT ? "Exact" : "Averaged")
     << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
  os << indent << "LastScalarComponent: " << this->LastScalarComponent << "\n";
  os << indent << "BlendMode: " << this->BlendMode << "\n";
  os << indent << "SplitCells: " << this->SplitCells << "\n";
  os << indent << "NativeTolerance: " << this->NativeTolerance << "\n";
  os << indent << "LastRenderNative: " << this->LastRenderNative << "\n";
  os << indent << "AverageIPScalarRange: " << this->AverageIPScalarRange[0] << ", "
     << this->AverageIPScalarRange[1] << "\n";
  os << indent << "LastNumberOfThreads: " << this->LastNumberOfThreads << "\n";
  os << indent << "SortMode: " << vtkMPVOVisibilitySort::GetSortModeName(this->SortMode) << "\n";
  os << indent << "BatchSize: " << this->BatchSize << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "LastImageSampleDistance: " << this->LastImageSampleDistance << "\n";
  os << indent << "TimeToDraw: " << this->TimeToDraw << "\n";
  const char* projectionMethods[2] = { "BackFaces", "ShirleyTuchman" };
  os << indent << "ProjectionMethod: " << projectionMethods[this->ProjectionMethod] << "\n";
  os << indent << "LastProjectionMethod: " << projectionMethods[this->LastProjectionMethod] << "\n";
  const char* backends[3] = { "Auto", "OpenGL", "CPU" };
  os << indent << "Backend: " << backends[this->Backend] << "\n";
  os << indent << "LastBackend: " << backends[this->LastBackend] << "\n";
  os << indent << "OpenGLRenderer: " << this->Impl->RendererString << "\n";
  os << indent << "LastFrameUsedOpaqueDepth: " << this->LastFrameUsedOpaqueDepth << "\n";
  os << indent << "AdjacencyBuildTime: " << this->AdjacencyBuildTime << "\n";
  os << indent << "SplitTime: " << this->SplitTime << "\n";
  os << indent << "SortTime: " << this->SortTime << "\n";
  os << indent << "DrawTime: " << this->DrawTime << "\n";
  os << indent << "SubmitTime: " << this->SubmitTime << "\n";
  os << indent << "LastUploadBytes: " << this->LastUploadBytes << "\n";
  os << indent << "NumberOfCycleBreaks: " << this->NumberOfCycleBreaks << "\n";
  os << indent << "NumberOfTetsDrawn: " << this->NumberOfTetsDrawn << "\n";
}
