// The blend modes' accumulation (uvrRayBlend) on segments whose answers are worked out by hand:
// MIP and MinIP take the colour and opacity of the extreme scalar; Additive integrates
// tau(s) n(s) exactly (a hand integral, and a fine quadrature across transfer-function nodes);
// Average divides the opacity-weighted integral by the length in AverageRange (inclusive ends,
// transparent when nothing is in range); Absorption's transfer function keeps tau, not colour.
#include "uvrRayBlend.h"

#include "uvrUnitTest.h"

#include <cmath>

using uvrtest::CheckNear;

namespace
{
uvr::TransferFunction RedToBlue()
{
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 1.0, 0.0, 0.0, 0.2);
  tf.AddNode(1.0, 0.0, 0.0, 1.0, 0.8);
  return tf;
}

// The integral of tau(s(t)) n(s(t)) (times `scale`) for t in [0, length] with scalars in [lo, hi],
// by the midpoint rule on a million steps; and the length in range.
double Quadrature(const uvr::TransferFunction& tf, double s0, double s1, double length,
  double rangeLo, double rangeHi, double lo, double hi, double scale, double* inRange = nullptr)
{
  const int n = 1000000;
  double sum = 0.0, in = 0.0;
  for (int i = 0; i < n; ++i)
  {
    const double u = (i + 0.5) / n;
    const double s = s0 + (s1 - s0) * u;
    if (s < lo || s > hi)
    {
      continue;
    }
    sum += tf.Evaluate(s).Tau * scale * (s - rangeLo) / (rangeHi - rangeLo) * length / n;
    in += length / n;
  }
  if (inRange)
  {
    *inRange = in;
  }
  return sum;
}

void TestExtremes()
{
  const uvr::TransferFunction tf = RedToBlue();
  uvr::BlendSettings settings;
  settings.OpacityUnitDistance = 0.5;
  settings.Mode = uvr::BlendMode::MaximumIntensity;
  uvr::RayBlend mip(tf, settings);
  CheckNear(mip.Result().A, 0.0, 0.0, "MIP: a ray that meets nothing is transparent");
  mip.Add(0.2, 0.6, 1.0);
  mip.Add(0.9, 0.3, 2.0);
  mip.Add(0.95, 0.99, 0.0); // no length: does not count
  // TF(0.9): red 0.1, blue 0.9, tau 0.74, opacity 0.37.
  uvr::RGBA c = mip.Result();
  CheckNear(c.A, 0.37, 1e-15, "MIP: opacity of the largest scalar");
  CheckNear(c.R, 0.1 * 0.37, 1e-15, "MIP: red, premultiplied");
  CheckNear(c.B, 0.9 * 0.37, 1e-15, "MIP: blue, premultiplied");
  settings.Mode = uvr::BlendMode::MinimumIntensity;
  uvr::RayBlend minip(tf, settings);
  minip.Add(0.2, 0.6, 1.0);
  minip.Add(0.9, 0.3, 2.0);
  // TF(0.2): red 0.8, blue 0.2, tau 0.32, opacity 0.16.
  c = minip.Result();
  CheckNear(c.A, 0.16, 1e-15, "MinIP: opacity of the smallest scalar");
  CheckNear(c.R, 0.8 * 0.16, 1e-15, "MinIP: red, premultiplied");
  CheckNear(c.B, 0.2 * 0.16, 1e-15, "MinIP: blue, premultiplied");
}

