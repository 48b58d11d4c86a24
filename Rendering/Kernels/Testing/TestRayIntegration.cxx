// Unit tests for uvrTransferFunction and uvrRayIntegration: closed-form Psi against adaptive
// quadrature, exact segment integration against brute-force marching, and the algebra of
// compositing.
#include "uvrRayIntegration.h"
#include "uvrTransferFunction.h"
#include "uvrUnitTest.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

namespace
{
using uvrtest::Check;
using uvrtest::CheckNear;

// Adaptive 5-point Gauss-Legendre in long double: a reference independent of the kernel's closed
// forms.
long double GL5(const std::function<long double(long double)>& f, long double lo, long double hi)
{
  static const long double xs[5] = { 0.0L, -0.538469310105683091036L, 0.538469310105683091036L,
    -0.906179845938663992798L, 0.906179845938663992798L };
  static const long double ws[5] = { 0.568888888888888888889L, 0.478628670499366468041L,
    0.478628670499366468041L, 0.236926885056189087514L, 0.236926885056189087514L };
  const long double c = 0.5L * (lo + hi);
  const long double h = 0.5L * (hi - lo);
  long double s = 0.0L;
  for (int i = 0; i < 5; ++i)
  {
    s += ws[i] * f(c + h * xs[i]);
  }
  return s * h;
}

long double Adaptive(const std::function<long double(long double)>& f, long double lo,
  long double hi, long double whole, long double tol, int depth)
{
  const long double mid = 0.5L * (lo + hi);
  const long double left = GL5(f, lo, mid);
  const long double right = GL5(f, mid, hi);
  if (depth > 40 || std::abs(left + right - whole) < tol)
  {
    return left + right;
  }
  return Adaptive(f, lo, mid, left, 0.5L * tol, depth + 1) +
    Adaptive(f, mid, hi, right, 0.5L * tol, depth + 1);
}

// Pieces shrink geometrically towards lo, so integrands peaked at lo (width down to 1e-12) are
// resolved.
double Quad(const std::function<long double(long double)>& f, double lo, double hi)
{
  long double sum = 0.0L;
  long double b = hi;
  for (int k = 0; k < 60 && b > lo; ++k)
  {
    const long double a = k == 59 ? static_cast<long double>(lo) : lo + 0.5L * (b - lo);
    sum += Adaptive(f, a, b, GL5(f, a, b), 1e-18L, 0);
    b = a;
  }
  return static_cast<double>(sum);
}

double PsiByQuadrature(double a, double b)
{
  const long double la = a;
  const long double lb = b;
  return Quad(
    [=](long double u) { return std::exp(-(la * u + 0.5L * (lb - la) * u * u)); }, 0.0, 1.0);
}

// Brute force: march in n equal steps, sampling the transfer function at each step's midpoint.
uvr::RGBA March(const uvr::TransferFunction& tf, double sFront, double sBack, double length, long n)
{
  const double dt = length / n;
  double r = 0, g = 0, b = 0, depth = 0;
  for (long i = 0; i < n; ++i)
  {
    const double u = (i + 0.5) / n;
    const uvr::TFValue v = tf.Evaluate(sFront + u * (sBack - sFront));
    const double d = v.Tau * dt;
    const double w = std::exp(-depth) * -std::expm1(-d);
    r += w * v.R;
    g += w * v.G;
    b += w * v.B;
    depth += d;
  }
  uvr::RGBA out;
  out.R = r;
  out.G = g;
  out.B = b;
  out.A = -std::expm1(-depth);
  return out;
}

void CheckRGBA(const uvr::RGBA& got, const uvr::RGBA& want, double tol, const char* what)
{
  CheckNear(got.R, want.R, tol, what);
  CheckNear(got.G, want.G, tol, what);
  CheckNear(got.B, want.B, tol, what);
  CheckNear(got.A, want.A, tol, what);
}

uvr::TransferFunction FiveNode()
{
  uvr::TransferFunction tf;
  tf.AddNode(0.0, 0.23, 0.30, 0.75, 0.0);
  tf.AddNode(0.3, 0.50, 0.60, 0.80, 0.2);
  tf.AddNode(0.6, 0.87, 0.87, 0.87, 1.5);
  tf.AddNode(0.8, 0.80, 0.40, 0.30, 0.5);
  tf.AddNode(1.0, 0.71, 0.02, 0.15, 6.0);
  return tf;
}

void TestTransferFunction()
{
  uvr::TransferFunction tf;
  Check(tf.Evaluate(0.5).Tau == 0.0, "empty TF evaluates to zero");
  tf.AddNode(1.0, 1.0, 0.0, 0.0, 4.0);
  tf.AddNode(0.0, 0.0, 1.0, 0.0, 2.0); // out of order on purpose
  CheckNear(tf.GetNodeScalar(0), 0.0, 0.0, "nodes sorted");
  CheckNear(tf.Evaluate(0.25).R, 0.25, 1e-15, "linear R");
  CheckNear(tf.Evaluate(0.25).G, 0.75, 1e-15, "linear G");
  CheckNear(tf.Evaluate(0.25).Tau, 2.5, 1e-15, "linear tau");
  CheckNear(tf.Evaluate(-3.0).Tau, 2.0, 0.0, "clamped below");
  CheckNear(tf.Evaluate(7.0).Tau, 4.0, 0.0, "clamped above");
  tf.AddNode(0.5, 0.0, 0.0, 1.0, 9.0);
  tf.AddNode(0.5, 0.0, 0.0, 1.0, 1.0); // a step at 0.5: 9 from the left, 1 from the right
  CheckNear(tf.Evaluate(0.5).Tau, 1.0, 0.0, "step takes the later node");
  CheckNear(tf.Evaluate(0.25).Tau, 5.5, 1e-15, "left of step");
  CheckNear(tf.Evaluate(0.75).Tau, 2.5, 1e-15, "right of step");
  CheckNear(tf.EvaluateInInterval(0, 0.5).Tau, 9.0, 1e-15, "one-sided limit at step");
  uvr::TransferFunction clampTf;
  clampTf.AddNode(0.0, 2.0, -1.0, 0.5, -3.0);
  Check(clampTf.GetNodeValue(0).R == 1.0 && clampTf.GetNodeValue(0).G == 0.0 &&
      clampTf.GetNodeValue(0).Tau == 0.0,
    "AddNode clamps colour and tau");
}

void TestSpecialFunctions()
{
  const double xs[] = { 0.0, 1e-6, 0.1, 0.5, 0.9, 1.0, 1.37, 2.0, 3.1, 4.5, 6.0, 6.62, 6.63, 8.0,
    20.0, 300.0 };
  for (double x : xs)
  {
    const long double lx = x;
    const double ref =
      x == 0.0 ? 0.0 : Quad([=](long double u) { return std::exp(-u * (2 * lx - u)); }, 0.0, x);
    CheckNear(uvr::Dawson(x), ref, 1e-14, "Dawson against quadrature");
    CheckNear(uvr::Dawson(-x), -ref, 1e-14, "Dawson is odd");
  }
  // exp(x^2) erfc(x) = (2/sqrt(pi)) integral_0^inf exp(-t^2 - 2 x t) dt
  const double es[] = { 0.0, 0.3, 2.0, 10.0, 24.9, 25.1, 100.0, 1e4 };
  for (double x : es)
  {
    const long double lx = x;
    const double upper = 40.0 / (1.0 + x) + 10.0;
    const double ref = 1.1283791670955125739 *
      Quad([=](long double t) { return std::exp(-t * t - 2 * lx * t); }, 0.0, upper);
    CheckNear(uvr::Erfcx(x) / ref, 1.0, 1e-12, "Erfcx relative to quadrature");
  }
}

void TestPsi()
{
  const double vals[] = { 0.0, 1e-300, 1e-12, 1e-8, 1e-5, 0.99e-4, 1.01e-4, 2e-4, 1e-3, 0.01, 0.1,
    0.5, 1.0, 1.999, 2.0, 2.0001, 3.3, 5.0, 10.0, 13.3, 27.0, 50.0, 100.0, 333.0, 1000.0 };
  double worst = 0.0;
  for (double a : vals)
  {
    for (double b : vals)
    {
      const double ref = PsiByQuadrature(a, b);
      const double got = uvr::Psi(a, b);
      worst = std::max(worst, std::abs(got - ref));
      Check(std::abs(got - ref) < 1e-9, "Psi against quadrature on the grid", got, ref);
    }
  }
  // Near-diagonal pairs cross the series / closed-form switch at |b - a| = 2e-4.
  const double centers[] = { 0.0, 0.01, 1.0, 2.0, 7.0, 1000.0 };
  const double offs[] = { 1e-9, 1e-6, 1.99e-4, 2.01e-4, 1e-3 };
  for (double c : centers)
  {
    for (double o : offs)
    {
      for (double sgn : { -1.0, 1.0 })
      {
        const double b = std::max(0.0, c + sgn * o);
        const double ref = PsiByQuadrature(c, b);
        const double got = uvr::Psi(c, b);
        worst = std::max(worst, std::abs(got - ref));
        Check(std::abs(got - ref) < 1e-9, "Psi near the diagonal", got, ref);
      }
    }
  }
  std::printf("Psi: worst absolute error against quadrature %.3g\n", worst);
  CheckNear(uvr::Psi(0, 0), 1.0, 1e-15, "Psi(0,0) = 1");
  CheckNear(uvr::Psi(1e6, 1e6), 1e-6, 1e-12, "Psi thick ~ 1/a");
  CheckNear(uvr::Psi(-1.0, 0.0), 1.0, 1e-15, "negative arguments clamp to 0");
  CheckNear(uvr::Psi(3.0, 3.0), -std::expm1(-3.0) / 3.0, 1e-14, "Psi on the diagonal = (1-e^-a)/a");
}

void TestUniform()
{
  const double taus[] = { 0.0, 1e-6, 0.1, 1.0, 3.7, 50.0 };
  const double lens[] = { 1e-7, 0.01, 0.5, 1.0, 2.5, 10.0 };
  for (double tau : taus)
  {
    uvr::TransferFunction tf;
    tf.AddNode(0.0, 0.2, 0.4, 0.6, tau);
    tf.AddNode(1.0, 0.2, 0.4, 0.6, tau);
    for (double len : lens)
    {
      const double want = -std::expm1(-tau * len);
      for (auto mode : { uvr::IntegrationMode::Exact, uvr::IntegrationMode::Averaged })
      {
        const uvr::RGBA c = uvr::IntegrateSegment(tf, 0.1, 0.9, len, mode);
        CheckNear(c.A, want, 1e-15 + 1e-13 * want, "uniform tau: alpha = 1 - exp(-tau L)");
        CheckNear(c.R, 0.2 * want, 1e-14, "uniform: premultiplied R");
        CheckNear(c.B, 0.6 * want, 1e-14, "uniform: premultiplied B");
        const uvr::RGBA d = uvr::IntegrateSegment(tf, 0.5, 0.5, len, mode);
        CheckNear(d.A, want, 1e-15 + 1e-13 * want, "uniform, sFront == sBack");
      }
    }
  }
}

void TestFiveNode()
{
  const uvr::TransferFunction tf = FiveNode();
  struct Case
  {
    double sf, sb, len;
  };
  const Case cases[] = { { -0.2, 1.3, 1.0 }, { 0.05, 0.95, 2.0 }, { 0.95, 0.05, 2.0 },
    { 1.2, -0.1, 0.7 }, { 0.3, 0.6, 1.0 }, { 0.61, 0.79, 3.0 }, { 0.0, 1.0, 20.0 } };
  for (const Case& c : cases)
  {
    const uvr::RGBA got = uvr::IntegrateSegment(tf, c.sf, c.sb, c.len);
    const uvr::RGBA want = March(tf, c.sf, c.sb, c.len, 1000000);
    CheckRGBA(got, want, 1e-6, "five-node segment against 1e6-step marching");
  }
  // sFront == sBack on a node and between nodes: a constant piece.
  for (double s : { 0.3, 0.45 })
  {
    const uvr::TFValue v = tf.Evaluate(s);
    const uvr::RGBA got = uvr::IntegrateSegment(tf, s, s, 1.5);
    const double a = -std::expm1(-v.Tau * 1.5);
    CheckNear(got.A, a, 1e-15, "sFront == sBack alpha");
    CheckNear(got.G, v.G * a, 1e-15, "sFront == sBack colour");
  }
  // A step in the transfer function (two nodes at one scalar).
  uvr::TransferFunction step;
  step.AddNode(0.0, 1.0, 0.0, 0.0, 0.5);
  step.AddNode(0.5, 1.0, 0.0, 0.0, 0.5);
  step.AddNode(0.5, 0.0, 1.0, 0.0, 4.0);
  step.AddNode(1.0, 0.0, 1.0, 1.0, 1.0);
  for (const Case& c : { Case{ 0.0, 1.0, 1.0 }, Case{ 1.0, 0.0, 1.0 }, Case{ 0.5, 0.9, 1.0 } })
  {
    CheckRGBA(uvr::IntegrateSegment(step, c.sf, c.sb, c.len),
      March(step, c.sf, c.sb, c.len, 1000000), 1e-6, "step TF against marching");
  }
}

void TestAlgebra()
{
  const uvr::TransferFunction tf = FiveNode();
  const double sf = 0.9, sb = 0.1, len = 2.3;
  const uvr::RGBA whole = uvr::IntegrateSegment(tf, sf, sb, len);
  for (double split : { 0.37, 0.5, 0.8 })
  {
    const double sm = sf + split * (sb - sf);
    uvr::RGBA acc = uvr::IntegrateSegment(tf, sf, sm, split * len);
    uvr::CompositeFrontToBack(acc, uvr::IntegrateSegment(tf, sm, sb, (1 - split) * len));
    CheckRGBA(acc, whole, 1e-12, "associativity: two halves composited = whole");
  }
  // Reversing a segment keeps alpha but not colour (the front colour weighs more).
  const uvr::RGBA rev = uvr::IntegrateSegment(tf, sb, sf, len);
  CheckNear(rev.A, whole.A, 1e-14, "reversed segment has the same alpha");
  Check(
    std::abs(rev.R - whole.R) > 1e-3, "reversed segment has a different colour", rev.R, whole.R);

  const uvr::RGBA zero = uvr::IntegrateSegment(tf, 0.2, 0.9, 0.0);
  Check(zero.R == 0 && zero.G == 0 && zero.B == 0 && zero.A == 0, "zero-length segment is zero");
  const uvr::RGBA neg = uvr::IntegrateSegment(tf, 0.2, 0.9, -1.0);
  Check(neg.A == 0, "negative length is zero");
  uvr::TransferFunction empty;
  Check(uvr::IntegrateSegment(empty, 0.0, 1.0, 1.0).A == 0, "empty TF gives zero");

  // Averaged mode: mean colour, alpha from mean tau, no node splitting.
  const uvr::TFValue f = tf.Evaluate(0.1);
  const uvr::TFValue b = tf.Evaluate(0.9);
  const uvr::RGBA avg = uvr::IntegrateSegment(tf, 0.1, 0.9, len, uvr::IntegrationMode::Averaged);
  const double aa = 1 - std::exp(-0.5 * (f.Tau + b.Tau) * len);
  CheckNear(avg.A, aa, 1e-15, "averaged alpha");
  CheckNear(avg.R, 0.5 * (f.R + b.R) * aa, 1e-15, "averaged colour");
}

void TestPsiTable()
{
  const int n = 64;
  const uvr::PsiTable table(n);
  Check(table.GetSize() == n && table.GetTexels().size() == std::size_t(n * n), "table size");
  const int probes[][2] = { { 0, 0 }, { 5, 40 }, { 63, 1 }, { 63, 63 }, { 31, 32 } };
  for (const auto& p : probes)
  {
    const double a = uvr::DepthFromGamma(uvr::PsiTable::TexelGamma(p[0], n));
    const double b = uvr::DepthFromGamma(uvr::PsiTable::TexelGamma(p[1], n));
    const float texel = table.GetTexels()[std::size_t(p[1]) * n + p[0]];
    CheckNear(texel, uvr::Psi(a, b), 1e-7, "texel holds Psi at its centre (row = back)");
    CheckNear(texel, uvr::PsiTable::TexelValue(p[0], p[1], n), 0.0, "TexelValue matches the table");
    CheckNear(table.Lookup(uvr::PsiTable::TexelGamma(p[0], n), uvr::PsiTable::TexelGamma(p[1], n)),
      texel, 1e-7, "Lookup at a texel centre");
  }
  const uvr::PsiTable big(512);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i)
  {
    const double gf = (i * 0.618034) - std::floor(i * 0.618034);
    const double gb = (i * 0.414214) - std::floor(i * 0.414214);
    worst = std::max(worst,
      std::abs(big.Lookup(gf, gb) - uvr::Psi(uvr::DepthFromGamma(gf), uvr::DepthFromGamma(gb))));
  }
  std::printf("PsiTable 512: worst bilinear error over 200 probes %.3g\n", worst);
  Check(worst < 2e-3, "512 table interpolates Psi to 2e-3", worst, 2e-3);
}

void Timing()
{
  const auto t0 = std::chrono::steady_clock::now();
  double sum = 0.0;
  const int n = 1000000;
  for (int i = 0; i < n; ++i)
  {
    sum += uvr::Psi(0.001 * (i % 5000), 0.0013 * (i % 3001));
  }
  const double us =
    std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  std::printf("Psi: %.1f ns per call (checksum %g)\n", 1000.0 * us / n, sum);
}
}

int main()
{
  TestTransferFunction();
  TestSpecialFunctions();
  TestPsi();
  TestUniform();
  TestFiveNode();
  TestAlgebra();
  TestPsiTable();
  Timing();
  return uvrtest::Finish("TestRayIntegration");
}
