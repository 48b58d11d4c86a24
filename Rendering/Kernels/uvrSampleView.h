// uvrSampleView: the pixel rays of one frame, in model coordinates, for the image-space exact
// visibility order (uvrImageSpaceOrder.h) and the brute-force ray check
// (uvrVisibilityOrderCheck.h). Plain data: the VTK layer fills it from a camera, a model
// transform and a viewport size.
#ifndef uvrSampleView_h
#define uvrSampleView_h

namespace uvr
{
/// ModelToNDC maps model coordinates to normalized device coordinates: row-major, column
/// vectors, [x y z w]^T = M [px py pz 1]^T, visible where -1 <= x/w, y/w <= 1 (what VTK's
/// vtkCamera::GetCompositeProjectionTransformMatrix times the model matrix gives).
/// Pixel (i, j), 0 <= i < Width, 0 <= j < Height, has its centre at NDC
/// ((2 i + 1) / Width - 1, (2 j + 1) / Height - 1); its ray passes through that centre.
/// ViewPoint is what the MPVO face tests use: the eye (perspective) or the direction of
/// projection (Parallel). Perspective rays start at the eye; parallel rays are whole lines.
struct SampleView
{
  double ModelToNDC[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  int Width = 512;
  int Height = 512;
  bool Parallel = false;
  double ViewPoint[3] = { 0.0, 0.0, 0.0 };
};

/// A ray o + t d, t >= TMin, d of unit length (so t is a distance in model units).
struct Ray
{
  double Origin[3];
  double Direction[3];
  double TMin;
};

/// The rays of a SampleView. Throws std::invalid_argument for a singular matrix, a size
/// below 1 or a zero direction of projection.
class PixelRays
{
public:
  explicit PixelRays(const SampleView& view);
  /// The ray through pixel coordinates (x, y): pixel (i, j)'s centre is (i + 0.5, j + 0.5).
  void At(double x, double y, Ray& ray) const;
  /// Pixel coordinates of a model point; false when it lies on or behind the eye plane.
  bool Project(const double p[3], double& x, double& y) const;
  const SampleView& View() const { return this->Samples; }

private:
  SampleView Samples;
  double Inverse[16];
  double Direction[3]; // unit direction of projection (parallel)
};
}

#endif
