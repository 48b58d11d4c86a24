/**
 * @class   vtkVolumeRayCaster
 * @brief   Base of UVR's CPU ray casters: an image algorithm that draws an unstructured volume
 *          without a render window.
 *
 * Input (port 0): any vtkDataSet with 3D cells (a subclass may ask for tetrahedra), by
 * SetInputData or SetInputConnection. Output: a vtkImageData of Size with point scalars "RGB"
 * (float, composited over Background) and "Alpha" (the volume's accumulated opacity); row 0 is
 * the bottom row, as VTK reads back a render window. The volume property, the camera and the
 * opaque distances are parameters, not inputs: a change of any of them (or of its transfer
 * functions) makes the next Update draw again. Render() draws now, whatever changed. No OpenGL and
 * no X server are involved, so these run with no display at all.
 *
 * Opaque geometry: SetOpaqueDistance gives per-pixel distances along each ray, from its start on
 * the near plane, at which an opaque surface stops it (VTK_DOUBLE_MAX, +inf or NaN where there is
 * none); the volume is integrated exactly up to there, as a ray caster draws a volume around
 * opaque props.
 *
 * Subclasses: vtkMarchedVolumeReference (the slow oracle), vtkCellWalkRayCaster (exact, fast).
 */
#ifndef vtkVolumeRayCaster_h
#define vtkVolumeRayCaster_h

#include "uvrRenderingModule.h"
#include "vtkImageAlgorithm.h"
#include "vtkSmartPointer.h"

#include <functional>

#include <string>

class vtkCamera;
class vtkDataArray;
class vtkDataSet;
class vtkImageData;
class vtkLightCollection;
class vtkVolumeProperty;
namespace uvr
{
struct BlendSettings;
}

