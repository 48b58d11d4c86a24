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
 * Opaque geometry: OpaqueDistance (see vtkVolumeRayCaster).
 */
#ifndef vtkMarchedVolumeReference_h
#define vtkMarchedVolumeReference_h

#include "uvrRenderingModule.h"
#include "vtkVolumeRayCaster.h"

class UVRRENDERING_EXPORT vtkMarchedVolumeReference : public vtkVolumeRayCaster
{
public:
  static vtkMarchedVolumeReference* New();
  vtkTypeMacro(vtkMarchedVolumeReference, vtkVolumeRayCaster);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Steps along the bounding-box diagonal; the step is diagonal / this. Default 1000.
  vtkSetClampMacro(StepsPerDiagonal, int, 1, 1000000);
  vtkGetMacro(StepsPerDiagonal, int);
  ///@}

protected:
  vtkMarchedVolumeReference();
  ~vtkMarchedVolumeReference() override;

  bool RenderImage(vtkDataArray* scalars, bool cellScalars, float* rgb, float* alpha) override;

  int StepsPerDiagonal = 1000;

private:
  vtkMarchedVolumeReference(const vtkMarchedVolumeReference&) = delete;
  void operator=(const vtkMarchedVolumeReference&) = delete;
};

#endif
