/**
 * @class   vtkVolumeImageRenderer
 * @brief   Base of UVR's CPU renderers: an image of an unstructured volume, no render window.
 *
 * Holds what every CPU renderer of UVR needs: the mesh, the volume property,
 * the camera, the image size, the background and the scalar array; Render()
 * checks them and calls the subclass. Output: a vtkImageData of Size with
 * point scalars "RGB" (float, composited over Background) and "Alpha" (the
 * volume's accumulated opacity); row 0 is the bottom row, as VTK reads back a
 * render window. No OpenGL and no X server are involved, so these renderers
 * run with no display at all.
 *
 * Opaque geometry: SetOpaqueDistance gives per-pixel distances along each ray,
 * from its start on the near plane, at which an opaque surface stops it
 * (VTK_DOUBLE_MAX, +inf or NaN where there is none); the volume is integrated
 * exactly up to there, as a ray caster draws a volume around opaque props.
 *
 * Subclasses: vtkMarchedVolumeReference (the slow oracle), vtkCellWalkRayCaster (exact, fast).
 */
#ifndef vtkVolumeImageRenderer_h
#define vtkVolumeImageRenderer_h

#include "uvrRenderingModule.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <functional>

#include <string>

class vtkCamera;
class vtkDataArray;
class vtkDataSet;
class vtkImageData;
class vtkVolumeProperty;

class UVRRENDERING_EXPORT vtkVolumeImageRenderer : public vtkObject
{
public:
  vtkTypeMacro(vtkVolumeImageRenderer, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The mesh: any vtkDataSet with 3D cells (a subclass may ask for tetrahedra).
  void SetInputData(vtkDataSet* input);
  vtkDataSet* GetInput();

  void SetVolumeProperty(vtkVolumeProperty* property);
  vtkVolumeProperty* GetVolumeProperty();

  void SetCamera(vtkCamera* camera);
  vtkCamera* GetCamera();

  ///@{
  /// Image size in pixels. Default 128 x 128.
  vtkSetVector2Macro(Size, int);
  vtkGetVector2Macro(Size, int);
  ///@}

  ///@{
  /// Background colour the volume is composited over. Default white.
  vtkSetVector3Macro(Background, double);
  vtkGetVector3Macro(Background, double);
  ///@}

  ///@{
  /// The scalar array (point data first, then cell data); empty uses the active point scalars.
  vtkSetStdStringFromCharMacro(ArrayName);
  vtkGetCharFromStdStringMacro(ArrayName);
  ///@}

  ///@{
  /// Component of a multi-component array; -1 uses the magnitude (a one-component array its signed
  /// value, as in vtkMPVOProjectedTetrahedraMapper). Default 0.
  vtkSetMacro(ArrayComponent, int);
  vtkGetMacro(ArrayComponent, int);
  ///@}

  ///@{
  /// Per-pixel opaque distances (see the class comment): an image of Size with one-component point
  /// scalars, pixel (i, j) at tuple j * width + i. nullptr (the default): no opaque geometry.
  void SetOpaqueDistance(vtkImageData* distances);
  vtkImageData* GetOpaqueDistance();
  ///@}

  /// Render the image. Returns false, with an error message, on unusable input. Invokes
  /// StartEvent, ProgressEvent (call data: a double, the fraction of the image done, rising to
  /// 1; GetProgress says the same) between bands of the image, and EndEvent, all from the
  /// calling thread.
  bool Render();

  /// The fraction of the image the current or last Render() has done.
  vtkGetMacro(Progress, double);

  /// The image of the last successful Render().
  vtkImageData* GetOutput();

  /// Seconds the last Render() took.
  vtkGetMacro(LastRenderTime, double);

  /// Threads vtkSMPTools had for the last Render(). UVR uses every core by default: on VTK's
  /// default Sequential backend, with VTK_SMP_BACKEND_IN_USE unset, it renders on STDThread in a
  /// local scope (uvrSMPScope.h); any backend the user chose is used as it is.
  vtkGetMacro(LastNumberOfThreads, int);

protected:
  vtkVolumeImageRenderer();
  ~vtkVolumeImageRenderer() override;

  /// The subclass's work: fill rgb (3 floats a pixel) and alpha (1 a pixel) of the output.
  virtual bool RenderImage(vtkDataArray* scalars, bool cellScalars, float* rgb, float* alpha) = 0;

  /// Runs body(begin, end) over [0, count) with vtkSMPTools, in bands (5% of count each, or 8
  /// items a thread if that is more), and reports the progress after each band.
  void ForInBands(vtkIdType count, const std::function<void(vtkIdType, vtkIdType)>& body);

  /// Sets Progress and invokes ProgressEvent.
  void ReportProgress(double fraction);

  /// The OpaqueDistance values, checked against the image size; nullptr when none is set. False
  /// (with an error message) when one is set that does not hold one value per pixel.
  bool GetOpaqueDistanceValues(vtkDataArray*& values);

  /// A scalar value of the array at an id, honouring ArrayComponent.
  double ScalarValue(vtkDataArray* scalars, vtkIdType id) const;

  vtkSmartPointer<vtkDataSet> Input;
  vtkSmartPointer<vtkVolumeProperty> VolumeProperty;
  vtkSmartPointer<vtkCamera> Camera;
  vtkSmartPointer<vtkImageData> Output;
  vtkSmartPointer<vtkImageData> OpaqueDistance;
  int Size[2] = { 128, 128 };
  double Background[3] = { 1.0, 1.0, 1.0 };
  std::string ArrayName;
  int ArrayComponent = 0;
  double LastRenderTime = 0.0;
  double Progress = 0.0;
  int LastNumberOfThreads = 1;

private:
  bool RenderOnCores();
  vtkVolumeImageRenderer(const vtkVolumeImageRenderer&) = delete;
  void operator=(const vtkVolumeImageRenderer&) = delete;
};

#endif
