// UVR::Rendering without OpenGL: the cell walk against the marched reference on the tornado,
// a scalar-only change picked up by the cached walk, a hexahedron walked as it is (against the
// reference, and the split further from it), and bad input refused with a message.
// Links UVR::Rendering and UVR::Filters only, so it also runs in a build with
// UVR_ENABLE_OPENGL=OFF.
#include "vtkCellWalkRayCaster.h"
#include "vtkMarchedVolumeReference.h"
#include "vtkTornadoSource.h"
#include "vtkVolumeImageComparison.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <cstdio>
#include <string>

namespace
{
int failures = 0;

void Check(bool condition, const std::string& what)
{
  std::printf("%s: %s\n", condition ? "ok" : "FAILED", what.c_str());
  failures += condition ? 0 : 1;
}

// Collects the error messages of one object.
struct ErrorLog
{
  std::string Messages;
  vtkNew<vtkCallbackCommand> Command;
  explicit ErrorLog(vtkObject* object)
  {
    this->Command->SetClientData(this);
    this->Command->SetCallback([](vtkObject*, unsigned long, void* self, void* message)
      { static_cast<ErrorLog*>(self)->Messages += static_cast<const char*>(message); });
    object->AddObserver(vtkCommand::ErrorEvent, this->Command);
  }
};

double CoveredPSNR(vtkImageData* reference, vtkImageData* image)
{
  return vtkVolumeImageComparison::ComputePSNR(
    reference, image, reference->GetPointData()->GetArray("Coverage"));
}
}

