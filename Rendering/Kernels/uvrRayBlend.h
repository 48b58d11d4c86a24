// uvrRayBlend: the blend modes other than emission-absorption compositing, as VTK's volume ray
// casters define them (vtkVolumeMapper::BlendModes, one component), made exact for a scalar that
// is linear along each ray segment, plus the absorption-only optical model.
//
// With o(s) the scalar opacity (tau(s) times OpacityUnitDistance) and n(s) = (s - lo) / (hi - lo)
// the scalar normalised by ScalarRange (VTK normalises by the array's finite range):
// - MaximumIntensity / MinimumIntensity: the colour and opacity of the largest / smallest scalar on
//   the ray, premultiplied (VTK's MIP and MinIP). Along a linear segment the extreme is at an end,
//   so it is exact. Opacity does not select the samples.
// - AverageIntensity: grey, opaque: the mean of o(s) n(s) over the length of the ray whose scalar
//   lies in AverageRange (inclusive), clamped to [0, 1] (VTK averages the same product over its
//   samples); transparent where no length is in range.
// - Additive: grey, opaque: the integral of tau(s) n(s) along the ray, clamped to [0, 1] (VTK sums
//   o(s) n(s) times the step over the unit distance); transparent where the ray misses the mesh.
// - Absorption: black particles, attenuation without emission (Max 1995): alpha = 1 - exp(-integral
//   of tau); the composite path with the colour set to zero (AbsorptionOnly).
// Average and Additive integrate o(s) n(s), a product of two linear functions between the
// transfer function's nodes, by Simpson's rule on each piece: exact for the quadratic.
#ifndef uvrRayBlend_h
#define uvrRayBlend_h

#include "uvrRayIntegration.h"
#include "uvrTransferFunction.h"

#include <limits>

namespace uvr
{
/// The values are vtkVolumeMapper's (0 to 4); Absorption is UVR's own.
enum class BlendMode
{
  Composite = 0,
  MaximumIntensity = 1,
  MinimumIntensity = 2,
  AverageIntensity = 3,
  Additive = 4,
  Absorption = 16
};

struct BlendSettings
{
  BlendMode Mode = BlendMode::Composite;
  double ScalarRange[2] = { 0.0, 1.0 }; ///< lo, hi of the normalisation n(s)
  double AverageRange[2] = { -std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity() };
  double OpacityUnitDistance = 1.0; ///< o(s) = tau(s) * this
};

/// Whether the mode composites emission and absorption in depth order (Composite, Absorption);
/// the others accumulate in any order and never terminate early.
inline bool IsCompositing(BlendMode mode)
{
  return mode == BlendMode::Composite || mode == BlendMode::Absorption;
}

/// The transfer function with its colours set to zero: Absorption's.
TransferFunction AbsorptionOnly(const TransferFunction& tf);

/// What a ray of an order-independent mode keeps of its segments: whether it met the mesh, the
/// extreme scalar (MaximumIntensity, MinimumIntensity), and the integral and the length in range
/// (AverageIntensity, Additive). The OpenGL backend accumulates the same per pixel by blending.
struct BlendAccumulation
{
  bool Hit = false;
  double Extreme = 0.0;
  double Integral = 0.0;
  double Length = 0.0;
};

/// The pixel's premultiplied RGBA for an accumulation.
RGBA ResolveBlend(
  const TransferFunction& tf, const BlendSettings& settings, const BlendAccumulation& acc);

/// One ray's accumulation for the order-independent modes (MaximumIntensity to Additive): Add each
/// segment of the ray (in any order), then Result().
class RayBlend
{
public:
  RayBlend(const TransferFunction& tf, const BlendSettings& settings)
    : TF(&tf)
    , Settings(&settings)
  {
  }
  /// A segment of the given length along which the scalar goes linearly from sFront to sBack.
  void Add(double sFront, double sBack, double length);
  /// The pixel's premultiplied RGBA.
  RGBA Result() const { return ResolveBlend(*this->TF, *this->Settings, this->Acc); }

private:
  /// The integral of o(s) n(s) (Average) or tau(s) n(s) (Additive) over the segment, and the
  /// length of it that lies in AverageRange (Average; the whole length otherwise).
  void Integrate(
    double sFront, double sBack, double length, double& integral, double& inRange) const;

  const TransferFunction* TF;
  const BlendSettings* Settings;
  BlendAccumulation Acc;
};
}

#endif
