#include "uvrShading.h"
#include "uvrVector3.h"

#include <algorithm>
#include <cmath>

namespace uvr
{
double PiecewiseLinear::Evaluate(double x) const
{
  if (this->X.empty())
  {
    return 1.0;
  }
  if (x <= this->X.front())
  {
    return this->Y.front();
  }
  if (x >= this->X.back())
  {
    return this->Y.back();
  }
  const std::size_t k =
    static_cast<std::size_t>(std::upper_bound(this->X.begin(), this->X.end(), x) - this->X.begin());
  const double x0 = this->X[k - 1], x1 = this->X[k];
  const double w = x1 > x0 ? (x - x0) / (x1 - x0) : 1.0;
  return this->Y[k - 1] + w * (this->Y[k] - this->Y[k - 1]);
}

bool TetGradient(const double* const p[4], const double s[4], double g[3])
{
  // Rows e_k = p_k - p_0 and values ds_k = s_k - s_0: solve E g = ds by Cramer's rule.
  double e[3][3], ds[3];
  for (int k = 0; k < 3; ++k)
  {
    for (int c = 0; c < 3; ++c)
    {
      e[k][c] = p[k + 1][c] - p[0][c];
    }
    ds[k] = s[k + 1] - s[0];
  }
  double c0[3], c1[3], c2[3];
  Cross(e[1], e[2], c0);
  Cross(e[2], e[0], c1);
  Cross(e[0], e[1], c2);
  const double det = Dot(e[0], c0);
  if (!(std::fabs(det) > 0.0) || !std::isfinite(det))
  {
    g[0] = g[1] = g[2] = 0.0;
    return false;
  }
  for (int c = 0; c < 3; ++c)
  {
    g[c] = (ds[0] * c0[c] + ds[1] * c1[c] + ds[2] * c2[c]) / det;
  }
  return true;
}

void ShadingFactors(
  const ShadingSettings& shading, const double g[3], const double d[3], double a[3], double b[3])
{
  for (int c = 0; c < 3; ++c)
  {
    a[c] = shading.Ambient;
    b[c] = 0.0;
  }
  const double length = std::sqrt(Dot(g, g));
  if (!(length > 0.0) || !std::isfinite(length))
  {
    return;
  }
  const double n0[3] = { g[0] / length, g[1] / length, g[2] / length };
  const double v[3] = { -d[0], -d[1], -d[2] };
  for (const Light& light : shading.Lights)
  {
    const double* l = light.Direction;
    double ndotl = Dot(n0, l);
    const double sign = ndotl < 0.0 ? -1.0 : 1.0; // two-sided: the normal faces the light
    ndotl *= sign;
    double specular = 0.0;
    if (shading.Specular > 0.0)
    {
      double r[3];
      for (int c = 0; c < 3; ++c)
      {
        r[c] = 2.0 * ndotl * sign * n0[c] - l[c];
      }
      const double rdotv = Dot(r, v);
      specular = rdotv > 0.0 ? std::pow(rdotv, shading.SpecularPower) : 0.0;
    }
    for (int c = 0; c < 3; ++c)
    {
      a[c] += shading.Diffuse * light.Color[c] * ndotl;
      b[c] += shading.Specular * light.Color[c] * specular;
    }
  }
}
}