int main()
{
  vtkNew<vtkTornadoSource> tornado;
  tornado->Update();
  vtkUnstructuredGrid* grid = tornado->GetOutput();
  double range[2];
  grid->GetPointData()->GetScalars()->GetRange(range);

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.1, 0.2, 0.9);
  color->AddRGBPoint(range[1], 0.9, 0.3, 0.1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(range[1], 0.8);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(0.2);

  vtkNew<vtkCamera> camera;
  camera->SetFocalPoint(0.5, 0.5, 0.5);
  camera->SetPosition(2.2, 1.4, 2.6);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetClippingRange(0.5, 6.0);

  const int size[2] = { 40, 32 };
  vtkNew<vtkCellWalkRayCaster> walk;
  walk->SetInputData(grid);
  walk->SetVolumeProperty(property);
  walk->SetCamera(camera);
  walk->SetSize(size[0], size[1]);
  vtkNew<vtkMarchedVolumeReference> reference;
  reference->SetInputData(grid);
  reference->SetVolumeProperty(property);
  reference->SetCamera(camera);
  reference->SetSize(size[0], size[1]);
  reference->SetStepsPerDiagonal(2000);

  // 1. The exact walk agrees with the marched reference.
  Check(walk->Render() && reference->Render(), "both renderers render the tornado");
  const double psnr = CoveredPSNR(reference->GetOutput(), walk->GetOutput());
  std::printf("cell walk against the reference: %.1f dB over %lld covered pixels, %d threads\n",
    psnr,
    static_cast<long long>(vtkVolumeImageComparison::CountMaskedPixels(
      reference->GetOutput(), reference->GetOutput()->GetPointData()->GetArray("Coverage"))),
    walk->GetLastNumberOfThreads());
  Check(psnr >= 50.0, "cell walk within 50 dB of the reference");
  Check(walk->GetNumberOfDeadEnds() == 0, "no dead ends on a conforming mesh");
  vtkNew<vtkImageData> first;
  first->DeepCopy(walk->GetOutput());

  // 2. New values in the same array (a time step): the cached walk must see them.
  vtkDataArray* scalars = grid->GetPointData()->GetScalars();
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
  {
    scalars->SetTuple1(i, range[1] + range[0] - scalars->GetTuple1(i));
  }
  scalars->Modified();
  Check(walk->Render() && reference->Render(), "both renderers render the new scalars");
  Check(walk->GetAdjacencyBuildTime() == 0.0, "the adjacency is reused after a scalar-only change");
  Check(vtkVolumeImageComparison::ComputeMaxDifference(first, walk->GetOutput()) > 0.05,
    "the new scalars change the picture");
  Check(CoveredPSNR(reference->GetOutput(), walk->GetOutput()) >= 50.0,
    "the new picture within 50 dB of the reference");

  // 3. Bad input: refused with a message, no crash.
  {
    vtkNew<vtkUnstructuredGrid> empty;
    vtkNew<vtkCellWalkRayCaster> caster;
    ErrorLog log(caster);
    caster->SetInputData(empty);
    caster->SetVolumeProperty(property);
    caster->SetCamera(camera);
    const bool rendered = caster->Render();
    Check(!rendered && !log.Messages.empty(), "an empty grid is refused: " + log.Messages);
  }
  {
    vtkNew<vtkPoints> points;
    for (int k = 0; k < 8; ++k)
    {
      points->InsertNextPoint(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    }
    vtkNew<vtkUnstructuredGrid> hexahedron;
    hexahedron->SetPoints(points);
    const vtkIdType ids[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
    hexahedron->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
    // v = 4 x y + z: bilinear, which the hexahedron's trilinear interpolation holds exactly and
    // its split into tetrahedra does not.
    vtkNew<vtkFloatArray> values;
    values->SetName("v");
    for (int k = 0; k < 8; ++k)
    {
      values->InsertNextValue(static_cast<float>(4 * (k & 1) * ((k >> 1) & 1) + ((k >> 2) & 1)));
    }
    hexahedron->GetPointData()->SetScalars(values);
    vtkNew<vtkColorTransferFunction> colors;
    colors->AddRGBPoint(0.0, 0.1, 0.2, 0.9);
    colors->AddRGBPoint(5.0, 0.9, 0.3, 0.1);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0.0, 0.1);
    opacity->AddPoint(2.5, 2.0);
    opacity->AddPoint(5.0, 0.3);
    vtkNew<vtkVolumeProperty> cubeProperty;
    cubeProperty->SetColor(colors);
    cubeProperty->SetScalarOpacity(opacity);
    vtkNew<vtkCamera> cubeCamera;
    cubeCamera->SetFocalPoint(0.5, 0.5, 0.5);
    cubeCamera->SetPosition(3.0, 2.0, 4.0);
    cubeCamera->SetViewUp(0.0, 1.0, 0.0);
    cubeCamera->SetClippingRange(0.5, 20.0);
    vtkNew<vtkMarchedVolumeReference> cubeReference;
    vtkNew<vtkCellWalkRayCaster> native;
    vtkNew<vtkCellWalkRayCaster> split;
    split->SplitCellsOn();
    for (vtkVolumeRayCaster* r : { static_cast<vtkVolumeRayCaster*>(cubeReference.Get()),
           static_cast<vtkVolumeRayCaster*>(native.Get()),
           static_cast<vtkVolumeRayCaster*>(split.Get()) })
    {
      r->SetInputData(hexahedron);
      r->SetVolumeProperty(cubeProperty);
      r->SetCamera(cubeCamera);
      r->SetSize(64, 64);
      Check(r->Render(), std::string(r->GetClassName()) + " renders a hexahedron");
    }
    Check(native->GetLastRenderNative() && !split->GetLastRenderNative(),
      "the hexahedron is walked as it is, or split with SplitCells");
    const double nativeDB = vtkVolumeImageComparison::ComputePSNR(
      cubeReference->GetOutput(), native->GetOutput(), nullptr);
    const double splitDB = vtkVolumeImageComparison::ComputePSNR(
      cubeReference->GetOutput(), split->GetOutput(), nullptr);
    std::printf(
      "hexahedron: native %.1f dB, split %.1f dB against the reference\n", nativeDB, splitDB);
    Check(nativeDB >= 50.0, "the native walk matches the reference's trilinear field");
    Check(splitDB < nativeDB - 10.0, "the split's piecewise-linear field is further from it");
  }
  {
    // A grid without 3D cells.
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(0, 0, 0);
    points->InsertNextPoint(1, 0, 0);
    points->InsertNextPoint(0, 1, 0);
    vtkNew<vtkUnstructuredGrid> triangle;
    triangle->SetPoints(points);
    const vtkIdType ids[3] = { 0, 1, 2 };
    triangle->InsertNextCell(VTK_TRIANGLE, 3, ids);
    vtkNew<vtkFloatArray> values;
    values->SetName("v");
    for (int k = 0; k < 3; ++k)
    {
      values->InsertNextValue(static_cast<float>(k));
    }
    triangle->GetPointData()->SetScalars(values);
    vtkNew<vtkCellWalkRayCaster> caster;
    ErrorLog log(caster);
    caster->SetInputData(triangle);
    caster->SetVolumeProperty(property);
    caster->SetCamera(camera);
    const bool rendered = caster->Render();
    Check(!rendered && log.Messages.find("no 3D cell") != std::string::npos,
      "a grid of triangles is refused: " + log.Messages);
  }
  std::printf("%d failure(s)\n", failures);
  return failures == 0 ? 0 : 1;
}