void TestAdditive()
{
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 1.0, 1.0, 1.0, 0.2);
  tf.AddNode(1.0, 1.0, 1.0, 1.0, 0.8);
  uvr::BlendSettings settings;
  settings.Mode = uvr::BlendMode::Additive;
  settings.ScalarRange[0] = 0.0;
  settings.ScalarRange[1] = 2.0;
  // s = t / 2 over t in [0, 2]: integral of (0.2 + 0.3 t) (t / 4) dt = 0.1 + 0.2.
  uvr::RayBlend sum(tf, settings);
  CheckNear(sum.Result().A, 0.0, 0.0, "Additive: a ray that meets nothing is transparent");
  sum.Add(0.0, 1.0, 2.0);
  uvr::RGBA c = sum.Result();
  CheckNear(c.R, 0.3, 1e-15, "Additive: the hand integral");
  CheckNear(c.A, 1.0, 0.0, "Additive: opaque");
  // A node off the line in the middle and a segment running down: exact against a fine
  // quadrature (its own error is about 1e-13 here). Then a step: the quadrature's midpoint cell
  // across the jump errs by up to jump * length / steps, 6e-7.
  tf.AddNode(0.5, 1.0, 1.0, 1.0, 1.4);
  uvr::RayBlend pieces(tf, settings);
  pieces.Add(0.95, 0.05, 0.7);
  double want = Quadrature(tf, 0.95, 0.05, 0.7, 0.0, 2.0, -INFINITY, INFINITY, 1.0);
  CheckNear(pieces.Result().G, want, 1e-10, "Additive across a node");
  tf.AddNode(0.7, 1.0, 1.0, 1.0, 0.1);
  tf.AddNode(0.7, 1.0, 1.0, 1.0, 0.9);
  uvr::RayBlend step(tf, settings);
  step.Add(0.95, 0.05, 0.7);
  want = Quadrature(tf, 0.95, 0.05, 0.7, 0.0, 2.0, -INFINITY, INFINITY, 1.0);
  CheckNear(step.Result().G, want, 6e-7, "Additive across a step");
  // Clamped to 1.
  uvr::RayBlend bright(tf, settings);
  bright.Add(1.0, 1.0, 100.0);
  CheckNear(bright.Result().B, 1.0, 0.0, "Additive: clamped to 1");
}

void TestAverage()
{
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 1.0, 1.0, 1.0, 0.4);
  tf.AddNode(0.6, 1.0, 1.0, 1.0, 1.6);
  tf.AddNode(1.0, 1.0, 1.0, 1.0, 0.2);
  uvr::BlendSettings settings;
  settings.Mode = uvr::BlendMode::AverageIntensity;
  settings.OpacityUnitDistance = 0.5;
  settings.AverageRange[0] = 0.25;
  settings.AverageRange[1] = 0.75;
  uvr::RayBlend mean(tf, settings);
  mean.Add(0.0, 1.0, 2.0);
  double inRange = 0.0;
  const double integral =
    Quadrature(tf, 0.0, 1.0, 2.0, 0.0, 1.0, 0.25, 0.75, settings.OpacityUnitDistance, &inRange);
  CheckNear(inRange, 1.0, 1e-9, "Average: the quadrature's length in range");
  const uvr::RGBA c = mean.Result();
  CheckNear(c.R, integral / 1.0, 1e-10, "Average: opacity-weighted mean over the length in range");
  CheckNear(c.A, 1.0, 0.0, "Average: opaque");
  // Constant segments (cell scalars): an end of the range counts, a scalar outside does not.
  uvr::RayBlend edge(tf, settings);
  edge.Add(0.75, 0.75, 3.0);
  edge.Add(0.9, 0.9, 5.0);
  // o(0.75) = 0.5 * (1.6 + (0.2 - 1.6) * 0.375) = 0.5375; n = 0.75.
  CheckNear(edge.Result().G, 0.5375 * 0.75, 1e-15, "Average: AverageRange is inclusive");
  uvr::RayBlend outside(tf, settings);
  outside.Add(0.9, 0.95, 5.0);
  CheckNear(outside.Result().A, 0.0, 0.0, "Average: nothing in range is transparent");
}

void TestAbsorption()
{
  const uvr::TransferFunction tf = uvr::AbsorptionOnly(RedToBlue());
  const uvr::TFValue v = tf.Evaluate(0.25);
  CheckNear(v.R + v.G + v.B, 0.0, 0.0, "Absorption: no colour");
  CheckNear(v.Tau, 0.35, 1e-15, "Absorption: tau kept");
  UVR_CHECK(uvr::IsCompositing(uvr::BlendMode::Absorption));
  UVR_CHECK(!uvr::IsCompositing(uvr::BlendMode::MaximumIntensity));
}
}

int main()
{
  TestExtremes();
  TestAdditive();
  TestAverage();
  TestAbsorption();
  return uvrtest::Finish("TestRayBlend");
}
