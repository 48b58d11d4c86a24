/**
 * @class   vtkMarchedVolumeReference
 * @brief   The obviously-correct, slow reference image of an unstructured volume.
 *
 * For every pixel, the ray from the near to the far clipping plane (unprojected
 * through the camera's own projection matrix, so perspective and parallel
 * views match VTK's renderer exactly) is marched in steps of
 * (bounding-box diagonal / StepsPerDiagonal). At the midpoint of each step the
 * sample is located with a vtkStaticCellLocator, the scalar interpolated with
 * the cell's own interpolation functions, classified with the volume
 * property's transfer functions evaluated directly (no tables), and composited
 * front to back under the emission-absorption model VTK's ray caster uses:
 * attenuation = opacity / ScalarOpacityUnitDistance, emission = colour x
 * attenuation. Samples outside every cell contribute nothing, so non-convex
 * meshes are right. It needs no OpenGL and no cleverness; it is the oracle of
 * the fidelity tests. Meant for small images (128 to 256 pixels).
 *
 * Output: a vtkImageData of Size, point scalars "RGB" (float, composited over
 * Background), and arrays "Alpha" (the volume's accumulated opacity) and
 * "Coverage" (1 where the ray met a cell). Row 0 is the bottom row, as VTK
 * reads back a render window.
 *
 * Optional OpaqueDistance: an image of per-pixel distances along the ray from
 * its near-plane start at which an opaque surface stops it (VTK_DOUBLE_MAX
 * where none).
 */
#ifndef vtkMarchedVolumeReference_h
#define vtkMarchedVolumeReference_h

#include "uvrRenderingModule.h"
#include "vtkObject.h"
#include "vtkSmartPointer.h"

#include <string>

class vtkCamera;
class vtkDataSet;
class vtkImageData;
class vtkVolumeProperty;

class UVRRENDERING_EXPORT vtkMarchedVolumeReference : public vtkObject
{
public:
  static vtkMarchedVolumeReference* New();
  vtkTypeMacro(vtkMarchedVolumeReference, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The mesh: any vtkDataSet with 3D cells.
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
  /// Steps along the bounding-box diagonal; the step is diagonal / this. Default 1000.
  vtkSetClampMacro(StepsPerDiagonal, int, 1, 1000000);
  vtkGetMacro(StepsPerDiagonal, int);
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
  /// Component of a multi-component array; -1 uses the magnitude. Default 0.
  vtkSetMacro(ArrayComponent, int);
  vtkGetMacro(ArrayComponent, int);
  ///@}

  /// Per-pixel distances where opaque geometry stops each ray (see the class comment); nullptr for none.
  void SetOpaqueDistance(vtkImageData* distances);

  /// March every ray. Returns false, with an error, on unusable input.
  bool Render();

  /// The image of the last Render().
  vtkImageData* GetOutput();

protected:
  vtkMarchedVolumeReference();
  ~vtkMarchedVolumeReference() override;

  vtkSmartPointer<vtkDataSet> Input;
  vtkSmartPointer<vtkVolumeProperty> VolumeProperty;
  vtkSmartPointer<vtkCamera> Camera;
  vtkSmartPointer<vtkImageData> OpaqueDistance;
  vtkSmartPointer<vtkImageData> Output;
  int Size[2] = { 128, 128 };
  int StepsPerDiagonal = 1000;
  double Background[3] = { 1.0, 1.0, 1.0 };
  std::string ArrayName;
  int ArrayComponent = 0;

private:
  vtkMarchedVolumeReference(const vtkMarchedVolumeReference&) = delete;
  void operator=(const vtkMarchedVolumeReference&) = delete;
};

#endif
