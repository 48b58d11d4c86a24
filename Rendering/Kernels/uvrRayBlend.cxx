#include "uvrRayBlend.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace uvr
{
TransferFunction AbsorptionOnly(const TransferFunction& tf)
{
  TransferFunction black;
  for (std::size_t i = 0; i < tf.GetNumberOfNodes(); ++i)
  {
    black.AddNode(tf.GetNodeScalar(i), 0.0, 0.0, 0.0, tf.GetNodeValue(i).Tau);
  }
  return black;
}

void RayBlend::Add(double sFront, double sBack, double length)
{
  if (!(length > 0.0))
  {
    return;
  }
  const BlendMode mode = this->Settings->Mode;
  if (mode == BlendMode::MaximumIntensity || mode == BlendMode::MinimumIntensity)
  {
    const bool maximum = mode == BlendMode::MaximumIntensity;
    const double extreme = maximum ? std::max(sFront, sBack) : std::min(sFront, sBack);
    if (!this->Acc.Hit || (maximum ? extreme > this->Acc.Extreme : extreme < this->Acc.Extreme))
    {
      this->Acc.Extreme = extreme;
    }
    this->Acc.Hit = true;
    return;
  }
  this->Acc.Hit = true;
  double integral = 0.0, inRange = 0.0;
  this->Integrate(sFront, sBack, length, integral, inRange);
  this->Acc.Integral += integral;
  this->Acc.Length += inRange;
}

void RayBlend::Integrate(
  double sFront, double sBack, double length, double& integral, double& inRange) const
{
  const BlendSettings& settings = *this->Settings;
  const TransferFunction& tf = *this->TF;
  const bool average = settings.Mode == BlendMode::AverageIntensity;
  const double lo = average ? std::min(settings.AverageRange[0], settings.AverageRange[1])
                            : -std::numeric_limits<double>::infinity();
  const double hi = average ? std::max(settings.AverageRange[0], settings.AverageRange[1])
                            : std::numeric_limits<double>::infinity();
  const double width = settings.ScalarRange[1] - settings.ScalarRange[0];
  const double scale = average ? settings.OpacityUnitDistance : 1.0;
  const double ds = sBack - sFront;
  auto scalarAt = [&](double u) { return sFront + ds * u; };
  auto normalised = [&](double s)
  { return width > 0.0 ? (s - settings.ScalarRange[0]) / width : 0.0; };

  // The pieces between the nodes (and the ends of AverageRange) that the segment crosses; the
  // list is kept per thread, so a segment allocates nothing.
  thread_local std::vector<double> cuts;
  cuts.assign({ 0.0, 1.0 });
  auto addCut = [&](double x)
  {
    const double u = (x - sFront) / ds;
    if (u > 0.0 && u < 1.0)
    {
      cuts.push_back(u);
    }
  };
  if (ds != 0.0)
  {
    const double sMin = std::min(sFront, sBack), sMax = std::max(sFront, sBack);
    const std::ptrdiff_t first = std::max<std::ptrdiff_t>(tf.FindInterval(sMin), -1) + 1;
    const std::ptrdiff_t last = tf.FindInterval(sMax);
    for (std::ptrdiff_t k = first; k <= last; ++k)
    {
      addCut(tf.GetNodeScalar(static_cast<std::size_t>(k)));
    }
    if (average)
    {
      addCut(lo);
      addCut(hi);
    }
  }
  std::sort(cuts.begin(), cuts.end());
  const std::vector<double>& many = cuts;
  for (std::size_t p = 0; p + 1 < many.size(); ++p)
  {
    const double u0 = many[p], u1 = many[p + 1];
    if (!(u1 > u0))
    {
      continue;
    }
    const double um = 0.5 * (u0 + u1);
    const double sm = scalarAt(um);
    if (sm < lo || sm > hi)
    {
      continue;
    }
    const std::ptrdiff_t k = tf.FindInterval(sm);
    auto f = [&](double u)
    {
      const double s = scalarAt(u);
      return tf.EvaluateInInterval(k, s).Tau * scale * normalised(s);
    };
    const double pieceLength = length * (u1 - u0);
    integral += pieceLength / 6.0 * (f(u0) + 4.0 * f(um) + f(u1));
    inRange += pieceLength;
  }
}

RGBA ResolveBlend(
  const TransferFunction& tf, const BlendSettings& settings, const BlendAccumulation& acc)
{
  RGBA out;
  const BlendMode mode = settings.Mode;
  if (!acc.Hit)
  {
    return out;
  }
  if (mode == BlendMode::MaximumIntensity || mode == BlendMode::MinimumIntensity)
  {
    const TFValue v = tf.Evaluate(acc.Extreme);
    const double a = std::min(1.0, std::max(0.0, v.Tau * settings.OpacityUnitDistance));
    out.R = v.R * a;
    out.G = v.G * a;
    out.B = v.B * a;
    out.A = a;
    return out;
  }
  double grey = 0.0;
  if (mode == BlendMode::AverageIntensity)
  {
    if (!(acc.Length > 0.0))
    {
      return out;
    }
    grey = acc.Integral / acc.Length;
  }
  else
  {
    grey = acc.Integral;
  }
  grey = std::min(1.0, std::max(0.0, grey));
  out.R = out.G = out.B = grey;
  out.A = 1.0;
  return out;
}
}
