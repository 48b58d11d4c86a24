#include "uvrTransferFunction.h"

#include <algorithm>
#include <iterator>

namespace uvr
{
namespace
{
double Clamp01(double v)
{
  return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v);
}
}

void TransferFunction::Clear()
{
  this->X.clear();
  this->V.clear();
}

void TransferFunction::AddNode(double x, double r, double g, double b, double tau)
{
  const auto it = std::upper_bound(this->X.begin(), this->X.end(), x);
  const auto pos = std::distance(this->X.begin(), it);
  TFValue v;
  v.R = Clamp01(r);
  v.G = Clamp01(g);
  v.B = Clamp01(b);
  v.Tau = tau > 0.0 ? tau : 0.0;
  this->X.insert(it, x);
  this->V.insert(this->V.begin() + pos, v);
}

std::ptrdiff_t TransferFunction::FindInterval(double s) const
{
  const auto it = std::upper_bound(this->X.begin(), this->X.end(), s);
  return std::distance(this->X.begin(), it) - 1;
}

TFValue TransferFunction::EvaluateInInterval(std::ptrdiff_t k, double s) const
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

TFValue TransferFunction::Evaluate(double s) const
{
  return this->EvaluateInInterval(this->FindInterval(s), s);
}
}
