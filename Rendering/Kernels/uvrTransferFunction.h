// uvrTransferFunction: a piecewise-linear colour and attenuation transfer function over a scalar.
//
// Nodes are kept sorted by scalar; each carries r, g, b in [0,1] and an attenuation tau >= 0 per
// unit length (the VTK adapter sets tau = opacity / ScalarOpacityUnitDistance). Between two nodes
// every component is linear in the scalar; outside [x_0, x_n-1] the end values hold (VTK's clamping
// default). Two nodes may share a scalar (a step); a scalar exactly on a step evaluates to the
// later node. Limits: no per-node midpoint/sharpness (VTK's extended node parameters); the adapter
// resamples those.
#ifndef uvrTransferFunction_h
#define uvrTransferFunction_h

#include <algorithm>
#include <cstddef>
#include <vector>

namespace uvr
{
/// Colour and attenuation at one scalar.
struct TFValue
{
  double R = 0.0;
  double G = 0.0;
  double B = 0.0;
  double Tau = 0.0;
};

class TransferFunction
{
public:
  void Clear();
  /// Inserts a node after any node with the same scalar; colour is clamped to [0,1], tau to >= 0.
  void AddNode(double x, double r, double g, double b, double tau);
  void AddNode(double x, const TFValue& v) { this->AddNode(x, v.R, v.G, v.B, v.Tau); }

  std::size_t GetNumberOfNodes() const { return this->X.size(); }
  double GetNodeScalar(std::size_t i) const { return this->X[i]; }
  const TFValue& GetNodeValue(std::size_t i) const { return this->V[i]; }
  const std::vector<double>& GetNodeScalars() const { return this->X; }

  /// An empty function evaluates to zero everywhere.
  TFValue Evaluate(double s) const;

  /// Intervals: k = -1 is (-inf, x_0], k in [0, n-2] is [x_k, x_k+1], k = n-1 is [x_n-1, +inf).
  /// Returns the interval that contains s, taking the later one on a shared end point.
  std::ptrdiff_t FindInterval(double s) const;
  /// The linear function of interval k evaluated at s (extrapolated if s lies outside it); lets a
  /// caller take one-sided limits at steps.
  TFValue EvaluateInInterval(std::ptrdiff_t k, double s) const;

private:
  std::vector<double> X;
  std::vector<TFValue> V;
};

// Inline: both run once or twice per ray segment, from other translation units.
inline std::ptrdiff_t TransferFunction::FindInterval(double s) const
{
  const auto it = std::upper_bound(this->X.begin(), this->X.end(), s);
  return (it - this->X.begin()) - 1;
}

inline TFValue TransferFunction::EvaluateInInterval(std::ptrdiff_t k, double s) const
{
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(this->X.size());
  if (n == 0)
  {
    return TFValue{};
  }
  if (k < 0)
  {
    return this->V.front();
  }
  if (k >= n - 1)
  {
    return this->V.back();
  }
  const double x0 = this->X[k];
  const double x1 = this->X[k + 1];
  const TFValue& v0 = this->V[k];
  const TFValue& v1 = this->V[k + 1];
  // A zero-width interval is a step; its left value is the only meaningful one.
  const double w = x1 > x0 ? (s - x0) / (x1 - x0) : 0.0;
  TFValue r;
  r.R = v0.R + w * (v1.R - v0.R);
  r.G = v0.G + w * (v1.G - v0.G);
  r.B = v0.B + w * (v1.B - v0.B);
  r.Tau = v0.Tau + w * (v1.Tau - v0.Tau);
  return r;
}
}

#endif
