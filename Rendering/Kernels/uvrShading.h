// uvrShading: lighting of a linear tetrahedron's ray segment and gradient-magnitude opacity, both
// exact: in a linear tet the scalar's gradient g is constant, so within it the normal and with it
// every lighting factor is constant along the ray.
//
// Model (VTK's volume shading, Phong, per directional light k with unit direction L_k towards the
// light and colour C_k, two-sided): with n = g / |g| turned to face L_k, d_k = n . L_k and the
// reflection r_k = 2 d_k n - L_k, the emitted colour is
//   c'(s) = c(s) (Ambient + Diffuse sum_k C_k d_k) + Specular sum_k C_k max(0, r_k .
//   v)^SpecularPower
// with v the unit vector from the sample towards the eye (minus the ray's direction). Where g = 0
// only the ambient term remains. c' is linear in c, so the segment's integral is
// I' = a I + b A for the unshaded integral I and opacity A (a, b per colour channel).
// Gradient opacity: the attenuation is multiplied by f(|g|), constant in the tet, which is the same
// as integrating the segment over f(|g|) times its length (the colour depends on the scalar only).
#ifndef uvrShading_h
#define uvrShading_h

#include "uvrRayIntegration.h"

#include <vector>

namespace uvr
{
struct Light
{
  double Direction[3] = { 0.0, 0.0, 1.0 }; ///< unit, towards the light
  double Color[3] = { 1.0, 1.0, 1.0 };     ///< colour times intensity
};

/// A piecewise-linear function of one variable, clamped to its end values outside its nodes
/// (vtkPiecewiseFunction's default); empty evaluates to 1.
struct PiecewiseLinear
{
  std::vector<double> X;
  std::vector<double> Y;
  double Evaluate(double x) const;
};

struct ShadingSettings
{
  bool Shade = false;
  double Ambient = 1.0;
  double Diffuse = 0.0;
  double Specular = 0.0;
  double SpecularPower = 1.0;
  std::vector<Light> Lights;
  bool GradientOpacity = false;
  PiecewiseLinear GradientOpacityFunction; ///< of |g|
};

/// The gradient of the linear function taking values s[k] at points p[k] (3 doubles each) of a
/// tetrahedron; false (g = 0) for a degenerate one.
bool TetGradient(const double* const p[4], const double s[4], double g[3]);

/// The factors a (multiplies the unshaded colour) and b (added, times opacity) of a segment with
/// gradient g seen along the unit ray direction d.
void ShadingFactors(
  const ShadingSettings& shading, const double g[3], const double d[3], double a[3], double b[3]);

/// rgba (the unshaded, premultiplied integral) shaded: I' = a I + b A.
inline void ApplyShading(RGBA& rgba, const double a[3], const double b[3])
{
  rgba.R = a[0] * rgba.R + b[0] * rgba.A;
  rgba.G = a[1] * rgba.G + b[1] * rgba.A;
  rgba.B = a[2] * rgba.B + b[2] * rgba.A;
}
}

#endif
