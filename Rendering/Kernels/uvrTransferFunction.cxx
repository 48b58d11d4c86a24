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

TFValue TransferFunction::Evaluate(double s) const
{
  return this->EvaluateInInterval(this->FindInterval(s), s);
}
}
