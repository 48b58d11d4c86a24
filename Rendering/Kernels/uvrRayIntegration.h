// uvrRayIntegration: emission-absorption integration of one ray segment through a piecewise-linear
// transfer function, the compositing rule, and the Psi table that a GPU path uploads as a texture.
//
// Optical model (Max 1995): I = integral of c(t) tau(t) exp(-integral_0^t tau) dt, alpha = 1 -
// exp(-integral tau); colour times attenuation is the emission (VTK's convention). Along a segment
// the scalar varies linearly from sFront to sBack.
//
// Exact mode: the segment is split where the scalar crosses a transfer-function node; on each piece
// colour and tau are linear in t and, integrating by parts (Moreland and Angel 2004),
//   I = c_f (1 - Psi) + c_b (Psi - zeta),  zeta = exp(-D (tau_f + tau_b) / 2),
//   Psi(a, b) = integral_0^1 exp(-(a u + (b - a) u^2 / 2)) du,  a = tau_f D, b = tau_b D.
// Psi is evaluated in closed form (see uvrRayIntegration.cxx): erfcx for b > a, Dawson's function
// for b < a, a moment series when |b - a| is tiny; absolute error well below 1e-9 for all a, b >=
// 0. Averaged mode is the classic first-order thick-vertex model (mean colour, mean tau), without
// node splits.
#ifndef uvrRayIntegration_h
#define uvrRayIntegration_h

#include "uvrTransferFunction.h"

#include <cstddef>
#include <vector>

namespace uvr
{
/// Premultiplied colour and opacity.
struct RGBA
{
  double R = 0.0;
  double G = 0.0;
  double B = 0.0;
  double A = 0.0;
};

enum class IntegrationMode
{
  Exact,
  Averaged
};

/// Psi(a, b) for a, b >= 0 (negative arguments are treated as 0). Psi(0,0) = 1; Psi -> 1/a when a
/// is large.
double Psi(double a, double b);

/// Dawson's function F(x) = exp(-x^2) integral_0^x exp(t^2) dt; exposed for tests.
double Dawson(double x);
/// exp(x^2) erfc(x); exposed for tests.
double Erfcx(double x);

/// One piece along which colour and tau are linear in distance; depthOut (if given) receives the
/// optical depth.
RGBA IntegrateLinearPiece(
  const TFValue& front, const TFValue& back, double length, double* depthOut = nullptr);

/// The segment's premultiplied RGBA. length <= 0 gives zero.
RGBA IntegrateSegment(const TransferFunction& tf, double sFront, double sBack, double length,
  IntegrationMode mode = IntegrationMode::Exact);

/// As IntegrateSegment, also returning the segment's optical depth (alpha = 1 - exp(-depth));
/// callers that composite many segments can sum depths instead of alphas to keep precision for thin
/// segments.
RGBA IntegrateSegment(const TransferFunction& tf, double sFront, double sBack, double length,
  IntegrationMode mode, double& depth);

/// The transfer-function interval of the previous segment along one ray: consecutive segments
/// mostly stay in one interval, so the search for the nodes inside a segment is skipped. Start each
/// ray with a default-constructed hint.
struct IntervalHint
{
  std::ptrdiff_t Interval = -2; ///< -2: none yet
};

/// IntegrateSegment(tf, sFront, sBack, length, mode), the same result to the last bit, reading and
/// updating `hint`.
RGBA IntegrateSegment(const TransferFunction& tf, double sFront, double sBack, double length,
  IntegrationMode mode, IntervalHint& hint);

/// dst = dst + (1 - dst.A) * src: src lies behind dst.
inline void CompositeFrontToBack(RGBA& dst, const RGBA& src)
{
  const double t = 1.0 - dst.A;
  dst.R += t * src.R;
  dst.G += t * src.G;
  dst.B += t * src.B;
  dst.A += t * src.A;
}

/// gamma = x / (1 + x): maps an optical depth in [0, inf) to [0, 1) for table look-up.
inline double GammaFromDepth(double x)
{
  return x / (1.0 + x);
}
inline double DepthFromGamma(double g)
{
  return g / (1.0 - g);
}

/// Psi sampled on a size x size grid of texel centres gamma_i = (i + 0.5) / size, so that a texture
/// with linear filtering and clamp-to-edge read at (gamma_f, gamma_b) reproduces Lookup(). Texels
/// are stored row-major with gamma_b selecting the row: Texels()[iBack * size + iFront] (GL: s =
/// gamma_f, t = gamma_b).
class PsiTable
{
public:
  explicit PsiTable(int size = 512);

  int GetSize() const { return this->Size; }
  const std::vector<float>& GetTexels() const { return this->Texels; }

  static double TexelGamma(int i, int size) { return (i + 0.5) / size; }
  /// The value stored at texel (iFront, iBack) of a table of the given size.
  static float TexelValue(int iFront, int iBack, int size);

  /// Bilinear look-up with clamping, as the GPU's sampler does it.
  double Lookup(double gammaFront, double gammaBack) const;

private:
  int Size = 0;
  std::vector<float> Texels;
};
}

#endif
