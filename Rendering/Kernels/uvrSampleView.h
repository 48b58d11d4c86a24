// uvrSampleView: the one description of a frame's view in the kernels: the pixel rays, in the
// coordinates of the mesh's points, for the cell walk (uvrCellWalkRayCaster.h), the image-space
// exact visibility order (uvrImageSpaceOrder.h) and the brute-force ray check
// (uvrVisibilityOrderCheck.h). Plain data: the VTK layer fills it from a camera's projection
// matrix (so off-axis frusta, window centres and view shears are what VTK draws), a model
// transform and a grid size.
#ifndef uvrSampleView_h
#define uvrSampleView_h

#include <optional>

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

/// The pixels (i, j), X0 <= i <= X1 and Y0 <= j <= Y1, whose centres a projected triangle may
/// cover.
struct PixelBox
{
  int X0 = 0;
  int X1 = -1;
  int Y0 = 0;
  int Y1 = -1;
};

/// What FaceFootprint finds.
enum class Footprint
{
  Outside,  ///< covers no pixel centre of the grid
  Box,      ///< the centres it may cover lie in the box
  Unbounded ///< cut by the eye's plane (perspective): any pixel's line may cross it
};

/// The rays of a SampleView. Throws std::invalid_argument for a singular matrix, a size
/// below 1 or a zero direction of projection.
class PixelRays
{
public:
  explicit PixelRays(const SampleView& view);
  /// The ray through pixel coordinates (x, y): pixel (i, j)'s centre is (i + 0.5, j + 0.5).
  void At(double x, double y, Ray& ray) const;
  /// The points where the line of pixel coordinates (x, y) meets the near (NDC z = -1) and far
  /// (z = +1) planes.
  void Segment(double x, double y, double nearPoint[3], double farPoint[3]) const;
  /// The line of pixel coordinates (x, y) as the walks take it: from the near plane (origin) along
  /// the unit direction, `length` to the far plane.
  void UnitRay(double x, double y, double origin[3], double direction[3], double& length) const;
  /// The distance along that line from the near plane to NDC depth z (a depth buffer's far limit).
  double DistanceOfDepth(double x, double y, double z) const;
  /// The point of pixel coordinates (x, y) at NDC depth z.
  void Unproject(double x, double y, double z, double point[3]) const;
  /// Pixel coordinates of a model point; false when it lies on or behind the eye plane.
  bool Project(const double p[3], double& x, double& y) const;
  /// The pixel centres whose lines (the whole line, also behind the eye) may cross the face of
  /// the n corners (a triangle, or a bilinear patch: either lies in its corners' hull): the box of
  /// their projections widened by a thousandth of a pixel for the rounding of the projection,
  /// clipped to the grid. The exact ray test then decides.
  Footprint FaceFootprint(const double* const* corners, int n, PixelBox& box) const;
  const SampleView& View() const { return this->Samples; }
  /// The rays of the view into `rays`; false (and `rays` empty) for an empty grid or a view the
  /// constructor refuses.
  static bool Make(const SampleView& view, std::optional<PixelRays>& rays);

private:
  SampleView Samples;
  double Inverse[16];
  double Direction[3]; // unit direction of projection (parallel)
};
}

#endif
