/**
 * @class   vtkVolumeImageComparison
 * @brief   The figures every UVR image test states: RMSE, PSNR and mean error of RGB.
 *
 * Compares the first three components of two images of equal size. Unsigned
 * char images are read as value / 255, floating-point images as they are, so
 * a reference of vtkMarchedVolumeReference and a render-window capture compare
 * directly. An optional mask (one value per pixel, for example the reference's
 * "Coverage" array) restricts the figures to the pixels where it is > 0.5: the
 * pixels the volume covers. PSNR is 10 log10(1 / MSE) with values in [0, 1],
 * the same as with 255 and 8-bit values; identical images give +infinity.
 */
#ifndef vtkVolumeImageComparison_h
#define vtkVolumeImageComparison_h

#include "uvrRenderingModule.h"
#include "vtkObject.h"

class vtkDataArray;
class vtkImageData;

class UVRRENDERING_EXPORT vtkVolumeImageComparison : public vtkObject
{
public:
  static vtkVolumeImageComparison* New();
  vtkTypeMacro(vtkVolumeImageComparison, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Mean squared error of RGB over the masked pixels; -1 with an error on mismatched input.
  static double ComputeMSE(vtkImageData* a, vtkImageData* b, vtkDataArray* mask = nullptr);
  static double ComputeRMSE(vtkImageData* a, vtkImageData* b, vtkDataArray* mask = nullptr);
  static double ComputePSNR(vtkImageData* a, vtkImageData* b, vtkDataArray* mask = nullptr);
  /// Mean of (b - a) over RGB and the masked pixels: negative when b is darker.
  static double ComputeMeanDifference(
    vtkImageData* a, vtkImageData* b, vtkDataArray* mask = nullptr);
  /// Largest |b - a| over RGB and the masked pixels.
  static double ComputeMaxDifference(
    vtkImageData* a, vtkImageData* b, vtkDataArray* mask = nullptr);
  /// Number of pixels the mask selects (all pixels without a mask).
  static vtkIdType CountMaskedPixels(vtkImageData* a, vtkDataArray* mask = nullptr);

protected:
  vtkVolumeImageComparison() = default;
  ~vtkVolumeImageComparison() override = default;

private:
  vtkVolumeImageComparison(const vtkVolumeImageComparison&) = delete;
  void operator=(const vtkVolumeImageComparison&) = delete;
};

#endif
