// Lighting and gradient opacity of a linear tet (uvrShading) on cases worked out by hand: the
// gradient of a linear field, the Phong factors for a light along the normal, across it, behind
// it (two-sided) and with no gradient; the shaded integral a I + b A; and gradient opacity as a
// longer segment, which equals integrating with the attenuation scaled.
#include "uvrShading.h"

#include "uvrRayIntegration.h"
#include "uvrTransferFunction.h"
#include "uvrUnitTest.h"

#include <cmath>

using uvrtest::CheckNear;

namespace
{
void TestGradient()
{
  const double p0[3] = { 0, 0, 0 }, p1[3] = { 1, 0, 0 }, p2[3] = { 0, 1, 0 }, p3[3] = { 0, 0, 1 };
  const double* p[4] = { p0, p1, p2, p3 };
  // s = 2x + 3y - z + 5
  const double s[4] = { 5.0, 7.0, 8.0, 4.0 };
  double g[3];
  UVR_CHECK(uvr::TetGradient(p, s, g));
  CheckNear(g[0], 2.0, 1e-15, "gradient x");
  CheckNear(g[1], 3.0, 1e-15, "gradient y");
  CheckNear(g[2], -1.0, 1e-15, "gradient z");
  const double* flat[4] = { p0, p1, p2, p2 };
  UVR_CHECK(!uvr::TetGradient(flat, s, g) && g[0] == 0.0 && g[1] == 0.0 && g[2] == 0.0);
}

void TestFactors()
{
  uvr::ShadingSettings shading;
  shading.Shade = true;
  shading.Ambient = 0.2;
  shading.Diffuse = 0.5;
  shading.Specular = 0.3;
  shading.SpecularPower = 2.0;
  uvr::Light light; // along +z, white
  shading.Lights.push_back(light);
  const double down[3] = { 0, 0, -1 }; // the ray looks down -z: the eye is towards +z
  double a[3], b[3];
  const double alongZ[3] = { 0, 0, 2 };
  uvr::ShadingFactors(shading, alongZ, down, a, b);
  CheckNear(a[0], 0.7, 1e-15, "light along the normal: ambient + diffuse");
  CheckNear(b[1], 0.3, 1e-15, "light along the normal: full specular towards the eye");
  const double behind[3] = { 0, 0, -2 };
  uvr::ShadingFactors(shading, behind, down, a, b);
  CheckNear(a[2], 0.7, 1e-15, "two-sided: a gradient away from the light lights the same");
  CheckNear(b[2], 0.3, 1e-15, "two-sided: specular likewise");
  const double across[3] = { 1, 0, 0 };
  uvr::ShadingFactors(shading, across, down, a, b);
  CheckNear(a[0], 0.2, 1e-15, "light across the normal: ambient only");
  CheckNear(b[0], 0.0, 0.0, "light across the normal: no specular");
  // 45 degrees: n = (1, 0, 1)/sqrt2, n.l = 1/sqrt2, r = (1, 0, 0) . v = 0.
  const double tilted[3] = { 1, 0, 1 };
  uvr::ShadingFactors(shading, tilted, down, a, b);
  CheckNear(a[1], 0.2 + 0.5 / std::sqrt(2.0), 1e-15, "45 degrees: diffuse cos 45");
  CheckNear(b[1], 0.0, 1e-15, "45 degrees: reflection at right angles to the eye");
  const double none[3] = { 0, 0, 0 };
  uvr::ShadingFactors(shading, none, down, a, b);
  CheckNear(a[0] + b[0], 0.2, 1e-15, "no gradient: ambient only");
  uvr::RGBA rgba;
  rgba.R = 0.1;
  rgba.G = 0.2;
  rgba.B = 0.3;
  rgba.A = 0.5;
  const double fa[3] = { 0.7, 0.7, 0.7 }, fb[3] = { 0.3, 0.0, 0.3 };
  uvr::ApplyShading(rgba, fa, fb);
  CheckNear(rgba.R, 0.07 + 0.15, 1e-15, "shaded red: a I + b A");
  CheckNear(rgba.G, 0.14, 1e-15, "shaded green");
  CheckNear(rgba.A, 0.5, 0.0, "opacity unchanged");
}

void TestGradientOpacityAsLength()
{
  uvr::TransferFunction tf, scaled;
  const double k = 0.37;
  tf.AddNode(0.0, 1.0, 0.2, 0.1, 0.5);
  tf.AddNode(0.4, 0.1, 0.9, 0.3, 2.5);
  tf.AddNode(1.0, 0.3, 0.3, 1.0, 1.0);
  for (std::size_t i = 0; i < tf.GetNumberOfNodes(); ++i)
  {
    const uvr::TFValue& v = tf.GetNodeValue(i);
    scaled.AddNode(tf.GetNodeScalar(i), v.R, v.G, v.B, k * v.Tau);
  }
  const uvr::RGBA longer = uvr::IntegrateSegment(tf, 0.9, 0.1, k * 1.7);
  const uvr::RGBA attenuated = uvr::IntegrateSegment(scaled, 0.9, 0.1, 1.7);
  CheckNear(longer.R, attenuated.R, 1e-12, "gradient opacity as length: red");
  CheckNear(longer.B, attenuated.B, 1e-12, "gradient opacity as length: blue");
  CheckNear(longer.A, attenuated.A, 1e-12, "gradient opacity as length: opacity");
  uvr::PiecewiseLinear f;
  CheckNear(f.Evaluate(3.0), 1.0, 0.0, "an empty function is 1");
  f.X = { 1.0, 3.0 };
  f.Y = { 0.2, 1.0 };
  CheckNear(f.Evaluate(0.0), 0.2, 0.0, "clamped below");
  CheckNear(f.Evaluate(2.0), 0.6, 1e-15, "linear between");
  CheckNear(f.Evaluate(9.0), 1.0, 0.0, "clamped above");
}
}

int main()
{
  TestGradient();
  TestFactors();
  TestGradientOpacityAsLength();
  return uvrtest::Finish("TestShading");
}