class UVRRENDERING_EXPORT vtkVolumeRayCaster : public vtkImageAlgorithm
{
public:
  vtkTypeMacro(vtkVolumeRayCaster, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void SetVolumeProperty(vtkVolumeProperty* property);
  vtkVolumeProperty* GetVolumeProperty();

  void SetCamera(vtkCamera* camera);
  vtkCamera* GetCamera();

  ///@{
  /// The lights of a shaded volume (vtkVolumeProperty ShadeOn): those switched on, as directional
  /// lights (a renderer's GetLights() can be given). nullptr (the default): a white headlight.
  void SetLights(vtkLightCollection* lights);
  vtkLightCollection* GetLights();
  ///@}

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
  /// value, as in vtkMPVOProjectedTetrahedraMapper); COMPONENT_FROM_TRANSFER_FUNCTION (-2, the
  /// default) follows the colour transfer function's VectorMode and VectorComponent, as VTK's
  /// projected tetrahedra and ParaView's "Color By" do (component 0 unless told otherwise).
  static constexpr int COMPONENT_FROM_TRANSFER_FUNCTION = -2;
  vtkSetClampMacro(ArrayComponent, int, -2, VTK_INT_MAX);
  vtkGetMacro(ArrayComponent, int);
  ///@}

  /// How the segments along a ray make its pixel: vtkVolumeMapper's values (0 to 4) and UVR's
  /// own absorption-only model. See uvrRayBlend.h for what each computes; all are exact on
  /// linear tetrahedra (vtkMarchedVolumeReference samples them).
  enum BlendModes
  {
    COMPOSITE_BLEND = 0,         ///< emission and absorption (the default)
    MAXIMUM_INTENSITY_BLEND = 1, ///< colour and opacity of the largest scalar on the ray
    MINIMUM_INTENSITY_BLEND = 2, ///< ... of the smallest
    AVERAGE_INTENSITY_BLEND = 3, ///< grey: opacity-weighted mean of the normalised scalar
    ADDITIVE_BLEND = 4,          ///< grey: integral of opacity times the normalised scalar
    ABSORPTION_BLEND = 16        ///< black particles: attenuation only, an X-ray-like image
  };

  ///@{
  /// The blend mode (BlendModes); an unknown value is refused by Render with a message.
  vtkSetMacro(BlendMode, int);
  vtkGetMacro(BlendMode, int);
  void SetBlendModeToComposite() { this->SetBlendMode(COMPOSITE_BLEND); }
  void SetBlendModeToMaximumIntensity() { this->SetBlendMode(MAXIMUM_INTENSITY_BLEND); }
  void SetBlendModeToMinimumIntensity() { this->SetBlendMode(MINIMUM_INTENSITY_BLEND); }
  void SetBlendModeToAverageIntensity() { this->SetBlendMode(AVERAGE_INTENSITY_BLEND); }
  void SetBlendModeToAdditive() { this->SetBlendMode(ADDITIVE_BLEND); }
  void SetBlendModeToAbsorption() { this->SetBlendMode(ABSORPTION_BLEND); }
  ///@}

  ///@{
  /// AVERAGE_INTENSITY_BLEND counts only the scalars in this range (inclusive), as
  /// vtkVolumeMapper's. Default: all of them.
  vtkSetVector2Macro(AverageIPScalarRange, double);
  vtkGetVectorMacro(AverageIPScalarRange, double, 2);
  ///@}

  ///@{
  /// Per-pixel opaque distances (see the class comment): an image of Size with one-component point
  /// scalars, pixel (i, j) at tuple j * width + i. nullptr (the default): no opaque geometry.
  void SetOpaqueDistance(vtkImageData* distances);
  vtkImageData* GetOpaqueDistance();
  ///@}

  /// Draws the image now (Modified, then Update). Returns false, with an error message, on
  /// unusable input. As every VTK algorithm it invokes StartEvent, ProgressEvent (call data: a
  /// double, the fraction of the image done, rising to 1; GetProgress says the same) between
  /// bands of the image, and EndEvent, all from the calling thread.
  bool Render();

  /// Whether the last execution drew an image (false: an error message said why).
  vtkGetMacro(LastRenderSucceeded, bool);

  /// Includes the volume property's, the camera's and the opaque distances' times.
  vtkMTimeType GetMTime() override;

  /// Seconds the last execution took.
  vtkGetMacro(LastRenderTime, double);

  /// Threads vtkSMPTools had for the last execution. UVR uses every core by default: on VTK's
  /// default Sequential backend, with VTK_SMP_BACKEND_IN_USE unset, it renders on STDThread in a
  /// local scope (uvrSMPScope.h); any backend the user chose is used as it is.
  vtkGetMacro(LastNumberOfThreads, int);

protected:
  vtkVolumeRayCaster();
  ~vtkVolumeRayCaster() override;

  /// The subclass's work: fill rgb (3 floats a pixel) and alpha (1 a pixel) of the output.
  virtual bool RenderImage(vtkDataArray* scalars, bool cellScalars, float* rgb, float* alpha) = 0;

  /// Runs body(begin, end) over [0, count) with vtkSMPTools, in bands (5% of count each, or 8
  /// items a thread if that is more), and reports the progress after each band.
  void ForInBands(vtkIdType count, const std::function<void(vtkIdType, vtkIdType)>& body);

  /// The OpaqueDistance values, checked against the image size; nullptr when none is set. False
  /// (with an error message) when one is set that does not hold one value per pixel.
  bool GetOpaqueDistanceValues(vtkDataArray*& values);

  /// The kernels' blend settings of this execution (BlendMode, AverageIPScalarRange,
  /// DrawnScalarRange, the unit distance); false, with an error message, for a mode not drawn.
  bool GetBlendSettings(uvr::BlendSettings& out);

  /// A scalar value of the array at an id, of DrawnComponent.
  double ScalarValue(vtkDataArray* scalars, vtkIdType id) const;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  // The input and output of the execution in progress (null outside it), for the subclasses.
  vtkDataSet* Input = nullptr;
  vtkImageData* Output = nullptr;
  vtkSmartPointer<vtkVolumeProperty> VolumeProperty;
  vtkSmartPointer<vtkCamera> Camera;
  vtkSmartPointer<vtkLightCollection> Lights;
  vtkSmartPointer<vtkImageData> OpaqueDistance;
  int Size[2] = { 128, 128 };
  double Background[3] = { 1.0, 1.0, 1.0 };
  std::string ArrayName;
  int ArrayComponent = COMPONENT_FROM_TRANSFER_FUNCTION;
  /// The component this execution draws (ArrayComponent resolved; set before RenderImage).
  int DrawnComponent = 0;
  int BlendMode = COMPOSITE_BLEND;
  double AverageIPScalarRange[2] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX };
  /// The finite range of the scalars being drawn (set before RenderImage): what the intensity
  /// blend modes normalise by.
  double DrawnScalarRange[2] = { 0.0, 1.0 };
  double LastRenderTime = 0.0;
  bool LastRenderSucceeded = false;
  int LastNumberOfThreads = 1;

private:
  bool RenderOnCores();
  vtkVolumeRayCaster(const vtkVolumeRayCaster&) = delete;
  void operator=(const vtkVolumeRayCaster&) = delete;
};

#endif
