#include "uvrRayIntegration.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace uvr
{
namespace
{
constexpr double kSqrtPi = 1.7724538509055160273;

// Dawson's function on [0, 6.625) is a Taylor expansion about the nearest of these centres. Its
// coefficients follow from F' = 1 - 2xF, so only F at the centres is stored; |h| <= 0.125 makes
// 30 terms ample even where 2x|h| is near 1.6.
constexpr double kDawsonStep = 0.25;
constexpr int kDawsonCenters = 27; // 0, 0.25, ..., 6.5
constexpr double kDawsonAsymptotic = kDawsonStep * (kDawsonCenters - 0.5);

template <typename T>
T DawsonTaylor(T x0, T f0, T h, int terms)
{
  T cPrev = f0;
  T c = 1 - 2 * x0 * f0;
  T sum = f0 + c * h;
  T hn = h;
  for (int n = 1; n < terms; ++n)
  {
    const T cNext = -(2 * x0 * c + 2 * cPrev) / (n + 1);
    cPrev = c;
    c = cNext;
    hn *= h;
    sum += c * hn;
  }
  return sum;
}

// Stepping the ODE from F(0) = 0 is stable (the homogeneous solution exp(-x^2) decays), so the
// centres are computed once, in long double, instead of being hard-coded.
const std::array<double, kDawsonCenters>& DawsonCenters()
{
  static const std::array<double, kDawsonCenters> centers = []
  {
    std::array<double, kDawsonCenters> c{};
    long double f = 0.0L;
    c[0] = 0.0;
    constexpr int sub = 4; // sub-steps per centre spacing
    const long double h = static_cast<long double>(kDawsonStep) / sub;
    for (int i = 1; i < kDawsonCenters; ++i)
    {
      for (int s = 0; s < sub; ++s)
      {
        const long double x0 = (i - 1) * static_cast<long double>(kDawsonStep) + s * h;
        f = DawsonTaylor<long double>(x0, f, h, 40);
      }
      c[i] = static_cast<double>(f);
    }
    return c;
  }();
  return centers;
}

// Integral_0^1 u^j exp(-a u) du for a >= 0.
double Moment(int j, double a)
{
  if (a <= 2.0)
  {
    // Alternating series with terms a^n / n!: no serious cancellation for a <= 2.
    double term = 1.0;
    double sum = 1.0 / (j + 1);
    for (int n = 1; n < 40; ++n)
    {
      term *= -a / n;
      sum += term / (n + j + 1);
      if (std::abs(term) < 1e-18)
      {
        break;
      }
    }
    return sum;
  }
  // Upward recurrence M_j = (j M_{j-1} - e^-a) / a amplifies errors by j/a per step: harmless for a
  // > 2, small j.
  const double ea = std::exp(-a);
  double m = -std::expm1(-a) / a;
  for (int i = 1; i <= j; ++i)
  {
    m = (i * m - ea) / a;
  }
  return m;
}
}

double Dawson(double x)
{
  if (x < 0.0)
  {
    return -Dawson(-x);
  }
  if (x < kDawsonAsymptotic)
  {
    const int i = static_cast<int>(std::lround(x / kDawsonStep));
    const double x0 = i * kDawsonStep;
    return DawsonTaylor<double>(x0, DawsonCenters()[i], x - x0, 30);
  }
  // F(x) ~ 1/(2x) sum (2n-1)!! / (2x^2)^n; at x >= 6.6 the smallest term is below exp(-43).
  const double r = 1.0 / (2.0 * x * x);
  double term = 1.0;
  double sum = 1.0;
  for (int n = 1; n < 60; ++n)
  {
    const double next = term * (2 * n - 1) * r;
    if (next >= term || next < 1e-17 * sum)
    {
      break;
    }
    term = next;
    sum += term;
  }
  return sum / (2.0 * x);
}

double Erfcx(double x)
{
  if (x < 25.0)
  {
    // erfc keeps full relative precision far into its tail, and exp(x^2) does not overflow yet.
    return std::exp(x * x) * std::erfc(x);
  }
  const double r = 1.0 / (2.0 * x * x);
  double term = 1.0;
  double sum = 1.0;
  for (int n = 1; n < 20; ++n)
  {
    term *= -(2 * n - 1) * r;
    sum += term;
    if (std::abs(term) < 1e-17)
    {
      break;
    }
  }
  return sum / (x * kSqrtPi);
}

namespace
{
constexpr double kThinDepth = 0.3;
constexpr int kThinTerms = 8;
// Depth a + b from which rounding-level changes to Psi (and to exp(-depth)) stay below 1e-12
// relative in the colour weights 1 - Psi and Psi - exp(-depth).
constexpr double kHornerDepth = 2e-4;

// c[n][j] = (-1)^n C(n,j) / (n! (n + j + 1)): the integral over [0,1] of (-(a u + k u^2))^n / n!
// is the sum over j of c[n][j] a^(n-j) k^j.
struct ThinSeries
{
  double C[kThinTerms][kThinTerms] = {};
  ThinSeries()
  {
    double factorial = 1.0;
    for (int n = 0; n < kThinTerms; ++n)
    {
      factorial *= n > 0 ? n : 1;
      double binomial = 1.0;
      for (int j = 0; j <= n; ++j)
      {
        this->C[n][j] = (n % 2 ? -1.0 : 1.0) * binomial / (factorial * (n + j + 1));
        binomial = binomial * (n - j) / (j + 1);
      }
    }
  }
};

const ThinSeries& ThinSeriesCoefficients()
{
  static const ThinSeries series;
  return series;
}
}

namespace
{
// The thin series truncated after `terms` powers: sum over j of k^j Q_j(a), both by Horner.
template <int Terms>
inline double ThinPsiHorner(const ThinSeries& series, double a, double k)
{
  double sum = 0.0;
  for (int j = Terms - 1; j >= 0; --j)
  {
    double q = 0.0;
    for (int n = Terms - 1; n >= j; --n)
    {
      q = q * a + series.C[n][j];
    }
    sum = sum * k + q;
  }
  return sum;
}

// 1 - exp(-d) for 0 <= d <= kShortExpDepth from its Taylor series to d^8 (error below d^9 / 9!,
// 4e-16 at the bound), by Estrin's scheme: a short dependency chain, inline, instead of the libm
// call that most segments of a fine mesh would make.
constexpr double kShortExpDepth = 0.08;
inline double OneMinusExpShort(double d)
{
  const double d2 = d * d;
  const double d4 = d2 * d2;
  const double p01 = 1.0 - d * (1.0 / 2.0);
  const double p23 = 1.0 / 6.0 - d * (1.0 / 24.0);
  const double p45 = 1.0 / 120.0 - d * (1.0 / 720.0);
  const double p67 = 1.0 / 5040.0 - d * (1.0 / 40320.0);
  return d * ((p01 + d2 * p23) + d4 * (p45 + d2 * p67));
}

// Psi, with exp(-(a+b)/2) optionally supplied by a caller that already has it (knownZeta, used only
// where a, b >= 0 so that it equals the value computed here).
double PsiWithZeta(double a, double b, const double* knownZeta)
{
  if (!(a >= 0.0 && b >= 0.0))
  {
    knownZeta = nullptr;
  }
  a = a > 0.0 ? a : 0.0;
  b = b > 0.0 ? b : 0.0;
  const double k = 0.5 * (b - a);
  if (a <= kThinDepth && b <= kThinDepth)
  {
    // Optically thin (most cells of real meshes): the Taylor series of exp(-x), x = a u + k u^2,
    // integrated term by term, sum over n, j of c[n][j] a^(n-j) k^j; |x| <= 0.3 so 8 terms leave
    // an error below 0.3^8 / 8! = 2e-9. No erfcx, no Dawson, no exp.
    const ThinSeries& series = ThinSeriesCoefficients();
    if (a + b >= kHornerDepth)
    {
      // Sum over j of k^j Q_j(a), both by Horner: short, independent dependency chains instead of
      // one 36-term running sum. Rounding differs at the 1e-16 level only, which callers' 1 - Psi
      // amplifies by 1/(a+b): below kHornerDepth the original order keeps results as they were.
      // |x| <= m = max(a, b), and the series alternates: truncating after N terms errs by at most
      // m^N / N!, below 4e-10 for N = 6 up to m = 0.08 and N = 7 up to m = 0.15 (the cells of
      // fine meshes), so fewer terms do there.
      const double m = a > b ? a : b;
      if (m <= 0.08)
      {
        return ThinPsiHorner<6>(series, a, k);
      }
      if (m <= 0.15)
      {
        return ThinPsiHorner<7>(series, a, k);
      }
      return ThinPsiHorner<kThinTerms>(series, a, k);
    }
    double aPower[kThinTerms], kPower[kThinTerms];
    aPower[0] = kPower[0] = 1.0;
    for (int p = 1; p < kThinTerms; ++p)
    {
      aPower[p] = aPower[p - 1] * a;
      kPower[p] = kPower[p - 1] * k;
    }
    double sum = 0.0;
    for (int n = 0; n < kThinTerms; ++n)
    {
      for (int j = 0; j <= n; ++j)
      {
        sum += series.C[n][j] * aPower[n - j] * kPower[j];
      }
    }
    return sum;
  }
  if (std::abs(k) < 1e-4)
  {
    // exp(-k u^2) expanded: the closed forms below divide by sqrt|k|. Truncation error < k^4 / 216.
    return Moment(0, a) - k * Moment(2, a) + 0.5 * k * k * Moment(4, a) -
      (k * k * k / 6.0) * Moment(6, a);
  }
  // Both closed forms come from completing the square in a u + k u^2; the exp(-(a+b)/2) factor
  // (the segment's transparency) may underflow harmlessly for thick segments.
  const double zeta = knownZeta ? *knownZeta : std::exp(-0.5 * (a + b));
  if (k > 0.0)
  {
    const double s = std::sqrt(k);
    return kSqrtPi / (2.0 * s) * (Erfcx(a / (2.0 * s)) - zeta * Erfcx(b / (2.0 * s)));
  }
  const double s = std::sqrt(-k);
  return (Dawson(a / (2.0 * s)) - zeta * Dawson(b / (2.0 * s))) / s;
}
}

double Psi(double a, double b)
{
  return PsiWithZeta(a, b, nullptr);
}

RGBA IntegrateLinearPiece(
  const TFValue& front, const TFValue& back, double length, double* depthOut)
{
  RGBA out;
  if (!(length > 0.0))
  {
    if (depthOut)
    {
      *depthOut = 0.0;
    }
    return out;
  }
  const double a = std::max(front.Tau, 0.0) * length;
  const double b = std::max(back.Tau, 0.0) * length;
  const double depth = 0.5 * (a + b);
  const double alpha = depth <= kShortExpDepth ? OneMinusExpShort(depth) : -std::expm1(-depth);
  // Thin pieces (zeta >= 0.6) get exp(-depth) as 1 - alpha, within 2e-16; thicker ones, where
  // 1 - alpha would lose digits, call exp.
  const double zeta = depth <= 0.5 ? 1.0 - alpha : std::exp(-depth);
  const double psi = PsiWithZeta(a, b, &zeta); // the same exp(-(a+b)/2): compute it once
  const double wf = 1.0 - psi;
  const double wb = psi - zeta;
  out.R = front.R * wf + back.R * wb;
  out.G = front.G * wf + back.G * wb;
  out.B = front.B * wf + back.B * wb;
  out.A = alpha;
  if (depthOut)
  {
    *depthOut = depth;
  }
  return out;
}

RGBA IntegrateSegment(const TransferFunction& tf, double sFront, double sBack, double length,
  IntegrationMode mode, double& depth)
{
  depth = 0.0;
  RGBA out;
  if (!(length > 0.0) || tf.GetNumberOfNodes() == 0)
  {
    return out;
  }
  if (mode == IntegrationMode::Averaged)
  {
    const TFValue f = tf.Evaluate(sFront);
    const TFValue b = tf.Evaluate(sBack);
    depth = 0.5 * (f.Tau + b.Tau) * length;
    out.A = -std::expm1(-depth);
    out.R = 0.5 * (f.R + b.R) * out.A;
    out.G = 0.5 * (f.G + b.G) * out.A;
    out.B = 0.5 * (f.B + b.B) * out.A;
    return out;
  }
  if (sFront == sBack)
  {
    const TFValue v = tf.Evaluate(sFront);
    return IntegrateLinearPiece(v, v, length, &depth);
  }

  const std::vector<double>& x = tf.GetNodeScalars();
  const double lo = std::min(sFront, sBack);
  const double hi = std::max(sFront, sBack);
  // Nodes strictly inside (lo, hi) split the segment; a node at an end point changes nothing.
  const auto first = std::upper_bound(x.begin(), x.end(), lo);
  const auto last = std::lower_bound(first, x.end(), hi);
  const std::ptrdiff_t nInner = last - first;
  if (nInner == 0 && lo < hi)
  {
    // One piece (the common case): the loop below with a single pass, transmit = exp(0) = 1. The
    // midpoint lies in [lo, hi); with no node in (lo, hi) its interval is the one just left of
    // `first`, so the search is needed only if the midpoint rounded onto hi.
    const double mid = 0.5 * (sFront + sBack);
    const std::ptrdiff_t k = mid < hi ? (first - x.begin()) - 1 : tf.FindInterval(mid);
    const TFValue vf = tf.EvaluateInInterval(k, sFront);
    const TFValue vb = tf.EvaluateInInterval(k, sBack);
    return IntegrateLinearPiece(vf, vb, length, &depth); // its A is -expm1(-depth) already
  }
  const bool ascending = sFront < sBack;
  const double ds = sBack - sFront;

  double prevS = sFront;
  double prevT = 0.0;
  for (std::ptrdiff_t p = 0; p <= nInner; ++p)
  {
    double s;
    double t;
    if (p == nInner)
    {
      s = sBack;
      t = 1.0;
    }
    else
    {
      s = ascending ? first[p] : first[nInner - 1 - p];
      t = (s - sFront) / ds;
    }
    if (s != prevS && t > prevT)
    {
      // The midpoint picks the interval even when prevS or s sits on a step (duplicate node).
      const std::ptrdiff_t k = tf.FindInterval(0.5 * (prevS + s));
      const TFValue vf = tf.EvaluateInInterval(k, prevS);
      const TFValue vb = tf.EvaluateInInterval(k, s);
      double pieceDepth = 0.0;
      const RGBA piece = IntegrateLinearPiece(vf, vb, length * (t - prevT), &pieceDepth);
      const double transmit = std::exp(-depth);
      out.R += transmit * piece.R;
      out.G += transmit * piece.G;
      out.B += transmit * piece.B;
      depth += pieceDepth;
    }
    prevS = s;
    prevT = t;
  }
  out.A = -std::expm1(-depth);
  return out;
}

RGBA IntegrateSegment(const TransferFunction& tf, double sFront, double sBack, double length,
  IntegrationMode mode, IntervalHint& hint)
{
  const std::vector<double>& x = tf.GetNodeScalars();
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(x.size());
  if (mode == IntegrationMode::Exact && length > 0.0)
  {
    const std::ptrdiff_t k = hint.Interval;
    if (k >= 0 && k + 1 < n && x[k] < x[k + 1])
    {
      // Inside [x_k, x_k+1] no node splits the segment, and the interval IntegrateSegment picks
      // (the one of the midpoint, or of the scalar of a constant segment) is k: the same result.
      const double lo = std::min(sFront, sBack);
      const double hi = std::max(sFront, sBack);
      const bool inside = lo < hi ? x[k] <= lo && hi <= x[k + 1] : x[k] <= lo && lo < x[k + 1];
      if (inside)
      {
        return IntegrateLinearPiece(
          tf.EvaluateInInterval(k, sFront), tf.EvaluateInInterval(k, sBack), length);
      }
    }
  }
  if (mode == IntegrationMode::Exact) // the only mode that reads the hint
  {
    hint.Interval = n > 0 ? tf.FindInterval(sBack) : -2; // where the next segment starts
  }
  double depth = 0.0;
  return IntegrateSegment(tf, sFront, sBack, length, mode, depth);
}

RGBA IntegrateSegment(
  const TransferFunction& tf, double sFront, double sBack, double length, IntegrationMode mode)
{
  double depth = 0.0;
  return IntegrateSegment(tf, sFront, sBack, length, mode, depth);
}

PsiTable::PsiTable(int size)
  : Size(size > 1 ? size : 2)
{
  this->Texels.resize(static_cast<std::size_t>(this->Size) * this->Size);
  for (int j = 0; j < this->Size; ++j)
  {
    for (int i = 0; i < this->Size; ++i)
    {
      this->Texels[static_cast<std::size_t>(j) * this->Size + i] = TexelValue(i, j, this->Size);
    }
  }
}

float PsiTable::TexelValue(int iFront, int iBack, int size)
{
  const double a = DepthFromGamma(TexelGamma(iFront, size));
  const double b = DepthFromGamma(TexelGamma(iBack, size));
  return static_cast<float>(Psi(a, b));
}

double PsiTable::Lookup(double gammaFront, double gammaBack) const
{
  const int n = this->Size;
  auto coord = [n](double g, int& i0, double& w)
  {
    double u = g * n - 0.5;
    u = std::min(std::max(u, 0.0), static_cast<double>(n - 1));
    i0 = std::min(static_cast<int>(u), n - 2);
    w = u - i0;
  };
  int i0;
  int j0;
  double wi;
  double wj;
  coord(gammaFront, i0, wi);
  coord(gammaBack, j0, wj);
  const float* row0 = &this->Texels[static_cast<std::size_t>(j0) * n];
  const float* row1 = row0 + n;
  const double v0 = row0[i0] + wi * (row0[i0 + 1] - row0[i0]);
  const double v1 = row1[i0] + wi * (row1[i0 + 1] - row1[i0]);
  return v0 + wj * (v1 - v0);
}
}
