#include "uvrNativeCellWalk.h"
#include "uvrVector3.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace uvr
{
namespace
{
// Faces in VTK's local point numbering (voxels renumbered as hexahedra); a cyclic order each.
struct FaceTable
{
  int Count;
  int Size[6];
  int Vertex[6][4];
};
constexpr FaceTable kTetraFaces = { 4, { 3, 3, 3, 3, 0, 0 },
  { { 0, 1, 3, -1 }, { 1, 2, 3, -1 }, { 2, 0, 3, -1 }, { 0, 2, 1, -1 } } };
constexpr FaceTable kHexFaces = { 6, { 4, 4, 4, 4, 4, 4 },
  { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 }, { 0, 3, 2, 1 },
    { 4, 5, 6, 7 } } };
constexpr FaceTable kWedgeFaces = { 5, { 3, 3, 4, 4, 4, 0 },
  { { 0, 1, 2, -1 }, { 3, 5, 4, -1 }, { 0, 3, 4, 1 }, { 1, 4, 5, 2 }, { 2, 5, 3, 0 } } };
constexpr FaceTable kPyramidFaces = { 5, { 4, 3, 3, 3, 3, 0 },
  { { 0, 3, 2, 1 }, { 0, 1, 4, -1 }, { 1, 2, 4, -1 }, { 2, 3, 4, -1 }, { 3, 0, 4, -1 } } };

// Parametric corners, VTK's, per type (voxels renumbered as hexahedra).
const double kHexCorner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
  { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
const double kTetraCorner[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
const double kWedgeCorner[6][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 },
  { 0, 1, 1 } };
const double kPyramidCorner[5][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 },
  { 0, 0, 1 } };

// The id that `id` is joined to (itself where none).
std::int32_t JoinedId(
  const std::vector<std::pair<std::int32_t, std::int32_t>>& join, std::int32_t id)
{
  auto at = std::lower_bound(
    join.begin(), join.end(), std::make_pair(id, std::numeric_limits<std::int32_t>::min()));
  return at != join.end() && at->first == id ? at->second : id;
}

// A face's corners in the canonical order, as the cell's own vertex numbers, 3 bits each: a
// triangle sorted by point id, a quadrilateral from its smallest id towards the smaller of that
// point's two neighbours.
std::uint16_t CanonicalOrder(const std::int32_t* cellPoints, const FaceTable& table, int face)
{
  const int n = table.Size[face];
  const int* vertex = table.Vertex[face];
  int local[4];
  if (n == 3)
  {
    std::copy(vertex, vertex + 3, local);
    std::sort(
      local, local + 3, [cellPoints](int a, int b) { return cellPoints[a] < cellPoints[b]; });
  }
  else
  {
    int first = 0;
    for (int k = 1; k < 4; ++k)
    {
      if (cellPoints[vertex[k]] < cellPoints[vertex[first]])
      {
        first = k;
      }
    }
    const int step =
      cellPoints[vertex[(first + 1) % 4]] < cellPoints[vertex[(first + 3) % 4]] ? 1 : 3;
    for (int k = 0; k < 4; ++k)
    {
      local[k] = vertex[(first + step * k) % 4];
    }
  }
  std::uint16_t order = 0;
  for (int k = 0; k < n; ++k)
  {
    order = static_cast<std::uint16_t>(order | (local[k] << (3 * k)));
  }
  return order;
}

// What a cell's map is: curved; affine; a pyramid with a parallelogram base, whose collapsed
// coordinates ((1 - t) r, (1 - t) s, t) are affine in x.
constexpr unsigned char kCurved = 0, kAffine = 1, kCollapsedAffine = 2;

// Per face of the affine types, the face function c + g . r: 0 on the face, positive inside.
struct FaceFunction
{
  double C;
  double G[3];
};
constexpr FaceFunction kHexFunctions[6] = { { 0, { 1, 0, 0 } }, { 1, { -1, 0, 0 } },
  { 0, { 0, 1, 0 } }, { 1, { 0, -1, 0 } }, { 0, { 0, 0, 1 } }, { 1, { 0, 0, -1 } } };
constexpr FaceFunction kWedgeFunctions[5] = { { 0, { 0, 0, 1 } }, { 1, { 0, 0, -1 } },
  { 0, { 0, 1, 0 } }, { 1, { -1, -1, 0 } }, { 0, { 1, 0, 0 } } };
constexpr FaceFunction kTetraFunctions[4] = { { 0, { 0, 1, 0 } }, { 1, { -1, -1, -1 } },
  { 0, { 1, 0, 0 } }, { 0, { 0, 0, 1 } } };
// A pyramid's in its collapsed coordinates q = ((1 - t) r, (1 - t) s, t).
constexpr FaceFunction kPyramidFunctions[5] = { { 0, { 0, 0, 1 } }, { 0, { 0, 1, 0 } },
  { 1, { -1, 0, -1 } }, { 1, { 0, -1, -1 } }, { 0, { 1, 0, 0 } } };

// Face function f of a table known when compiling: its parts are 0 and +-1, so the zeros are
// skipped and the rest are additions (in the order of the general sum, so the same numbers).
template <const FaceFunction* Functions, int f>
inline double FaceSlope(const double x[3])
{
  constexpr FaceFunction fn = Functions[f];
  double sum = -0.0; // x + -0.0 is x
  if constexpr (fn.G[0] != 0.0)
  {
    sum = fn.G[0] * x[0];
  }
  if constexpr (fn.G[1] != 0.0)
  {
    sum += fn.G[1] * x[1];
  }
  if constexpr (fn.G[2] != 0.0)
  {
    sum += fn.G[2] * x[2];
  }
  return sum;
}
template <const FaceFunction* Functions, int f>
inline double FaceValue(const double r[3])
{
  constexpr FaceFunction fn = Functions[f];
  double value = fn.C;
  if constexpr (fn.G[0] != 0.0)
  {
    value += fn.G[0] * r[0];
  }
  if constexpr (fn.G[1] != 0.0)
  {
    value += fn.G[1] * r[1];
  }
  if constexpr (fn.G[2] != 0.0)
  {
    value += fn.G[2] * r[2];
  }
  return value;
}
// Calls visit(std::integral_constant<int, f>()) for f = 0 .. N - 1.
template <class Visit, int... F>
inline void ForEachFace(Visit& visit, std::integer_sequence<int, F...>)
{
  (visit(std::integral_constant<int, F>()), ...);
}

// visit(std::integral_constant<LinearCellType, T>()) for the walk's type T of `type` (one of
// its four; voxels are walked as hexahedra), returning what that returns.
template <class Visit>
inline decltype(auto) WithCellType(LinearCellType type, Visit&& visit)
{
  using Type = LinearCellType;
  switch (type)
  {
    case Type::Tetra:
      return visit(std::integral_constant<Type, Type::Tetra>());
    case Type::Wedge:
      return visit(std::integral_constant<Type, Type::Wedge>());
    case Type::Pyramid:
      return visit(std::integral_constant<Type, Type::Pyramid>());
    default:
      return visit(std::integral_constant<Type, Type::Hexahedron>());
  }
}

// What the walk needs of a type, found by one table lookup (the walk's types are 10 to 14, VTK's
// numbers; voxels are walked as hexahedra).
struct CellKind
{
  const FaceTable* FaceList;
  const double (*Corners)[3];
  const FaceFunction* Functions; ///< per face, of the affine map (a pyramid's: collapsed)
  double Centre[3];              ///< a point inside, where the Jacobian is kept
};
constexpr CellKind kKinds[5] = { { &kTetraFaces, kTetraCorner, kTetraFunctions,
                                   { 0.25, 0.25, 0.25 } },
  { &kHexFaces, kHexCorner, kHexFunctions, { 0.5, 0.5, 0.5 } },
  { &kHexFaces, kHexCorner, kHexFunctions, { 0.5, 0.5, 0.5 } },
  { &kWedgeFaces, kWedgeCorner, kWedgeFunctions, { 1.0 / 3.0, 1.0 / 3.0, 0.5 } },
  { &kPyramidFaces, kPyramidCorner, kPyramidFunctions, { 0.5, 0.5, 0.2 } } };

constexpr const CellKind& KindOf(LinearCellType type)
{
  return kKinds[static_cast<int>(type) - static_cast<int>(LinearCellType::Tetra)];
}
constexpr const FaceTable& Faces(LinearCellType type)
{
  return *KindOf(type).FaceList;
}
inline const double* Corner(LinearCellType type, int k)
{
  return KindOf(type).Corners[k];
}
inline const double* CentreOf(LinearCellType type)
{
  return KindOf(type).Centre;
}

// 1 / n for the small integers n that parametric corners' dot products give.
constexpr double kReciprocal[5] = { 0.0, 1.0, 0.5, 1.0 / 3.0, 0.25 };

// Face coordinates (u, v) moved onto the face of n corners (the unit square, or the triangle
// u, v >= 0, u + v <= 1) that rounding put beside it.
inline void KeepOnFace(int n, double& u, double& v)
{
  u = std::min(1.0, std::max(0.0, u));
  v = std::min(1.0, std::max(0.0, v));
  if (n == 3 && u + v > 1.0)
  {
    const double excess = 0.5 * (u + v - 1.0);
    u -= excess;
    v -= excess;
  }
}

// The coordinates (u, v) on a face of an affine type (its canonical corner order `order`, n
// corners) of the parametric point r on it, r - C0 = u (C1 - C0) + v (C_last - C0), kept on the
// face (rounding).
void FaceCoordinates(
  const CellKind& kind, std::uint16_t order, int n, const double r[3], double& u, double& v)
{
  const double* c0 = kind.Corners[order & 7];
  const double* c1 = kind.Corners[(order >> 3) & 7];
  const double* cl = kind.Corners[(order >> (3 * (n - 1))) & 7];
  double e1[3], e2[3], w[3];
  for (int a = 0; a < 3; ++a)
  {
    e1[a] = c1[a] - c0[a];
    e2[a] = cl[a] - c0[a];
    w[a] = r[a] - c0[a];
  }
  // The corners' differences are of 0s and 1s: |e|^2, the face functions' |g|^2 and the Gram
  // determinant are 1, 2 or 3, whose reciprocals are a table's.
  if (n == 4)
  {
    // The parametric quadrilaterals are rectangles: e1 and e2 are orthogonal.
    u = Dot(w, e1) * kReciprocal[static_cast<int>(Dot(e1, e1) + 0.5)];
    v = Dot(w, e2) * kReciprocal[static_cast<int>(Dot(e2, e2) + 0.5)];
  }
  else
  {
    const double a11 = Dot(e1, e1), a12 = Dot(e1, e2), a22 = Dot(e2, e2);
    const double b1 = Dot(w, e1), b2 = Dot(w, e2);
    const double inverseDet = kReciprocal[static_cast<int>(a11 * a22 - a12 * a12 + 0.5)];
    u = (a22 * b1 - a12 * b2) * inverseDet;
    v = (a11 * b2 - a12 * b1) * inverseDet;
  }
  KeepOnFace(n, u, v);
}

// A pyramid's parametric coordinates from its collapsed ones (at the apex, where every (r, s)
// is the same point, its centre line).
void FromCollapsed(const double q[3], double r[3])
{
  const double m = 1.0 - q[2];
  if (m > 1e-12)
  {
    r[0] = q[0] / m;
    r[1] = q[1] / m;
  }
  else
  {
    r[0] = r[1] = 0.5;
  }
  r[2] = q[2];
}

// Whether the cell's isoparametric map is affine: a tetrahedron; a hexahedron that is a
// parallelepiped; a wedge whose top triangle is a translate of its bottom one; for a pyramid,
// whether its base is a parallelogram (its collapsed coordinates are then affine) (to rounding).
bool IsAffine(LinearCellType type, const std::int32_t* ids, const double* points)
{
  auto x = [&](int k, int a) { return points[3 * static_cast<std::size_t>(ids[k]) + a]; };
  if (type == LinearCellType::Tetra)
  {
    return true;
  }
  if (type == LinearCellType::Pyramid)
  {
    double size = 0.0, gap = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      for (int k = 1; k < 5; ++k)
      {
        size = std::max(size, std::fabs(x(k, a) - x(0, a)));
      }
      gap = std::max(gap, std::fabs(x(0, a) - x(1, a) + x(2, a) - x(3, a)));
    }
    return gap <= 1e-12 * size;
  }
  double size = 0.0;
  const int n = type == LinearCellType::Wedge ? 6 : 8;
  for (int k = 1; k < n; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      size = std::max(size, std::fabs(x(k, a) - x(0, a)));
    }
  }
  const double tolerance = 1e-12 * size;
  // Differences that vanish for an affine map: (i, j, k, l) means x_i - x_j - x_k + x_l.
  static const int hex[4][4] = { { 2, 1, 3, 0 }, { 5, 1, 4, 0 }, { 7, 3, 4, 0 }, { 6, 2, 5, 1 } };
  static const int wedge[2][4] = { { 4, 1, 3, 0 }, { 5, 2, 3, 0 } };
  const int count = type == LinearCellType::Wedge ? 2 : 4;
  for (int q = 0; q < count; ++q)
  {
    const int* i = type == LinearCellType::Wedge ? wedge[q] : hex[q];
    for (int a = 0; a < 3; ++a)
    {
      if (std::fabs(x(i[0], a) - x(i[1], a) - x(i[2], a) + x(i[3], a)) > tolerance)
      {
        return false;
      }
    }
  }
  return true;
}

bool HasOpacity(const TransferFunction& tf, double lo, double hi)
{
  if (!(lo <= hi))
  {
    return false;
  }
  if (tf.Evaluate(lo).Tau > 0.0 || tf.Evaluate(hi).Tau > 0.0)
  {
    return true;
  }
  for (std::size_t i = 0; i < tf.GetNumberOfNodes(); ++i)
  {
    const double x = tf.GetNodeScalar(i);
    if (x > lo && x < hi && tf.GetNodeValue(i).Tau > 0.0)
    {
      return true;
    }
  }
  return false;
}
}

namespace
{
// p *= q for polynomials of degrees DP, DQ (coefficients from degree 0); p holds DP + DQ + 1.
template <int DP, int DQ>
void MultiplyPolynomial(double* p, const double* q)
{
  double product[DP + DQ + 1] = {};
  for (int i = 0; i <= DP; ++i)
  {
    for (int j = 0; j <= DQ; ++j)
    {
      product[i + j] += p[i] * q[j];
    }
  }
  std::copy(product, product + DP + DQ + 1, p);
}
}

namespace
{
// The interpolant as k0 + k1 r + k2 s + k3 t + k4 rs + k5 rt + k6 st + k7 rst (every type's
// shape functions lie in that span).
inline void InterpolantCoefficients(LinearCellType type, const double* v, double k[8])
{
  k[0] = v[0];
  for (int i = 1; i < 8; ++i)
  {
    k[i] = 0.0;
  }
  switch (type)
  {
    case LinearCellType::Tetra:
      k[1] = v[1] - v[0];
      k[2] = v[2] - v[0];
      k[3] = v[3] - v[0];
      break;
    case LinearCellType::Wedge:
      k[1] = v[1] - v[0];
      k[2] = v[2] - v[0];
      k[3] = v[3] - v[0];
      k[5] = v[4] - v[3] - v[1] + v[0];
      k[6] = v[5] - v[3] - v[2] + v[0];
      break;
    case LinearCellType::Pyramid:
      // (1 - t) B(r, s) + v4 t, B the base's bilinear interpolant.
      k[1] = v[1] - v[0];
      k[2] = v[3] - v[0];
      k[3] = v[4] - v[0];
      k[4] = v[0] - v[1] + v[2] - v[3];
      k[5] = -k[1];
      k[6] = -k[2];
      k[7] = -k[4];
      break;
    default:
      k[1] = v[1] - v[0];
      k[2] = v[3] - v[0];
      k[3] = v[4] - v[0];
      k[4] = v[0] - v[1] + v[2] - v[3];
      k[5] = v[0] - v[1] + v[5] - v[4];
      k[6] = v[0] - v[3] + v[7] - v[4];
      k[7] = -v[0] + v[1] - v[2] + v[3] + v[4] - v[5] + v[6] - v[7];
      break;
  }
}

// Along a straight path r = a + b x (an affine cell's): a cubic.
inline void CubicAlongStraightPath(const double k[8], const double path[3][3], double poly[7])
{
  const double a0 = path[0][0], a1 = path[1][0], a2 = path[2][0];
  const double b0 = path[0][1], b1 = path[1][1], b2 = path[2][1];
  const double rs1 = a0 * b1 + b0 * a1, rs2 = b0 * b1, rs0 = a0 * a1;
  poly[0] = k[0] + k[1] * a0 + k[2] * a1 + k[3] * a2 + k[4] * rs0 + k[5] * a0 * a2 +
    k[6] * a1 * a2 + k[7] * rs0 * a2;
  poly[1] = k[1] * b0 + k[2] * b1 + k[3] * b2 + k[4] * rs1 + k[5] * (a0 * b2 + b0 * a2) +
    k[6] * (a1 * b2 + b1 * a2) + k[7] * (rs0 * b2 + rs1 * a2);
  poly[2] = k[4] * rs2 + k[5] * b0 * b2 + k[6] * b1 * b2 + k[7] * (rs1 * b2 + rs2 * a2);
  poly[3] = k[7] * rs2 * b2;
  poly[4] = poly[5] = poly[6] = 0.0;
}
}

void NativeScalarAlongPath(
  LinearCellType type, const double* v, const double path[3][3], double poly[7])
{
  double k[8];
  InterpolantCoefficients(type, v, k);
  if (path[0][2] == 0.0 && path[1][2] == 0.0 && path[2][2] == 0.0)
  {
    CubicAlongStraightPath(k, path, poly);
    return;
  }
  double rs[7], rt[7], st[7], rst[7];
  std::copy(path[0], path[0] + 3, rs);
  MultiplyPolynomial<2, 2>(rs, path[1]);
  std::copy(path[0], path[0] + 3, rt);
  MultiplyPolynomial<2, 2>(rt, path[2]);
  std::copy(path[1], path[1] + 3, st);
  MultiplyPolynomial<2, 2>(st, path[2]);
  std::copy(rs, rs + 5, rst);
  MultiplyPolynomial<4, 2>(rst, path[2]);
  for (int d = 0; d < 7; ++d)
  {
    double c = k[7] * rst[d];
    if (d < 5)
    {
      c += k[4] * rs[d] + k[5] * rt[d] + k[6] * st[d];
    }
    if (d < 3)
    {
      c += k[1] * path[0][d] + k[2] * path[1][d] + k[3] * path[2][d];
    }
    poly[d] = d == 0 ? c + k[0] : c;
  }
}

namespace
{
// The interpolant from its coefficients (InterpolantCoefficients) at r.
inline double InterpolantAt(const double k[8], const double r[3])
{
  return k[0] + k[1] * r[0] + k[2] * r[1] + k[3] * r[2] +
    r[0] * (k[4] * r[1] + k[5] * r[2] + k[7] * r[1] * r[2]) + k[6] * r[1] * r[2];
}

// PathCurvatureBound from the interpolant's coefficients.
inline double CurvatureBoundAlong(const double k[8], const double path[3][3])
{
  // s'' = r'^T H r' + grad(s) . r'' along r(x) = a + b x + c x^2, for s in the span of
  // 1, r, s, t, rs, rt, st, rst: H has no diagonal and H_rs = k4 + k7 t (and so on), each
  // bounded with |r_a(x)| <= |a| + |b| + |c| and |r_a'(x)| <= |b| + 2 |c| on [0, 1].
  double R[3], V[3], C[3];
  for (int a = 0; a < 3; ++a)
  {
    R[a] = std::fabs(path[a][0]) + std::fabs(path[a][1]) + std::fabs(path[a][2]);
    V[a] = std::fabs(path[a][1]) + 2.0 * std::fabs(path[a][2]);
    C[a] = 2.0 * std::fabs(path[a][2]);
  }
  const double k4 = std::fabs(k[4]), k5 = std::fabs(k[5]), k6 = std::fabs(k[6]),
               k7 = std::fabs(k[7]);
  const double hrs = k4 + k7 * R[2], hrt = k5 + k7 * R[1], hst = k6 + k7 * R[0];
  const double gr = std::fabs(k[1]) + k4 * R[1] + k5 * R[2] + k7 * R[1] * R[2];
  const double gs = std::fabs(k[2]) + k4 * R[0] + k6 * R[2] + k7 * R[0] * R[2];
  const double gt = std::fabs(k[3]) + k5 * R[0] + k6 * R[1] + k7 * R[0] * R[1];
  return 2.0 * (hrs * V[0] * V[1] + hrt * V[0] * V[2] + hst * V[1] * V[2]) + gr * C[0] + gs * C[1] +
    gt * C[2];
}
}

double PathCurvatureBound(LinearCellType type, const double* cornerScalars, const double path[3][3])
{
  double k[8];
  InterpolantCoefficients(type, cornerScalars, k);
  return CurvatureBoundAlong(k, path);
}

double SecondDerivativeBound(const double poly[7])
{
  // p'' = 2 p2 + 6 p3 x + sum over d >= 4 of d (d - 1) p_d x^(d - 2): the linear part is largest
  // at an end, each further term at most |d (d - 1) p_d|.
  double bound = std::max(std::fabs(2.0 * poly[2]), std::fabs(2.0 * poly[2] + 6.0 * poly[3]));
  for (int d = 4; d < 7; ++d)
  {
    bound += d * (d - 1) * std::fabs(poly[d]);
  }
  return bound;
}

bool IsNativeCellType(int vtkType)
{
  return vtkType >= 10 && vtkType <= 14;
}

namespace
{
// f += sum of w[k] p[k] over the N points, each coordinate summed in the order of k (x and y
// side by side with SSE2: the same numbers).
template <int N>
inline void AddWeightedPoints(const double* w, const double* const* p, double f[3])
{
#if defined(__SSE2__)
  __m128d xy = _mm_loadu_pd(f);
  double z = f[2];
  for (int k = 0; k < N; ++k)
  {
    xy = _mm_add_pd(xy, _mm_mul_pd(_mm_set1_pd(w[k]), _mm_loadu_pd(p[k])));
    z += w[k] * p[k][2];
  }
  _mm_storeu_pd(f, xy);
  f[2] = z;
#else
  for (int k = 0; k < N; ++k)
  {
    for (int i = 0; i < 3; ++i)
    {
      f[i] += w[k] * p[k][i];
    }
  }
#endif
}

// The shape functions' values at r (no derivatives), for a type known when compiling: the walk's
// samples call these; ShapeFunctions adds the derivatives.
template <LinearCellType T>
inline void ShapeWeights(const double r[3], double* w)
{
  if constexpr (T == LinearCellType::Tetra)
  {
    w[0] = 1.0 - r[0] - r[1] - r[2];
    w[1] = r[0];
    w[2] = r[1];
    w[3] = r[2];
  }
  else if constexpr (T == LinearCellType::Wedge)
  {
    const double l[3] = { 1.0 - r[0] - r[1], r[0], r[1] };
    for (int k = 0; k < 3; ++k)
    {
      w[k] = l[k] * (1.0 - r[2]);
      w[k + 3] = l[k] * r[2];
    }
  }
  else if constexpr (T == LinearCellType::Pyramid)
  {
    const double rm = 1.0 - r[0], sm = 1.0 - r[1], tm = 1.0 - r[2];
    w[0] = rm * sm * tm;
    w[1] = r[0] * sm * tm;
    w[2] = r[0] * r[1] * tm;
    w[3] = rm * r[1] * tm;
    w[4] = r[2];
  }
  else
  {
    const double rm = 1.0 - r[0], sm = 1.0 - r[1], tm = 1.0 - r[2];
    const double a = rm * sm, b = r[0] * sm, c = r[0] * r[1], e = rm * r[1];
    w[0] = a * tm;
    w[1] = b * tm;
    w[2] = c * tm;
    w[3] = e * tm;
    w[4] = a * r[2];
    w[5] = b * r[2];
    w[6] = c * r[2];
    w[7] = e * r[2];
  }
}

void ShapeFunctions(LinearCellType type, const double r[3], double* w, double* d)
{
  switch (type)
  {
    case LinearCellType::Tetra:
      ShapeWeights<LinearCellType::Tetra>(r, w);
      if (d)
      {
        const double dd[12] = { -1, 1, 0, 0, -1, 0, 1, 0, -1, 0, 0, 1 };
        std::copy(dd, dd + 12, d);
      }
      return;
    case LinearCellType::Wedge:
    {
      ShapeWeights<LinearCellType::Wedge>(r, w);
      const double l[3] = { 1.0 - r[0] - r[1], r[0], r[1] };
      const double dlr[3] = { -1.0, 1.0, 0.0 }, dls[3] = { -1.0, 0.0, 1.0 };
      for (int k = 0; d && k < 3; ++k)
      {
        d[k] = dlr[k] * (1.0 - r[2]);
        d[k + 3] = dlr[k] * r[2];
        d[6 + k] = dls[k] * (1.0 - r[2]);
        d[6 + k + 3] = dls[k] * r[2];
        d[12 + k] = -l[k];
        d[12 + k + 3] = l[k];
      }
      return;
    }
    case LinearCellType::Pyramid:
    {
      ShapeWeights<LinearCellType::Pyramid>(r, w);
      if (d)
      {
        const double rm = 1.0 - r[0], sm = 1.0 - r[1], tm = 1.0 - r[2];
        const double dd[15] = { -sm * tm, sm * tm, r[1] * tm, -r[1] * tm, 0.0, //
          -rm * tm, -r[0] * tm, r[0] * tm, rm * tm, 0.0,                       //
          -rm * sm, -r[0] * sm, -r[0] * r[1], -rm * r[1], 1.0 };
        std::copy(dd, dd + 15, d);
      }
      return;
    }
    default:
      ShapeWeights<LinearCellType::Hexahedron>(r, w);
      for (int k = 0; d && k < 8; ++k)
      {
        double f[3], df[3];
        for (int a = 0; a < 3; ++a)
        {
          f[a] = kHexCorner[k][a] != 0.0 ? r[a] : 1.0 - r[a];
          df[a] = kHexCorner[k][a] != 0.0 ? 1.0 : -1.0;
        }
        d[k] = df[0] * f[1] * f[2];
        d[8 + k] = f[0] * df[1] * f[2];
        d[16 + k] = f[0] * f[1] * df[2];
      }
      return;
  }
}

}

namespace
{
// j[i][a] = d x_i / d r_a of the isoparametric map of the cell's n points at r.
void Jacobian(LinearCellType type, const double* const* points, const double r[3], double j[3][3])
{
  const int n = NumberOfCellNodes(type);
  double w[8], d[24];
  ShapeFunctions(type, r, w, d);
  for (int i = 0; i < 3; ++i)
  {
    for (int a = 0; a < 3; ++a)
    {
      j[i][a] = 0.0;
      for (int k = 0; k < n; ++k)
      {
        j[i][a] += d[a * n + k] * points[k][i];
      }
    }
  }
}

// The inverse of j by its adjugate; false for a singular or non-finite j.
bool Invert(const double j[3][3], double inverse[3][3])
{
  double adjugate[3][3];
  adjugate[0][0] = j[1][1] * j[2][2] - j[1][2] * j[2][1];
  adjugate[0][1] = j[0][2] * j[2][1] - j[0][1] * j[2][2];
  adjugate[0][2] = j[0][1] * j[1][2] - j[0][2] * j[1][1];
  adjugate[1][0] = j[1][2] * j[2][0] - j[1][0] * j[2][2];
  adjugate[1][1] = j[0][0] * j[2][2] - j[0][2] * j[2][0];
  adjugate[1][2] = j[0][2] * j[1][0] - j[0][0] * j[1][2];
  adjugate[2][0] = j[1][0] * j[2][1] - j[1][1] * j[2][0];
  adjugate[2][1] = j[0][1] * j[2][0] - j[0][0] * j[2][1];
  adjugate[2][2] = j[0][0] * j[1][1] - j[0][1] * j[1][0];
  const double det = j[0][0] * adjugate[0][0] + j[0][1] * adjugate[1][0] + j[0][2] * adjugate[2][0];
  if (!(std::fabs(det) > 0.0) || !std::isfinite(det))
  {
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    for (int b = 0; b < 3; ++b)
    {
      inverse[a][b] = adjugate[a][b] / det;
    }
  }
  return true;
}
}

void NativeShapeFunctions(LinearCellType type, const double r[3], double* w, double* d)
{
  ShapeFunctions(type, r, w, d);
}

bool NativeParametricCoordinates(
  LinearCellType type, const double* const* points, const double x[3], double r[3])
{
  const int n = NumberOfCellNodes(type);
  // Converged when the residual is at rounding level of the cell's size: a guess that is already
  // right (an affine cell's interpolated guess) costs one evaluation of the weights.
  double extent = 0.0;
  for (int k = 1; k < n; ++k)
  {
    for (int i = 0; i < 3; ++i)
    {
      extent = std::max(extent, std::fabs(points[k][i] - points[0][i]));
    }
  }
  // A residual of 1e-11 of the cell's size moves the scalar by as little of the cell's range,
  // far below the walk's tolerance; the second term is the rounding of coordinates far from 0.
  const double tolerance =
    1e-11 * extent + 1e-15 * (std::fabs(x[0]) + std::fabs(x[1]) + std::fabs(x[2]));
  double w[8];
  for (int iteration = 0; iteration < 20; ++iteration)
  {
    ShapeFunctions(type, r, w, nullptr);
    double f[3] = { -x[0], -x[1], -x[2] };
    for (int k = 0; k < n; ++k)
    {
      for (int i = 0; i < 3; ++i)
      {
        f[i] += w[k] * points[k][i];
      }
    }
    if (std::max({ std::fabs(f[0]), std::fabs(f[1]), std::fabs(f[2]) }) <= tolerance)
    {
      return true;
    }
    double j[3][3], inverse[3][3];
    Jacobian(type, points, r, j);
    if (!Invert(j, inverse))
    {
      return false;
    }
    double change = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      const double delta = -(inverse[a][0] * f[0] + inverse[a][1] * f[1] + inverse[a][2] * f[2]);
      r[a] += delta;
      change = std::max(change, std::fabs(delta));
    }
    if (change < 1e-12)
    {
      return true;
    }
  }
  return false;
}

struct NativeCellWalk::WalkRay
{
  double O[3];
  double D[3];
  double E1[3]; // with E2, an orthonormal basis of the plane orthogonal to D
  double E2[3];
  double TNear;
  double TFar;
  int I; // the pixel
  int J;
  double Margin;       // no smaller than any face's margin in IntersectFace's box test
  double Across[3][2]; // (E1[a], E2[a]): both coordinates across the ray at once
};

struct NativeCellWalk::Hit
{
  FaceHit At;
  std::int64_t Cell;
  int Face;
};

std::string NativeCellWalk::SetMesh(const NativeMeshView& mesh)
{
  this->Cells.clear();
  this->CellPoints.clear();
  this->Points.clear();
  this->BoundaryFaces.clear();
  this->BoundaryTurns.clear();
  this->FaceLinks.clear();
  this->NonManifoldFaces = 0;
  this->JoinedSeamFaces = 0;
  if (mesh.NumberOfPoints >= std::numeric_limits<std::int32_t>::max() ||
    mesh.NumberOfCells >= (std::int64_t(1) << 28))
  {
    return "The mesh has more points (2^31 - 1) or cells (2^28 - 1) than the native walk takes.";
  }
  const std::size_t nCells = static_cast<std::size_t>(mesh.NumberOfCells);
  CellRecord blank;
  blank.Neighbors.fill(-1);
  blank.FaceOrders.fill(0);
  blank.Inverse.fill(0.0);
  this->Cells.assign(nCells, blank);
  this->CellPoints.resize(nCells);
  for (std::size_t c = 0; c < nCells; ++c)
  {
    const int type = mesh.Types[c];
    if (!IsNativeCellType(type))
    {
      this->Cells.clear();
      this->CellPoints.clear();
      return "Cell " + std::to_string(c) + " has VTK cell type " + std::to_string(type) +
        ", which the native walk does not take (tetrahedra, voxels, hexahedra, wedges and "
        "pyramids only).";
    }
    const LinearCellType t = static_cast<LinearCellType>(type);
    const std::int64_t begin = mesh.Offsets[c], end = mesh.Offsets[c + 1];
    const int size = NumberOfCellNodes(t);
    if (end - begin != size)
    {
      this->Cells.clear();
      this->CellPoints.clear();
      return "Cell " + std::to_string(c) + " has " + std::to_string(end - begin) +
        " points where its type has " + std::to_string(size) + ".";
    }
    std::array<std::int32_t, 8> ids;
    ids.fill(-1);
    static const int kVoxelToHex[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
    for (int k = 0; k < size; ++k)
    {
      const std::int64_t id =
        mesh.Connectivity[begin + (t == LinearCellType::Voxel ? kVoxelToHex[k] : k)];
      if (id < 0 || id >= mesh.NumberOfPoints)
      {
        this->Cells.clear();
        this->CellPoints.clear();
        return "Cell " + std::to_string(c) + " uses point " + std::to_string(id) +
          ", beyond the mesh's " + std::to_string(mesh.NumberOfPoints) + " points.";
      }
      ids[k] = static_cast<std::int32_t>(id);
    }
    this->Cells[c].Type = t == LinearCellType::Voxel ? LinearCellType::Hexahedron : t;
    this->CellPoints[c] = ids;
  }
  this->Points.assign(mesh.Points, mesh.Points + 3 * mesh.NumberOfPoints);
  // Per face the canonical order of its corners (3 bits each); per cell whether its
  // isoparametric map is affine (the parametric coordinates are then linear along a ray).
  for (std::size_t c = 0; c < nCells; ++c)
  {
    const FaceTable& table = Faces(this->Cells[c].Type);
    for (int f = 0; f < table.Count; ++f)
    {
      this->Cells[c].FaceOrders[f] = CanonicalOrder(this->CellPoints[c].data(), table, f);
    }
    const bool pyramid = this->Cells[c].Type == LinearCellType::Pyramid;
    this->Cells[c].Affine =
      IsAffine(this->Cells[c].Type, this->CellPoints[c].data(), this->Points.data())
      ? (pyramid ? kCollapsedAffine : kAffine)
      : kCurved;
    const double* p[8];
    for (int k = 0; k < NumberOfCellNodes(this->Cells[c].Type); ++k)
    {
      p[k] = &this->Points[3 * static_cast<std::size_t>(this->CellPoints[c][k])];
    }
    double j[3][3], inverse[3][3];
    if (this->Cells[c].Affine == kCollapsedAffine)
    {
      // x = x0 + a (x1 - x0) + b (x3 - x0) + t (x4 - x0) in the collapsed coordinates (a, b, t).
      for (int i = 0; i < 3; ++i)
      {
        j[i][0] = p[1][i] - p[0][i];
        j[i][1] = p[3][i] - p[0][i];
        j[i][2] = p[4][i] - p[0][i];
      }
    }
    else
    {
      Jacobian(this->Cells[c].Type, p, CentreOf(this->Cells[c].Type), j);
    }
    std::array<double, 9>& stored = this->Cells[c].Inverse;
    if (Invert(j, inverse))
    {
      std::copy(&inverse[0][0], &inverse[0][0] + 9, stored.begin());
    }
    else
    {
      stored.fill(std::numeric_limits<double>::quiet_NaN());
    }
  }
  this->CoordinateScale = 0.0;
  for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
  {
    const double* x = mesh.Points + 3 * p;
    this->CoordinateScale =
      std::max(this->CoordinateScale, std::fabs(x[0]) + std::fabs(x[1]) + std::fabs(x[2]));
  }

  // Face matching: every face by its sorted point ids (a triangle's fourth is -1).
  std::vector<FaceKey> keys;
  keys.reserve(6 * nCells);
  for (std::size_t c = 0; c < nCells; ++c)
  {
    const FaceTable& table = Faces(this->Cells[c].Type);
    for (int f = 0; f < table.Count; ++f)
    {
      FaceKey key;
      key.Ids.fill(-1);
      for (int k = 0; k < table.Size[f]; ++k)
      {
        key.Ids[k] = this->CellPoints[c][table.Vertex[f][k]];
      }
      std::sort(key.Ids.begin(), key.Ids.begin() + table.Size[f]);
      key.Slot = 8 * static_cast<std::int64_t>(c) + f;
      keys.push_back(key);
    }
  }
  std::sort(keys.begin(), keys.end(), FaceKey::Before);
  for (std::size_t i = 0; i < keys.size();)
  {
    std::size_t j = i + 1;
    while (j < keys.size() && keys[j].Ids == keys[i].Ids)
    {
      ++j;
    }
    if (j - i == 2)
    {
      const std::int64_t a = keys[i].Slot, b = keys[i + 1].Slot;
      this->Cells[static_cast<std::size_t>(a / 8)].Neighbors[a % 8] = static_cast<std::int32_t>(b);
      this->Cells[static_cast<std::size_t>(b / 8)].Neighbors[b % 8] = static_cast<std::int32_t>(a);
    }
    else
    {
      this->NonManifoldFaces += j - i > 2 ? 1 : 0;
      for (std::size_t k = i; k < j; ++k)
      {
        this->BoundaryFaces.push_back(keys[k].Slot);
      }
    }
    i = j;
  }
  const PointJoin join = this->JoinSeams();
  this->LinkGluedFaces(join);
  std::sort(this->BoundaryFaces.begin(), this->BoundaryFaces.end());
  // Per boundary face, whether its corners in the canonical order turn about its outward normal
  // (+1) or against it (-1).
  this->BoundaryTurns.resize(this->BoundaryFaces.size());
  for (std::size_t f = 0; f < this->BoundaryFaces.size(); ++f)
  {
    const std::int64_t slot = this->BoundaryFaces[f];
    const std::size_t c = static_cast<std::size_t>(slot / 8);
    const int face = static_cast<int>(slot % 8);
    double outward[3], turn[3] = { 0.0, 0.0, 0.0 };
    this->OutwardNormal(slot / 8, face, outward);
    const std::uint16_t order = this->Cells[c].FaceOrders[face];
    const int n = Faces(this->Cells[c].Type).Size[face];
    for (int k = 0; k < n; ++k)
    {
      const double* p =
        &this->Points[3 * static_cast<std::size_t>(this->CellPoints[c][(order >> (3 * k)) & 7])];
      const double* q = &this->Points[3 *
        static_cast<std::size_t>(this->CellPoints[c][(order >> (3 * ((k + 1) % n))) & 7])];
      turn[0] += (p[1] - q[1]) * (p[2] + q[2]);
      turn[1] += (p[2] - q[2]) * (p[0] + q[0]);
      turn[2] += (p[0] - q[0]) * (p[1] + q[1]);
    }
    this->BoundaryTurns[f] = Dot(turn, outward) < 0.0 ? -1 : 1;
  }
  // The old mesh's scalars do not fit this one: nothing is visible until SetPointScalars or
  // SetCellScalars.
  this->PointScalars.clear();
  this->CellScalarValues.clear();
  this->UpdateVisibility();
  return std::string();
}

void NativeCellWalk::SetPointScalars(const double* scalars)
{
  const std::size_t n = this->Points.size() / 3;
  if (scalars)
  {
    this->PointScalars.assign(scalars, scalars + n);
  }
  else
  {
    this->PointScalars.assign(n, std::numeric_limits<double>::quiet_NaN());
  }
  this->UpdateVisibility();
}

void NativeCellWalk::SetCellScalars(const double* scalars)
{
  if (scalars)
  {
    this->CellScalarValues.assign(scalars, scalars + this->Cells.size());
  }
  else
  {
    this->CellScalarValues.clear();
  }
  this->UpdateVisibility();
}

void NativeCellWalk::SetTransferFunction(const TransferFunction& tf)
{
  this->TF = tf;
  this->AbsorptionTF = AbsorptionOnly(tf);
  this->UpdateVisibility();
}

void NativeCellWalk::SetBackground(double r, double g, double b)
{
  this->Background[0] = r;
  this->Background[1] = g;
  this->Background[2] = b;
}

void NativeCellWalk::UpdateVisibility()
{
  // Per cell: finite scalars, and some attenuation over their range (the interpolants are convex
  // combinations of the corners inside the cell).
  const std::size_t nCells = this->Cells.size();
  for (CellRecord& cell : this->Cells)
  {
    cell.Visible = 0;
    cell.Range = 0.0f;
  }
  const bool cellScalars = !this->CellScalarValues.empty();
  if (!cellScalars && this->PointScalars.size() != this->Points.size() / 3)
  {
    return;
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t c = 0; c < nCells; ++c)
  {
    double cLo = std::numeric_limits<double>::infinity(), cHi = -cLo;
    bool finite = true;
    if (cellScalars)
    {
      cLo = cHi = this->CellScalarValues[c];
      finite = std::isfinite(cLo);
    }
    else
    {
      for (int k = 0; k < NumberOfCellNodes(this->Cells[c].Type); ++k)
      {
        const double s = this->PointScalars[static_cast<std::size_t>(this->CellPoints[c][k])];
        finite = finite && std::isfinite(s);
        cLo = std::min(cLo, s);
        cHi = std::max(cHi, s);
      }
    }
    if (!finite)
    {
      continue;
    }
    lo = std::min(lo, cLo);
    hi = std::max(hi, cHi);
    this->Cells[c].Range = static_cast<float>(cHi - cLo);
    this->Cells[c].Visible =
      this->TF.GetNumberOfNodes() > 0 && HasOpacity(this->TF, cLo, cHi) ? 1 : 2;
  }
  // 1: integrated in every mode; 2: finite but transparent (skipped when compositing).
  this->ScalarSpan = hi > lo ? hi - lo : 1.0;
}

bool NativeCellWalk::SetView(const SampleView& view)
{
  this->Width = 0;
  this->Height = 0;
  this->Bins.Clear();
  if (!PixelRays::Make(view, this->Rays))
  {
    return false;
  }
  const int width = view.Width, height = view.Height;
  this->Width = width;
  this->Height = height;
  const std::size_t nFaces = this->BoundaryFaces.size();
  std::vector<PixelBox> boxes(nFaces); // X0 > X1 marks "not binned"
  std::vector<std::int64_t> unbounded;
  for (std::size_t f = 0; f < nFaces; ++f)
  {
    const std::int64_t slot = this->BoundaryFaces[f];
    const std::size_t c = static_cast<std::size_t>(slot / 8);
    const FaceTable& table = Faces(this->Cells[c].Type);
    const int face = static_cast<int>(slot % 8);
    const double* corners[4];
    for (int k = 0; k < table.Size[face]; ++k)
    {
      corners[k] =
        &this->Points[3 * static_cast<std::size_t>(this->CellPoints[c][table.Vertex[face][k]])];
    }
    PixelBox& box = boxes[f];
    const Footprint footprint = this->Rays->FaceFootprint(corners, table.Size[face], box);
    if (footprint != Footprint::Box)
    {
      box = PixelBox();
    }
    if (footprint == Footprint::Unbounded)
    {
      unbounded.push_back(static_cast<std::int64_t>(f));
    }
  }
  this->Bins.Build(width, height, boxes, std::move(unbounded));
  return true;
}

void NativeCellWalk::MakeRay(int i, int j, WalkRay& ray) const
{
  this->Rays->UnitRay(i + 0.5, j + 0.5, ray.O, ray.D, ray.TFar);
  ray.TNear = 0.0;
  if (this->FarLimits)
  {
    const double limit = this->FarLimits[static_cast<std::size_t>(j) * this->Width + i];
    if (limit < ray.TFar) // NaN compares false: no limit
    {
      ray.TFar = limit;
    }
  }
  ray.I = i;
  ray.J = j;
  // A face's two extents across the ray add up to at most twice the mesh's diameter, which is at
  // most twice CoordinateScale.
  ray.Margin = 4e-9 * this->CoordinateScale;
  // E1 orthogonal to D, from the axis D is least along.
  int axis = 0;
  for (int k = 1; k < 3; ++k)
  {
    if (std::fabs(ray.D[k]) < std::fabs(ray.D[axis]))
    {
      axis = k;
    }
  }
  double a[3] = { 0.0, 0.0, 0.0 };
  a[axis] = 1.0;
  Cross(ray.D, a, ray.E1);
  const double n = std::sqrt(Dot(ray.E1, ray.E1));
  for (double& c : ray.E1)
  {
    c /= n;
  }
  Cross(ray.D, ray.E1, ray.E2);
  for (int a = 0; a < 3; ++a)
  {
    ray.Across[a][0] = ray.E1[a];
    ray.Across[a][1] = ray.E2[a];
  }
}

double NativeCellWalk::DistanceOfDepth(int i, int j, double z) const
{
  if (!this->Rays)
  {
    return 0.0;
  }
  return this->Rays->DistanceOfDepth(i + 0.5, j + 0.5, z);
}

inline void NativeCellWalk::ProjectCorner(
  const WalkRay& ray, std::int64_t cell, int k, CellProjection& projection) const
{
  const double* p =
    &this
       ->Points[3 * static_cast<std::size_t>(this->CellPoints[static_cast<std::size_t>(cell)][k])];
  const double d[3] = { p[0] - ray.O[0], p[1] - ray.O[1], p[2] - ray.O[2] };
  double* q = projection.Q[k];
  const double m = ray.Margin;
#if defined(__SSE2__)
  // Both coordinates across the ray at once, each summed in Dot's order, and compared with the
  // margin at once (this runs for every corner of every curved step).
  __m128d across = _mm_mul_pd(_mm_set1_pd(d[0]), _mm_loadu_pd(ray.Across[0]));
  across = _mm_add_pd(across, _mm_mul_pd(_mm_set1_pd(d[1]), _mm_loadu_pd(ray.Across[1])));
  across = _mm_add_pd(across, _mm_mul_pd(_mm_set1_pd(d[2]), _mm_loadu_pd(ray.Across[2])));
  _mm_storeu_pd(q, across);
  q[2] = Dot(d, ray.D);
  const unsigned above =
    static_cast<unsigned>(_mm_movemask_pd(_mm_cmpgt_pd(across, _mm_set1_pd(m))));
  const unsigned below =
    static_cast<unsigned>(_mm_movemask_pd(_mm_cmplt_pd(across, _mm_set1_pd(-m))));
  projection.Sides[k] = above | (below << 2);
#else
  q[0] = Dot(d, ray.E1);
  q[1] = Dot(d, ray.E2);
  q[2] = Dot(d, ray.D);
  projection.Sides[k] =
    (q[0] > m ? 1u : 0u) | (q[1] > m ? 2u : 0u) | (q[0] < -m ? 4u : 0u) | (q[1] < -m ? 8u : 0u);
#endif
}

void NativeCellWalk::ProjectCell(
  const WalkRay& ray, std::int64_t cell, CellProjection& projection) const
{
  const int n = NumberOfCellNodes(this->Cells[static_cast<std::size_t>(cell)].Type);
  for (int k = 0; k < n; ++k)
  {
    this->ProjectCorner(ray, cell, k, projection);
  }
}

int NativeCellWalk::IntersectFace(
  const CellProjection& projection, std::int64_t cell, int face, FaceHit hits[2]) const
{
  const std::size_t c = static_cast<std::size_t>(cell);
  const std::uint16_t order = this->Cells[c].FaceOrders[face];
  return Faces(this->Cells[c].Type).Size[face] == 3 ? IntersectCorners<3>(projection, order, hits)
                                                    : IntersectCorners<4>(projection, order, hits);
}

template <int N>
int NativeCellWalk::IntersectCorners(
  const CellProjection& projection, std::uint16_t order, FaceHit hits[2])
{
  // Every corner was projected once for the ray (the same numbers from every cell that has it):
  // its two coordinates across the ray and its distance along it. The face's corners in the
  // canonical order make the same arithmetic from both cells that share it.
  constexpr int n = N;
  const double* q[4];
  for (int k = 0; k < n; ++k)
  {
    q[k] = projection.Q[(order >> (3 * k)) & 7];
  }
  // The ray is the origin of the projection. A box test first rejects most faces.
  double lo0 = q[0][0], hi0 = q[0][0], lo1 = q[0][1], hi1 = q[0][1];
  for (int k = 1; k < n; ++k)
  {
    lo0 = std::min(lo0, q[k][0]);
    hi0 = std::max(hi0, q[k][0]);
    lo1 = std::min(lo1, q[k][1]);
    hi1 = std::max(hi1, q[k][1]);
  }
  const double margin = 1e-9 * (hi0 - lo0 + hi1 - lo1);
  if (lo0 > margin || hi0 < -margin || lo1 > margin || hi1 < -margin)
  {
    return 0;
  }
  // Inclusive tests with a margin of 1e-9 in the face's own coordinates: a ray through an edge
  // crosses both faces that share it rather than neither.
  const double eps = 1e-9;
  if constexpr (N == 3)
  {
    // Solve q0 + u (q1 - q0) + v (q2 - q0) = 0 in the plane across the ray.
    const double e1x = q[1][0] - q[0][0], e1y = q[1][1] - q[0][1];
    const double e2x = q[2][0] - q[0][0], e2y = q[2][1] - q[0][1];
    const double det = e1x * e2y - e1y * e2x;
    if (!(std::fabs(det) > 0.0))
    {
      return 0;
    }
    const double u = (-q[0][0] * e2y + q[0][1] * e2x) / det;
    const double v = (-e1x * q[0][1] + e1y * q[0][0]) / det;
    if (u < -eps || v < -eps || u + v > 1.0 + eps)
    {
      return 0;
    }
    hits[0] = FaceHit{ q[0][2] + u * (q[1][2] - q[0][2]) + v * (q[2][2] - q[0][2]), u, v };
    return 1;
  }
  else
  {
    // The bilinear patch P(u, v) = q0 + u b + v c + u v a through q0 (0,0), q1 (1,0), q2 (1,1),
    // q3 (0,1): both coordinates across the ray vanish, two bilinear equations whose elimination
    // leaves a quadratic in u; the distance along the ray is the same bilinear form.
    double a[3], b[3], cc[3];
    for (int k = 0; k < 3; ++k)
    {
      a[k] = q[2][k] - q[1][k] - q[3][k] + q[0][k];
      b[k] = q[1][k] - q[0][k];
      cc[k] = q[3][k] - q[0][k];
    }
    const double A1 = a[0], B1 = b[0], C1 = cc[0], D1 = q[0][0];
    const double A2 = a[1], B2 = b[1], C2 = cc[1], D2 = q[0][1];
    const double qa = A1 * B2 - A2 * B1;
    const double qb = A1 * D2 - A2 * D1 + B2 * C1 - B1 * C2;
    const double qc = C1 * D2 - C2 * D1;
    double roots[2];
    int nRoots = 0;
    const double scale = std::fabs(qb) + std::fabs(qc);
    if (std::fabs(qa) <= 1e-12 * scale)
    {
      if (std::fabs(qb) > 0.0)
      {
        roots[nRoots++] = -qc / qb;
      }
    }
    else
    {
      const double disc = qb * qb - 4.0 * qa * qc;
      if (disc < 0.0)
      {
        return 0;
      }
      const double sq = std::sqrt(disc);
      const double root = -0.5 * (qb + (qb >= 0.0 ? sq : -sq));
      roots[nRoots++] = root / qa;
      if (root != 0.0)
      {
        roots[nRoots++] = qc / root;
      }
    }
    int count = 0;
    for (int r = 0; r < nRoots; ++r)
    {
      const double u = roots[r];
      if (!(u >= -eps && u <= 1.0 + eps))
      {
        continue;
      }
      const double d1 = A1 * u + C1, d2 = A2 * u + C2;
      double v;
      if (std::fabs(d1) >= std::fabs(d2))
      {
        if (!(std::fabs(d1) > 0.0))
        {
          continue;
        }
        v = -(B1 * u + D1) / d1;
      }
      else
      {
        v = -(B2 * u + D2) / d2;
      }
      if (!(v >= -eps && v <= 1.0 + eps))
      {
        continue;
      }
      hits[count++] = FaceHit{ q[0][2] + u * b[2] + v * cc[2] + u * v * a[2], u, v };
    }
    if (count == 2 && hits[1].T < hits[0].T)
    {
      std::swap(hits[0], hits[1]);
    }
    return count;
  }
}

std::vector<NativeCellWalk::FaceKey> NativeCellWalk::BoundaryKeys(const PointJoin& join) const
{
  std::vector<FaceKey> keys;
  keys.reserve(this->BoundaryFaces.size());
  for (const std::int64_t slot : this->BoundaryFaces)
  {
    FaceKey key{ { -1, -1, -1, -1 }, slot };
    const int n = this->CanonicalIds(slot, key.Ids.data());
    for (int k = 0; k < n; ++k)
    {
      key.Ids[k] = JoinedId(join, key.Ids[k]);
    }
    std::sort(key.Ids.begin(), key.Ids.begin() + n);
    keys.push_back(key);
  }
  std::sort(keys.begin(), keys.end(), FaceKey::Before);
  return keys;
}

NativeCellWalk::PointJoin NativeCellWalk::JoinSeams()
{
  // The boundary faces' points, and among them those of exactly equal (finite) coordinates: each
  // is joined to the smallest id of its coordinates.
  std::vector<std::int32_t> ids;
  for (const std::int64_t slot : this->BoundaryFaces)
  {
    std::int32_t face[4];
    const int n = this->CanonicalIds(slot, face);
    ids.insert(ids.end(), face, face + n);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const double* x = this->Points.data();
  ids.erase(std::remove_if(ids.begin(), ids.end(),
              [x](std::int32_t id)
              {
                const double* p = x + 3 * static_cast<std::size_t>(id);
                return !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
              }),
    ids.end());
  auto coordinates = [x](std::int32_t id)
  {
    const double* p = x + 3 * static_cast<std::size_t>(id);
    return std::array<double, 3>{ p[0], p[1], p[2] };
  };
  std::stable_sort(ids.begin(), ids.end(),
    [&](std::int32_t a, std::int32_t b) { return coordinates(a) < coordinates(b); });
  PointJoin joined; // (id, the id it is joined to)
  for (std::size_t i = 0; i < ids.size();)
  {
    std::size_t j = i + 1;
    while (j < ids.size() && coordinates(ids[j]) == coordinates(ids[i]))
    {
      joined.emplace_back(ids[j], ids[i]); // ids ascend within equal coordinates
      ++j;
    }
    i = j;
  }
  if (joined.empty())
  {
    return joined;
  }
  std::sort(joined.begin(), joined.end());
  // The boundary faces matched again by their joined ids; a pair from two cells on either side
  // of it is joined.
  const std::vector<FaceKey> keys = this->BoundaryKeys(joined);
  std::vector<std::int64_t> seam;
  for (std::size_t i = 0; i < keys.size();)
  {
    std::size_t j = i + 1;
    while (j < keys.size() && keys[j].Ids == keys[i].Ids)
    {
      ++j;
    }
    const std::int64_t a = keys[i].Slot, b = keys[i + 1 < j ? i + 1 : i].Slot;
    const std::array<std::int32_t, 4>& face = keys[i].Ids;
    // (Not a face that the join collapses: its canonical order would not be unique.)
    bool pair = j - i == 2 && a / 8 != b / 8 && face[0] != face[1] && face[1] != face[2] &&
      (face[3] < 0 || face[2] != face[3]);
    if (pair)
    {
      double na[3], nb[3];
      this->OutwardNormal(a / 8, static_cast<int>(a % 8), na);
      this->OutwardNormal(b / 8, static_cast<int>(b % 8), nb);
      pair = Dot(na, nb) < 0.0; // the two cells on either side, not overlapping
    }
    if (pair)
    {
      for (const std::int64_t slot : { a, b })
      {
        // Both sides' canonical order from the joined ids: the same corners in the same order.
        const std::size_t c = static_cast<std::size_t>(slot / 8);
        const int face = static_cast<int>(slot % 8);
        std::int32_t cellIds[8];
        for (int k = 0; k < 8; ++k)
        {
          cellIds[k] = this->CellPoints[c][k] < 0 ? -1 : JoinedId(joined, this->CellPoints[c][k]);
        }
        this->Cells[c].FaceOrders[face] = CanonicalOrder(cellIds, Faces(this->Cells[c].Type), face);
        seam.push_back(slot);
      }
      this->Cells[static_cast<std::size_t>(a / 8)].Neighbors[a % 8] = static_cast<std::int32_t>(b);
      this->Cells[static_cast<std::size_t>(b / 8)].Neighbors[b % 8] = static_cast<std::int32_t>(a);
    }
    i = j;
  }
  this->JoinedSeamFaces = static_cast<std::int64_t>(seam.size());
  std::sort(seam.begin(), seam.end());
  this->BoundaryFaces.erase(
    std::remove_if(this->BoundaryFaces.begin(), this->BoundaryFaces.end(),
      [&seam](std::int64_t slot) { return std::binary_search(seam.begin(), seam.end(), slot); }),
    this->BoundaryFaces.end());
  return joined;
}

void NativeCellWalk::LinkGluedFaces(const PointJoin& join)
{
  const std::vector<FaceKey> keys = this->BoundaryKeys(join);
  // The slot of the one face with these sorted ids; -1 if none or shared.
  auto findFace = [&keys](const std::array<std::int32_t, 4>& ids)
  {
    auto at = std::lower_bound(keys.begin(), keys.end(), ids,
      [](const FaceKey& key, const std::array<std::int32_t, 4>& value) { return key.Ids < value; });
    if (at == keys.end() || at->Ids != ids || (at + 1 != keys.end() && (at + 1)->Ids == ids))
    {
      return std::int64_t(-1);
    }
    return at->Slot;
  };
  // An unshared quadrilateral whose four points two unshared triangles on its other side cover
  // (split by either diagonal) is linked to them, and each of them to it; they stop being
  // boundary faces.
  this->FaceLinks.clear();
  std::vector<std::int64_t> linked;
  for (const std::int64_t slot : this->BoundaryFaces)
  {
    const std::size_t c = static_cast<std::size_t>(slot / 8);
    const int face = static_cast<int>(slot % 8);
    const FaceTable& table = Faces(this->Cells[c].Type);
    if (table.Size[face] != 4 || this->Cells[c].Neighbors[face] != -1)
    {
      continue;
    }
    std::int32_t p[4];
    for (int k = 0; k < 4; ++k)
    {
      p[k] = JoinedId(join, this->CellPoints[c][table.Vertex[face][k]]);
    }
    double outward[3];
    this->OutwardNormal(slot / 8, face, outward);
    for (int diagonal = 0; diagonal < 2; ++diagonal)
    {
      std::int64_t halves[2];
      bool glued = true;
      for (int h = 0; h < 2; ++h)
      {
        // Diagonal 0: (p0 p1 p2) and (p0 p2 p3); diagonal 1: (p1 p2 p3) and (p1 p3 p0).
        const int a = diagonal, b = diagonal + 1 + h, c2 = (diagonal + 2 + h) % 4;
        std::array<std::int32_t, 4> ids = { p[a], p[b], p[c2], -1 };
        std::sort(ids.begin(), ids.begin() + 3);
        halves[h] = findFace(ids);
        if (halves[h] < 0 ||
          this->Cells[static_cast<std::size_t>(halves[h] / 8)].Neighbors[halves[h] % 8] != -1)
        {
          glued = false;
          break;
        }
        double across[3];
        this->OutwardNormal(halves[h] / 8, static_cast<int>(halves[h] % 8), across);
        glued = Dot(across, outward) < 0.0; // on the quadrilateral's other side
        if (!glued)
        {
          break;
        }
      }
      if (!glued)
      {
        continue;
      }
      // Per triangle the quadrilateral's corners (positions in its canonical order) at the
      // triangle's canonical corners; and whether the quadrilateral is a parallelogram, on
      // which its coordinates and the triangles' are affine in each other.
      std::int32_t quad[4], joinedQuad[4];
      this->CanonicalIds(slot, quad);
      for (int k = 0; k < 4; ++k)
      {
        joinedQuad[k] = JoinedId(join, quad[k]);
      }
      std::uint8_t corners[2] = { 0, 0 };
      for (int h = 0; h < 2; ++h)
      {
        std::int32_t triangle[4];
        this->CanonicalIds(halves[h], triangle);
        for (int k = 0; k < 3; ++k)
        {
          const int at = static_cast<int>(
            std::find(joinedQuad, joinedQuad + 4, JoinedId(join, triangle[k])) - joinedQuad);
          corners[h] = static_cast<std::uint8_t>(corners[h] | (at << (2 * k)));
        }
      }
      bool flat = true;
      {
        const auto x = [this, &quad](int k, int a)
        { return this->Points[3 * static_cast<std::size_t>(quad[k]) + a]; };
        for (int a = 0; a < 3; ++a)
        {
          const double edges = std::fabs(x(1, a) - x(0, a)) + std::fabs(x(3, a) - x(0, a));
          const double size = std::fabs(x(0, a)) + std::fabs(x(2, a));
          flat =
            flat && std::fabs(x(0, a) + x(2, a) - x(1, a) - x(3, a)) <= 1e-9 * edges + 1e-15 * size;
        }
      }
      const auto link = [&](std::int64_t from, std::int64_t to0, std::int64_t to1,
                          std::uint8_t corners0, std::uint8_t corners1)
      {
        this->Cells[static_cast<std::size_t>(from / 8)].Neighbors[from % 8] =
          -2 - static_cast<std::int32_t>(this->FaceLinks.size());
        FaceLink entry;
        entry.Across = { static_cast<std::int32_t>(to0), static_cast<std::int32_t>(to1) };
        entry.Corners = { corners0, corners1 };
        entry.Parallelogram = flat;
        this->FaceLinks.push_back(entry);
      };
      link(slot, halves[0], halves[1], corners[0], corners[1]);
      link(halves[0], slot, -1, corners[0], 0);
      link(halves[1], slot, -1, corners[1], 0);
      linked.insert(linked.end(), { slot, halves[0], halves[1] });
      break;
    }
  }
  std::sort(linked.begin(), linked.end());
  auto isLinked = [&linked](std::int64_t slot)
  { return std::binary_search(linked.begin(), linked.end(), slot); };
  this->BoundaryFaces.erase(
    std::remove_if(this->BoundaryFaces.begin(), this->BoundaryFaces.end(), isLinked),
    this->BoundaryFaces.end());
}

bool NativeCellWalk::CrossLink(const WalkRay& ray, std::int32_t link, const FaceHit& out,
  std::int64_t& cell, int& face, FaceHit& in) const
{
  const FaceLink& glued = this->FaceLinks[static_cast<std::size_t>(link)];
  // The quadrilateral's coordinates of corner k of the triangle of `corners`.
  auto corner = [](std::uint8_t corners, int k, double& u, double& v)
  {
    const int at = (corners >> (2 * k)) & 3; // (0, 0), (1, 0), (1, 1), (0, 1)
    u = at == 1 || at == 2 ? 1.0 : 0.0;
    v = at >= 2 ? 1.0 : 0.0;
  };
  if (glued.Parallelogram)
  {
    // On a parallelogram the crossing's coordinates carry over from face to face affinely.
    double u[3], v[3];
    if (glued.Across[1] < 0)
    {
      // From a triangle to its quadrilateral: the point of the triangle's coordinates.
      for (int k = 0; k < 3; ++k)
      {
        corner(glued.Corners[0], k, u[k], v[k]);
      }
      const double a = out.U, b = out.V;
      in = FaceHit{ out.T, u[0] + a * (u[1] - u[0]) + b * (u[2] - u[0]),
        v[0] + a * (v[1] - v[0]) + b * (v[2] - v[0]) };
      KeepOnFace(4, in.U, in.V);
      cell = glued.Across[0] / 8;
      face = glued.Across[0] % 8;
      return true;
    }
    // From the quadrilateral: the triangle that holds its point (the least outside, rounding).
    double least = std::numeric_limits<double>::infinity();
    for (int h = 0; h < 2; ++h)
    {
      for (int k = 0; k < 3; ++k)
      {
        corner(glued.Corners[h], k, u[k], v[k]);
      }
      const double e1u = u[1] - u[0], e1v = v[1] - v[0], e2u = u[2] - u[0], e2v = v[2] - v[0];
      const double wu = out.U - u[0], wv = out.V - v[0];
      const double det = e1u * e2v - e1v * e2u; // +-1: three corners of the unit square
      double a = (wu * e2v - wv * e2u) / det, b = (e1u * wv - e1v * wu) / det;
      const double outside = std::max({ 0.0, -a, -b, a + b - 1.0 });
      if (outside < least)
      {
        least = outside;
        KeepOnFace(3, a, b);
        in = FaceHit{ out.T, a, b };
        cell = glued.Across[h] / 8;
        face = glued.Across[h] % 8;
      }
    }
    return true;
  }
  // Otherwise the crossing is found again on the faces across, from their own corners; the
  // nearest to the exit is taken at the exit's t (no gap, no overlap between the glued cells).
  double gap = std::numeric_limits<double>::infinity();
  for (const std::int32_t slot : glued.Across)
  {
    if (slot >= 0 && this->NearestCrossing(ray, slot, out.T, gap, in))
    {
      cell = slot / 8;
      face = slot % 8;
    }
  }
  if (!(gap < std::numeric_limits<double>::infinity()))
  {
    return false;
  }
  in.T = out.T;
  return true;
}

int NativeCellWalk::CanonicalIds(std::int64_t slot, std::int32_t ids[4]) const
{
  const std::size_t c = static_cast<std::size_t>(slot / 8);
  const int face = static_cast<int>(slot % 8);
  const std::uint16_t order = this->Cells[c].FaceOrders[face];
  const int n = Faces(this->Cells[c].Type).Size[face];
  for (int k = 0; k < n; ++k)
  {
    ids[k] = this->CellPoints[c][(order >> (3 * k)) & 7];
  }
  return n;
}

inline bool NativeCellWalk::TakesRayPoint(std::size_t c) const
{
  return this->Cells[c].Affine != kCurved && !std::isnan(this->Cells[c].Inverse[0]);
}

void NativeCellWalk::RecoverFaceCoordinates(
  const WalkRay& ray, std::int64_t cell, int face, FaceHit& in) const
{
  // The crossing found again on the face, the nearest to the ray's point; where rounding at an
  // edge misses the face, the ray's point through the inverse map, put on the face.
  double gap = std::numeric_limits<double>::infinity();
  FaceHit hit;
  if (this->NearestCrossing(ray, 8 * cell + face, in.T, gap, hit))
  {
    in.U = hit.U;
    in.V = hit.V;
    return;
  }
  const std::size_t c = static_cast<std::size_t>(cell);
  double r[3];
  this->RayPointParametric(ray, c, in.T, r);
  const CellKind& kind = KindOf(this->Cells[c].Type);
  FaceCoordinates(kind, this->Cells[c].FaceOrders[face], kind.FaceList->Size[face], r, in.U, in.V);
}

bool NativeCellWalk::NearestCrossing(
  const WalkRay& ray, std::int64_t slot, double t, double& gap, FaceHit& nearest) const
{
  CellProjection projection;
  FaceHit hits[2];
  const int n = this->CrossFace(ray, slot, projection, hits);
  bool nearer = false;
  for (int k = 0; k < n; ++k)
  {
    if (std::fabs(hits[k].T - t) < gap)
    {
      gap = std::fabs(hits[k].T - t);
      nearest = hits[k];
      nearer = true;
    }
  }
  return nearer;
}

inline void NativeCellWalk::RayPointParametric(
  const WalkRay& ray, std::size_t c, double t, double r[3]) const
{
  // Corner 0 is the parametric origin of every type (a pyramid's collapsed coordinates included).
  const double* inverse = this->Cells[c].Inverse.data();
  const double* p0 = &this->Points[3 * static_cast<std::size_t>(this->CellPoints[c][0])];
  const double d[3] = { ray.O[0] + t * ray.D[0] - p0[0], ray.O[1] + t * ray.D[1] - p0[1],
    ray.O[2] + t * ray.D[2] - p0[2] };
  for (int a = 0; a < 3; ++a)
  {
    r[a] = inverse[3 * a] * d[0] + inverse[3 * a + 1] * d[1] + inverse[3 * a + 2] * d[2];
  }
}

int NativeCellWalk::CrossFace(
  const WalkRay& ray, std::int64_t slot, CellProjection& projection, FaceHit hits[2]) const
{
  const std::size_t c = static_cast<std::size_t>(slot / 8);
  const int face = static_cast<int>(slot % 8);
  const std::uint16_t order = this->Cells[c].FaceOrders[face];
  for (int k = 0; k < Faces(this->Cells[c].Type).Size[face]; ++k)
  {
    this->ProjectCorner(ray, slot / 8, (order >> (3 * k)) & 7, projection);
  }
  return this->IntersectFace(projection, slot / 8, face, hits);
}

void NativeCellWalk::OutwardNormal(std::int64_t cell, int face, double out[3]) const
{
  // The face's normal (Newell's, over its corners) turned away from the cell's centroid.
  const std::size_t c = static_cast<std::size_t>(cell);
  const FaceTable& table = Faces(this->Cells[c].Type);
  const int n = table.Size[face];
  double normal[3] = { 0.0, 0.0, 0.0 }, faceCentre[3] = { 0.0, 0.0, 0.0 };
  for (int k = 0; k < n; ++k)
  {
    const double* p =
      &this->Points[3 * static_cast<std::size_t>(this->CellPoints[c][table.Vertex[face][k]])];
    const double* q = &this->Points[3 *
      static_cast<std::size_t>(this->CellPoints[c][table.Vertex[face][(k + 1) % n]])];
    normal[0] += (p[1] - q[1]) * (p[2] + q[2]);
    normal[1] += (p[2] - q[2]) * (p[0] + q[0]);
    normal[2] += (p[0] - q[0]) * (p[1] + q[1]);
    for (int a = 0; a < 3; ++a)
    {
      faceCentre[a] += p[a] / n;
    }
  }
  const int size = NumberOfCellNodes(this->Cells[c].Type);
  double outward[3];
  for (int a = 0; a < 3; ++a)
  {
    double centre = 0.0;
    for (int k = 0; k < size; ++k)
    {
      centre += this->Points[3 * static_cast<std::size_t>(this->CellPoints[c][k]) + a];
    }
    outward[a] = faceCentre[a] - centre / size;
  }
  const double side = Dot(normal, outward) < 0.0 ? -1.0 : 1.0;
  for (int a = 0; a < 3; ++a)
  {
    out[a] = side * normal[a];
  }
}

template <LinearCellType T>
bool NativeCellWalk::FaceParametric(
  std::int64_t cell, int face, double u, double v, double r[3]) const
{
  const CellRecord& record = this->Cells[static_cast<std::size_t>(cell)];
  const CellKind& kind = KindOf(T);
  const std::uint16_t order = record.FaceOrders[face];
  // A hexahedron's faces are all quadrilaterals, a tetrahedron's all triangles.
  const int n = T == LinearCellType::Hexahedron ? 4
    : T == LinearCellType::Tetra                ? 3
                                                : Faces(T).Size[face];
  const double* c0 = kind.Corners[order & 7];
  const double* c1 = kind.Corners[(order >> 3) & 7];
  const double* cl = kind.Corners[(order >> (3 * (n - 1))) & 7];
  if (T == LinearCellType::Pyramid && n == 3)
  {
    // On a triangle (a, b, apex) the map is (1 - t) ((1 - f) x_a + f x_b) + t x_apex: t is the
    // apex's weight, f the ratio of the base corners' weights.
    const double* corner[3] = { c0, c1, cl };
    const double w[3] = { std::max(0.0, 1.0 - u - v), u, v };
    double base[2] = { 0.0, 0.0 }, apex = 0.0;
    for (int k = 0; k < 3; ++k)
    {
      if (corner[k][2] != 0.0)
      {
        apex = w[k];
        continue;
      }
      base[0] += w[k] * corner[k][0];
      base[1] += w[k] * corner[k][1];
    }
    const double q[3] = { base[0], base[1], apex };
    FromCollapsed(q, r);
    return true;
  }
  // Every type's parametric faces are triangles and parallelograms (a quadrilateral's opposite
  // corner is c1 + c_last - c0), on which the bilinear map is this affine one.
  for (int a = 0; a < 3; ++a)
  {
    r[a] = c0[a] + u * (c1[a] - c0[a]) + v * (cl[a] - c0[a]);
  }
  return true;
}

template <LinearCellType T>
void NativeCellWalk::PrepareSamples(std::int64_t cell, CellSamples& samples, bool points) const
{
  const std::size_t c = static_cast<std::size_t>(cell);
  const double* inverse = this->Cells[c].Inverse.data();
  samples.Inverse = std::isnan(inverse[0]) ? nullptr : inverse;
  samples.Collapsed =
    T == LinearCellType::Pyramid && this->Cells[c].Affine == kCollapsedAffine && samples.Inverse;
  samples.Extent = -1.0;
  const std::int32_t* ids = this->CellPoints[c].data();
  for (int k = 0; k < NumberOfCellNodes(T); ++k)
  {
    samples.S[k] = this->PointScalars[static_cast<std::size_t>(ids[k])];
  }
  for (int k = 0; points && k < NumberOfCellNodes(T); ++k)
  {
    samples.P[k] = &this->Points[3 * static_cast<std::size_t>(ids[k])];
  }
}

template <LinearCellType T>
double NativeCellWalk::SampleScalar(
  const CellSamples& samples, const WalkRay& ray, double t, double r[3], bool exact) const
{
  constexpr int n = NumberOfCellNodes(T);
  double w[8];
  if (!exact)
  {
    const double x[3] = { ray.O[0] + t * ray.D[0], ray.O[1] + t * ray.D[1],
      ray.O[2] + t * ray.D[2] };
    bool converged = false;
    if (T == LinearCellType::Pyramid && samples.Collapsed)
    {
      // Closed form: the collapsed coordinates are affine in x.
      const double d[3] = { x[0] - samples.P[0][0], x[1] - samples.P[0][1],
        x[2] - samples.P[0][2] };
      double q[3];
      for (int a = 0; a < 3; ++a)
      {
        q[a] = samples.Inverse[3 * a] * d[0] + samples.Inverse[3 * a + 1] * d[1] +
          samples.Inverse[3 * a + 2] * d[2];
      }
      FromCollapsed(q, r);
      converged = true;
    }
    else if (samples.Inverse)
    {
      // Newton's method with the Jacobian of the cell's centre: within one cell it barely
      // changes, and each step then costs the weights alone. Converged at a residual of 1e-9 of
      // the cell's size: the scalar is then within 1e-9 of the cell's range of the exact one,
      // far below the walk's tolerance.
      if (samples.Extent < 0.0)
      {
        samples.Extent = 0.0;
        for (int k = 1; k < n; ++k)
        {
          for (int i = 0; i < 3; ++i)
          {
            samples.Extent = std::max(samples.Extent, std::fabs(samples.P[k][i] - samples.P[0][i]));
          }
        }
      }
      const double tolerance =
        1e-9 * samples.Extent + 1e-15 * (std::fabs(x[0]) + std::fabs(x[1]) + std::fabs(x[2]));
      for (int iteration = 0; iteration < 8; ++iteration)
      {
        ShapeWeights<T>(r, w);
        double f[3] = { -x[0], -x[1], -x[2] };
        AddWeightedPoints<n>(w, samples.P, f);
        if (std::max({ std::fabs(f[0]), std::fabs(f[1]), std::fabs(f[2]) }) <= tolerance)
        {
          // w are r's weights.
          double s = 0.0;
          for (int k = 0; k < n; ++k)
          {
            s += w[k] * samples.S[k];
          }
          return s;
        }
        for (int a = 0; a < 3; ++a)
        {
          r[a] -= samples.Inverse[3 * a] * f[0] + samples.Inverse[3 * a + 1] * f[1] +
            samples.Inverse[3 * a + 2] * f[2];
        }
      }
    }
    if (!converged)
    {
      NativeParametricCoordinates(T, samples.P, x, r);
    }
  }
  ShapeWeights<T>(r, w);
  double s = 0.0;
  for (int k = 0; k < n; ++k)
  {
    s += w[k] * samples.S[k];
  }
  return s;
}

namespace
{
// What the walk hands its pieces to: compositing, or the order-independent accumulation.
struct NativeCompositeSink
{
  const TransferFunction& TF;
  IntegrationMode Mode;
  double TerminationAlpha;
  RGBA Acc;
  IntervalHint Interval;
  // Pieces are composited in batches, apart from the walk (as the tetrahedral walk's): the few
  // pieces walked past the termination are dropped.
  static constexpr int kBatch = 16;
  double Batch[kBatch][3];
  int Pending = 0;
  bool Terminated = false;
  bool Add(double s0, double s1, double length)
  {
    double* piece = this->Batch[this->Pending++];
    piece[0] = s0;
    piece[1] = s1;
    piece[2] = length;
    return this->Pending == kBatch && this->Finish();
  }
  bool Finish()
  {
    for (int k = 0; k < this->Pending && !this->Terminated; ++k)
    {
      const double* piece = this->Batch[k];
      CompositeFrontToBack(this->Acc,
        IntegrateSegment(this->TF, piece[0], piece[1], piece[2], this->Mode, this->Interval));
      this->Terminated = this->Acc.A >= this->TerminationAlpha;
    }
    this->Pending = 0;
    return this->Terminated;
  }
};
struct NativeBlendSink
{
  RayBlend& Blend;
  bool Add(double s0, double s1, double length)
  {
    this->Blend.Add(s0, s1, length);
    return false;
  }
};
}

namespace
{
// The fewest equal pieces of a segment whose chords stay within `tolerance` of a function whose
// second derivative is at most `curvature` in magnitude (a chord of a piece of length h is within
// h^2 / 8 of it), at most 1024; 0 for a curvature that is not finite.
int ChordCount(double curvature, double tolerance)
{
  if (!std::isfinite(curvature))
  {
    return 0;
  }
  if (!(curvature > 8.0 * tolerance))
  {
    return 1;
  }
  return static_cast<int>(std::min(1024.0, std::ceil(std::sqrt(curvature / (8.0 * tolerance)))));
}

// The chords of a cubic poly[0] + ... + poly[3] x^3 on [0, 1] over a segment of the given length,
// as few as keep them within tolerance (its second derivative is linear, largest at an end); true
// when the sink stops the ray.
template <class Sink>
bool CubicChords(const double poly[7], double length, double tolerance, Sink& sink)
{
  const double curvature =
    std::max(std::fabs(2.0 * poly[2]), std::fabs(2.0 * poly[2] + 6.0 * poly[3]));
  const int n = ChordCount(curvature, tolerance);
  if (n == 0)
  {
    return false;
  }
  double previous = poly[0];
  for (int i = 1; i <= n; ++i)
  {
    const double x = static_cast<double>(i) / n;
    const double value = poly[0] + x * (poly[1] + x * (poly[2] + x * poly[3]));
    if (sink.Add(previous, value, length / n))
    {
      return true;
    }
    previous = value;
  }
  return false;
}

// The chords of the scalar along a segment of a pyramid on a parallelogram, from parametric point
// r0 to r1. Its collapsed coordinates (a, b, t) are linear along the segment, and its interpolant
// is (1 - t) v0 + a (v1 - v0) + b (v3 - v0) + t v4 + k ab / m, with m = 1 - t and
// k = v0 - v1 + v2 - v3: a linear part and ab / m, whose second derivative is
// 2 (a0 m1 - a1 m0) (b0 m1 - b1 m0) / m^3 (a = a0 + a1 x, ...), largest in magnitude at the end
// where m is least. So the pieces come from the same bound as in affine cells, exactly.
template <class Sink>
bool CollapsedPyramidChords(const double v[5], const double q0[3], const double q1[3],
  double length, double tolerance, Sink& sink)
{
  const double a0 = q0[0], a1 = q1[0] - q0[0], b0 = q0[1], b1 = q1[1] - q0[1];
  const double m0 = 1.0 - q0[2], m1 = q0[2] - q1[2];
  const double k = v[0] - v[1] + v[2] - v[3];
  auto at = [&](double x)
  {
    const double a = a0 + x * a1, b = b0 + x * b1, m = m0 + x * m1;
    const double linear = m * v[0] + a * (v[1] - v[0]) + b * (v[3] - v[0]) + (1.0 - m) * v[4];
    // a and b are at most m inside: the last term vanishes at the apex.
    return m > 1e-12 ? linear + k * a * b / m : linear;
  };
  const double least = std::max(1e-9, std::min(m0, m0 + m1));
  const double curvature =
    2.0 * std::fabs(k * (a0 * m1 - a1 * m0) * (b0 * m1 - b1 * m0)) / (least * least * least);
  const int n = ChordCount(curvature, tolerance);
  if (n == 0)
  {
    return false;
  }
  double previous = at(0.0);
  for (int i = 1; i <= n; ++i)
  {
    const double s = at(static_cast<double>(i) / n);
    if (sink.Add(previous, s, length / n))
    {
      return true;
    }
    previous = s;
  }
  return false;
}
}

template <LinearCellType T, class Sink>
bool NativeCellWalk::IntegratePath(const CellSamples& samples, const WalkRay& ray, double t0,
  double t1, const double r0[3], const double r1[3], bool affine, int depth, Sink& sink) const
{
  constexpr int nodes = NumberOfCellNodes(T);
  if (T == LinearCellType::Pyramid && samples.Collapsed)
  {
    const double q0[3] = { (1.0 - r0[2]) * r0[0], (1.0 - r0[2]) * r0[1], r0[2] };
    const double q1[3] = { (1.0 - r1[2]) * r1[0], (1.0 - r1[2]) * r1[1], r1[2] };
    return CollapsedPyramidChords(
      samples.S, q0, q1, t1 - t0, this->Tolerance * this->ScalarSpan, sink);
  }
  double path[3][3];
  for (int a = 0; a < 3; ++a)
  {
    path[a][0] = r0[a];
    path[a][1] = r1[a] - r0[a];
    path[a][2] = 0.0;
  }
  if (affine)
  {
    double k[8], poly[7];
    InterpolantCoefficients(T, samples.S, k);
    CubicAlongStraightPath(k, path, poly);
    return CubicChords(poly, t1 - t0, this->Tolerance * this->ScalarSpan, sink);
  }
  {
    // The middle's parametric coordinates: one step of Newton's method (with the centre's
    // Jacobian) from the straight line's; its error is of the order of the bow squared, and the
    // parabola only chooses the number of pieces.
    const double tm = 0.5 * (t0 + t1);
    double rm[3], bow[3];
    for (int a = 0; a < 3; ++a)
    {
      rm[a] = 0.5 * (r0[a] + r1[a]);
    }
    if (samples.Inverse && !(T == LinearCellType::Pyramid && samples.Collapsed))
    {
      double w[8];
      ShapeWeights<T>(rm, w);
      double f[3] = { -(ray.O[0] + tm * ray.D[0]), -(ray.O[1] + tm * ray.D[1]),
        -(ray.O[2] + tm * ray.D[2]) };
      AddWeightedPoints<nodes>(w, samples.P, f);
      for (int a = 0; a < 3; ++a)
      {
        rm[a] -= samples.Inverse[3 * a] * f[0] + samples.Inverse[3 * a + 1] * f[1] +
          samples.Inverse[3 * a + 2] * f[2];
      }
    }
    else
    {
      this->SampleScalar<T>(samples, ray, tm, rm, false);
    }
    double worst = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      bow[a] = rm[a] - 0.5 * (r0[a] + r1[a]);
      worst = std::max(worst, std::fabs(bow[a]));
    }
    if (worst > kBowLimit && depth < 4)
    {
      // The halves' common end must be the ray's point: converge it.
      this->SampleScalar<T>(samples, ray, tm, rm, false);
      return this->IntegratePath<T>(samples, ray, t0, tm, r0, rm, false, depth + 1, sink) ||
        this->IntegratePath<T>(samples, ray, tm, t1, rm, r1, false, depth + 1, sink);
    }
    // The parabola through r0, rm and r1.
    for (int a = 0; a < 3; ++a)
    {
      path[a][1] += 4.0 * bow[a];
      path[a][2] = -4.0 * bow[a];
    }
  }
  const double tolerance = this->Tolerance * this->ScalarSpan;
  double coefficients[8];
  InterpolantCoefficients(T, samples.S, coefficients);
  if (ChordCount(CurvatureBoundAlong(coefficients, path), tolerance) == 1)
  {
    // The cheap bound already allows one chord (the polynomial's own bound is tighter still): the
    // interpolant at the ends is all it needs.
    return sink.Add(InterpolantAt(coefficients, r0), InterpolantAt(coefficients, r1), t1 - t0);
  }
  double poly[7];
  NativeScalarAlongPath(T, samples.S, path, poly);
  const double curvature = SecondDerivativeBound(poly);
  const int n = ChordCount(curvature, tolerance);
  if (n == 0)
  {
    return false;
  }
  auto at = [&poly](double x)
  {
    return poly[0] +
      x * (poly[1] + x * (poly[2] + x * (poly[3] + x * (poly[4] + x * (poly[5] + x * poly[6])))));
  };
  double previous = poly[0];
  const double length = (t1 - t0) / n;
  for (int k = 1; k <= n; ++k)
  {
    const double x = static_cast<double>(k) / n;
    double s;
    if (k == n)
    {
      s = at(x);
    }
    else
    {
      // A curved cell's inner nodes are the interpolant's at the ray's points (Newton's method
      // from the parabola's point): the parabola only chose n.
      double r[3];
      for (int a = 0; a < 3; ++a)
      {
        r[a] = path[a][0] + x * (path[a][1] + x * path[a][2]);
      }
      s = this->SampleScalar<T>(samples, ray, t0 + x * (t1 - t0), r, false);
    }
    if (sink.Add(previous, s, length))
    {
      return true;
    }
    previous = s;
  }
  return false;
}

template <class Sink>
bool NativeCellWalk::Integrate(const WalkRay& ray, std::int64_t cell, int face, const FaceHit& in,
  int exitFace, const FaceHit& out, double a, double b, Sink& sink) const
{
  return WithCellType(this->Cells[static_cast<std::size_t>(cell)].Type,
    [&](auto type)
    {
      return this->IntegrateCell<decltype(type)::value>(
        ray, cell, face, in, exitFace, out, a, b, sink);
    });
}

template <LinearCellType T, class Sink>
bool NativeCellWalk::IntegrateCell(const WalkRay& ray, std::int64_t cell, int face,
  const FaceHit& in, int exitFace, const FaceHit& out, double a, double b, Sink& sink) const
{
  const std::size_t c = static_cast<std::size_t>(cell);
  if (!(b > a))
  {
    return false;
  }
  if (!this->CellScalarValues.empty())
  {
    const double s = this->CellScalarValues[c];
    return sink.Add(s, s, b - a);
  }
  // The ends' parametric coordinates from the faces (exact but on a pyramid's triangles); an end
  // cut by the near plane or a far limit is found by Newton's method.
  SegmentEnd front, back;
  front.T = a;
  back.T = b;
  front.Exact = this->FaceParametric<T>(cell, face, in.U, in.V, front.R) && a == in.T;
  back.Exact = this->FaceParametric<T>(cell, exitFace, out.U, out.V, back.R) && b == out.T;
  const double t0 = front.T, t1 = back.T;
  const bool affine = this->Cells[c].Affine == kAffine;
  const double tolerance = this->Tolerance * this->ScalarSpan;
  // The interpolant and any chord lie within the corners' range: a cell whose range is within
  // the tolerance is its chord.
  const bool chord = T == LinearCellType::Tetra || this->Cells[c].Range <= tolerance;
  CellSamples samples;
  // Exact ends need no point (only Newton's method and a curved cell's pieces do).
  this->PrepareSamples<T>(cell, samples, !(affine || chord) || !front.Exact || !back.Exact);
  double r0[3] = { front.R[0], front.R[1], front.R[2] };
  double r1[3] = { back.R[0], back.R[1], back.R[2] };
  if (chord && front.Exact && back.Exact)
  {
    double k[8];
    InterpolantCoefficients(T, samples.S, k);
    return sink.Add(InterpolantAt(k, r0), InterpolantAt(k, r1), t1 - t0);
  }
  // Ends cut by the near plane or a far limit, or on a pyramid's triangles, by Newton's method.
  double s0 = 0.0, s1 = 0.0;
  if (chord || !front.Exact)
  {
    s0 = this->SampleScalar<T>(samples, ray, t0, r0, front.Exact);
  }
  if (chord || !back.Exact)
  {
    s1 = this->SampleScalar<T>(samples, ray, t1, r1, back.Exact);
  }
  if (chord)
  {
    return sink.Add(s0, s1, t1 - t0);
  }
  return this->IntegratePath<T>(samples, ray, t0, t1, r0, r1, affine, 0, sink);
}

template <LinearCellType T, class Sink>
int NativeCellWalk::AffineStep(const WalkRay& ray, std::size_t c, int face, const FaceHit& in,
  bool integrate, FaceHit& out, int& exitFace, Sink& sink) const
{
  // The type is known here, so the corner and face loops have fixed counts.
  constexpr int kNodes = T == LinearCellType::Tetra ? 4
    : T == LinearCellType::Wedge                    ? 6
    : T == LinearCellType::Pyramid                  ? 5
                                                    : 8;
  // A pyramid on a parallelogram walks in its collapsed coordinates q = ((1 - t) r, (1 - t) s, t),
  // affine in x; its corners there are its parametric ones.
  constexpr bool kCollapsed = T == LinearCellType::Pyramid;
  constexpr const FaceFunction* kFunctions = KindOf(T).Functions;
  constexpr int kFaces = Faces(T).Count;
  const CellKind& kind = KindOf(T);
  const FaceTable& table = *kind.FaceList;
  const CellRecord& cell = this->Cells[c];
  const double* inverse = cell.Inverse.data();
  // The entry's parametric point: from the ray's point by the inverse map, or from the face's
  // coordinates: every affine type's faces are triangles and parallelograms in parametric space,
  // on which the map from them is affine.
  double r[3];
  if (std::isnan(in.U))
  {
    this->RayPointParametric(ray, c, in.T, r);
  }
  else
  {
    const std::uint16_t order = cell.FaceOrders[face];
    const int n = table.Size[face];
    const double* c0 = kind.Corners[order & 7];
    const double* c1 = kind.Corners[(order >> 3) & 7];
    const double* cl = kind.Corners[(order >> (3 * (n - 1))) & 7];
    // (A pyramid's faces are triangles and a parallelogram in its collapsed coordinates.)
    for (int a = 0; a < 3; ++a)
    {
      r[a] = c0[a] + in.U * (c1[a] - c0[a]) + in.V * (cl[a] - c0[a]);
    }
  }
  double dr[3];
  for (int a = 0; a < 3; ++a)
  {
    dr[a] =
      inverse[3 * a] * ray.D[0] + inverse[3 * a + 1] * ray.D[1] + inverse[3 * a + 2] * ray.D[2];
  }
  // The face whose function reaches 0 first: the least value / -rate, compared as fractions.
  double bestValue = 1.0, bestRate = 0.0;
  exitFace = -1;
  if (T == LinearCellType::Hexahedron)
  {
    for (int a = 0; a < 3; ++a)
    {
      const int f = dr[a] > 0.0 ? 2 * a + 1 : 2 * a;
      const double rate = std::fabs(dr[a]);
      if (f == face || !(rate > 0.0))
      {
        continue;
      }
      const double value = std::max(0.0, f & 1 ? 1.0 - r[a] : r[a]);
      if (exitFace < 0 || value * bestRate < bestValue * rate)
      {
        bestValue = value;
        bestRate = rate;
        exitFace = f;
      }
    }
  }
  else
  {
    auto consider = [&](auto index)
    {
      constexpr int f = decltype(index)::value;
      const double rate = -FaceSlope<kFunctions, f>(dr);
      if (f == face || !(rate > 0.0))
      {
        return;
      }
      const double value = std::max(0.0, FaceValue<kFunctions, f>(r));
      if (exitFace < 0 || value * bestRate < bestValue * rate)
      {
        bestValue = value;
        bestRate = rate;
        exitFace = f;
      }
    };
    ForEachFace(consider, std::make_integer_sequence<int, kFaces>());
  }
  const double best = exitFace < 0 ? 0.0 : bestValue / bestRate;
  if (exitFace < 0 || !std::isfinite(best))
  {
    return -1;
  }
  // The exit point, put on its face (rounding), and its coordinates in the face's canonical
  // order: r - C0 = u (C1 - C0) + v (C_last - C0).
  double rOut[3];
  for (int a = 0; a < 3; ++a)
  {
    rOut[a] = r[a] + best * dr[a];
  }
  if (T == LinearCellType::Hexahedron)
  {
    rOut[exitFace / 2] = exitFace & 1 ? 1.0 : 0.0;
  }
  else
  {
    auto snap = [&](auto index)
    {
      constexpr int f = decltype(index)::value;
      if (f != exitFace)
      {
        return;
      }
      constexpr FaceFunction fn = kFunctions[f];
      constexpr double g2 = fn.G[0] * fn.G[0] + fn.G[1] * fn.G[1] + fn.G[2] * fn.G[2];
      const double shift = FaceValue<kFunctions, f>(rOut) * (1.0 / g2);
      for (int a = 0; a < 3; ++a)
      {
        if (fn.G[a] != 0.0)
        {
          rOut[a] -= shift * fn.G[a];
        }
      }
    };
    ForEachFace(snap, std::make_integer_sequence<int, kFaces>());
  }
  // Into a cell that the walk steps as affine the crossing goes as the ray's point (that step maps
  // it with its inverse, which is cheaper than face coordinates both ways); into any other, and
  // across a glued or boundary face, as the face's coordinates.
  const std::int32_t across = cell.Neighbors[exitFace];
  double u = std::numeric_limits<double>::quiet_NaN(), v = u;
  if (!(across >= 0 && this->TakesRayPoint(static_cast<std::size_t>(across / 8))))
  {
    FaceCoordinates(kind, cell.FaceOrders[exitFace], table.Size[exitFace], rOut, u, v);
  }
  const double tIn = in.T;
  out = FaceHit{ tIn + best, u, v };
  if (!integrate)
  {
    return 0;
  }

  // The segment [a, b], cut by the near plane or a far limit where they fall inside; its ends'
  // parametric points are on the straight line r + (t - tIn) dr.
  const double a = std::max(tIn, ray.TNear), b = std::min(out.T, ray.TFar);
  if (!(b > a))
  {
    return 0;
  }
  if (!this->CellScalarValues.empty())
  {
    const double value = this->CellScalarValues[c];
    return sink.Add(value, value, b - a) ? 1 : 0;
  }
  double r0[3], r1[3];
  for (int k = 0; k < 3; ++k)
  {
    r0[k] = a == tIn ? r[k] : r[k] + (a - tIn) * dr[k];
    r1[k] = b == out.T ? rOut[k] : r[k] + (b - tIn) * dr[k];
  }
  const std::int32_t* ids = this->CellPoints[c].data();
  double corner[kNodes];
  for (int k = 0; k < kNodes; ++k)
  {
    corner[k] = this->PointScalars[static_cast<std::size_t>(ids[k])];
  }
  const double tolerance = this->Tolerance * this->ScalarSpan;
  if (kCollapsed)
  {
    return CollapsedPyramidChords(corner, r0, r1, b - a, tolerance, sink) ? 1 : 0;
  }
  if (T == LinearCellType::Tetra)
  {
    // Linear: its chord.
    auto at = [&corner](const double* p)
    {
      return corner[0] + (corner[1] - corner[0]) * p[0] + (corner[2] - corner[0]) * p[1] +
        (corner[3] - corner[0]) * p[2];
    };
    return sink.Add(at(r0), at(r1), b - a) ? 1 : 0;
  }
  double coefficients[8];
  InterpolantCoefficients(T, corner, coefficients);
  double path[3][3];
  for (int k = 0; k < 3; ++k)
  {
    path[k][0] = r0[k];
    path[k][1] = r1[k] - r0[k];
    path[k][2] = 0.0;
  }
  double poly[7];
  CubicAlongStraightPath(coefficients, path, poly);
  // The interpolant (and so any chord) lies within the corners' range: a cell whose range is
  // within the tolerance is its chord.
  if (cell.Range <= tolerance)
  {
    return sink.Add(poly[0], poly[0] + poly[1] + poly[2] + poly[3], b - a) ? 1 : 0;
  }
  return CubicChords(poly, b - a, tolerance, sink) ? 1 : 0;
}

template <LinearCellType T, class Consider>
void NativeCellWalk::CurvedCrossings(const WalkRay& ray, std::int64_t cell, int face,
  CellProjection& projection, Consider& consider) const
{
  for (int k = 0; k < NumberOfCellNodes(T); ++k)
  {
    this->ProjectCorner(ray, cell, k, projection);
  }
  const std::uint16_t* orders = this->Cells[static_cast<std::size_t>(cell)].FaceOrders.data();
  // Each face with its corners and size known when compiling; a face whose corners all lie on
  // one side of the ray is not crossed.
  auto test = [&](auto f)
  {
    constexpr int F = decltype(f)::value;
    constexpr FaceTable table = Faces(T);
    if (F == face)
    {
      return;
    }
    const unsigned* sides = projection.Sides;
    unsigned shared =
      sides[table.Vertex[F][0]] & sides[table.Vertex[F][1]] & sides[table.Vertex[F][2]];
    if constexpr (table.Size[F] == 4)
    {
      shared &= sides[table.Vertex[F][3]];
    }
    if (shared != 0)
    {
      return;
    }
    FaceHit hits[2];
    consider(F, hits, IntersectCorners<table.Size[F]>(projection, orders[F], hits));
  };
  ForEachFace(test, std::make_integer_sequence<int, Faces(T).Count>());
}

template <class Sink>
void NativeCellWalk::Walk(const WalkRay& ray, RayCastStats& stats, Sink& sink) const
{
  if (this->Width <= 0 || this->BoundaryFaces.empty() || !(ray.TFar > ray.TNear))
  {
    return;
  }
  const bool compositing = IsCompositing(this->Blend.Mode);
  thread_local std::vector<Hit> entries;
  entries.clear();
  auto test = [&](std::int64_t f)
  {
    const std::int64_t slot = this->BoundaryFaces[static_cast<std::size_t>(f)];
    const std::size_t c = static_cast<std::size_t>(slot / 8);
    const int face = static_cast<int>(slot % 8);
    CellProjection projection;
    FaceHit hits[2];
    const int n = this->CrossFace(ray, slot, projection, hits);
    const std::uint16_t order = this->Cells[c].FaceOrders[face];
    // The ray enters the mesh where it goes against the face's outward normal: the corners'
    // turn seen along the ray (E1 x E2 = D), twice their polygon's signed area across it, is
    // the normal's part along D.
    const double* q[4];
    const int size = Faces(this->Cells[c].Type).Size[face];
    for (int k = 0; k < size; ++k)
    {
      q[k] = projection.Q[(order >> (3 * k)) & 7];
    }
    const double area = size == 4
      ? (q[0][0] - q[2][0]) * (q[1][1] - q[3][1]) - (q[0][1] - q[2][1]) * (q[1][0] - q[3][0])
      : (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[1][1] - q[0][1]) * (q[2][0] - q[0][0]);
    const bool enters = this->BoundaryTurns[static_cast<std::size_t>(f)] * area < 0.0;
    for (int k = 0; k < n; ++k)
    {
      if (hits[k].T < ray.TFar && enters)
      {
        entries.push_back(Hit{ hits[k], slot / 8, static_cast<int>(slot % 8) });
      }
    }
  };
  this->Bins.ForPixel(ray.I, ray.J, test);
  std::sort(
    entries.begin(), entries.end(), [](const Hit& a, const Hit& b) { return a.At.T < b.At.T; });

  const double slack = 1e-10 * (this->CoordinateScale + std::fabs(ray.TFar));
  const std::int64_t maxSteps = static_cast<std::int64_t>(this->Cells.size()) + 16;
  double lastExit = -std::numeric_limits<double>::infinity();
  for (const Hit& entry : entries)
  {
    if (entry.At.T < lastExit - slack)
    {
      continue; // inside a part of the line already walked (or the twin of a seam's face)
    }
    if (entry.At.T >= ray.TFar)
    {
      break;
    }
    ++stats.Entries;
    std::int64_t cell = entry.Cell;
    int face = entry.Face;
    FaceHit in = entry.At;
    std::int64_t touchChain[32];
    int touches = 0;
    std::int64_t steps = 0;
    for (;;)
    {
      if (++steps > maxSteps)
      {
        ++stats.GuardHits;
        return;
      }
      ++stats.Steps;
      const std::size_t c = static_cast<std::size_t>(cell);
      // An affine cell: its exit from its face functions; any other: the face tests.
      FaceHit out = in;
      int exitFace = -1;
      const CellRecord& record = this->Cells[c];
      int affine = -1;
      if (this->TakesRayPoint(c))
      {
        const bool integrate = (!compositing || record.Visible == 1) && record.Visible != 0;
        // The step compiled for the cell's type.
        affine = WithCellType(record.Type,
          [&](auto type)
          {
            return this->AffineStep<decltype(type)::value>(
              ray, c, face, in, integrate, out, exitFace, sink);
          });
      }
      if (affine == 1)
      {
        return; // the sink counts the termination
      }
      if (affine == 0)
      {
        touches = 0;
      }
      else
      {
        const FaceTable& table = Faces(record.Type);
        if (std::isnan(in.U))
        {
          this->RecoverFaceCoordinates(ray, cell, face, in);
        }
        const double tIn = in.T;
        {
          // Every corner afresh: the same numbers as from every other cell that has it.
          CellProjection projection;
          // The nearest crossing beyond the entry; failing that (the ray touches the cell at an
          // edge or a vertex), a crossing at the entry into a cell not yet in this touch chain.
          FaceHit best{ std::numeric_limits<double>::infinity(), 0.0, 0.0 };
          int bestFace = -1;
          double touchGap = std::numeric_limits<double>::infinity();
          FaceHit touch = in;
          int touchFace = -1;
          auto consider = [&](int f, const FaceHit* hits, int n)
          {
            for (int k = 0; k < n; ++k)
            {
              const double t = hits[k].T;
              if (t > tIn + slack)
              {
                if (t < best.T)
                {
                  best = hits[k];
                  bestFace = f;
                }
                break;
              }
              if (t >= tIn - slack && std::fabs(t - tIn) < touchGap)
              {
                const std::int32_t across = this->Cells[c].Neighbors[f];
                bool seen = false;
                for (int q = 0; q < touches && across >= 0; ++q)
                {
                  seen = seen || touchChain[q] == across / 8;
                }
                if (!seen)
                {
                  touchGap = std::fabs(t - tIn);
                  touch = hits[k];
                  touchFace = f;
                }
              }
            }
          };
          // A convex cell (an affine one: planar faces) is left through the first face crossed
          // beyond the entry, so the face opposite the entry (hexahedra, a wedge's triangles) is
          // tried first and the search stops there when the ray crosses it. A curved cell's
          // faces are all tried, by the step compiled for its type.
          const bool convex = this->Cells[c].Affine != 0;
          if (!convex)
          {
            WithCellType(record.Type,
              [&](auto type) {
                this->CurvedCrossings<decltype(type)::value>(ray, cell, face, projection, consider);
              });
          }
          else
          {
            this->ProjectCell(ray, cell, projection);
            const bool opposed =
              convex && (table.Count == 6 || (table.Count == 5 && table.Size[0] == 3 && face < 2));
            for (int q = 0; q < table.Count; ++q)
            {
              const int f = !opposed ? q : (q == 0 ? (face ^ 1) : (q == (face ^ 1) ? 0 : q));
              if (f == face)
              {
                continue;
              }
              if (convex && bestFace >= 0)
              {
                break;
              }
              const int* vertex = table.Vertex[f];
              const unsigned* sides = projection.Sides;
              unsigned shared = sides[vertex[0]] & sides[vertex[1]] & sides[vertex[2]];
              if (table.Size[f] == 4)
              {
                shared &= sides[vertex[3]];
              }
              if (shared != 0)
              {
                continue;
              }
              FaceHit hits[2];
              consider(f, hits, this->IntersectFace(projection, cell, f, hits));
            }
          }
          if (bestFace >= 0)
          {
            out = best;
            exitFace = bestFace;
            touches = 0;
          }
          else if (touchFace >= 0 && touches < 32)
          {
            out = touch;
            out.T = std::max(tIn, touch.T);
            exitFace = touchFace;
            touchChain[touches++] = cell;
          }
          else
          {
            ++stats.DeadEnds;
            lastExit = tIn;
            break;
          }
        }
        const double a = std::max(tIn, ray.TNear), b = std::min(out.T, ray.TFar);
        if (b > a && (!compositing || this->Cells[c].Visible == 1) && this->Cells[c].Visible != 0)
        {
          if (this->Integrate(ray, cell, face, in, exitFace, out, a, b, sink))
          {
            return; // the sink counts the termination
          }
        }
      }
      if (out.T >= ray.TFar)
      {
        return;
      }
      const std::int32_t across = this->Cells[c].Neighbors[exitFace];
      if (across >= 0)
      {
        cell = across / 8;
        face = across % 8;
        in = out;
      }
      else if (across == -1 || !this->CrossLink(ray, -2 - across, out, cell, face, in))
      {
        lastExit = out.T;
        break;
      }
    }
  }
}

RGBA NativeCellWalk::CastPixel(int i, int j, RayCastStats* stats) const
{
  RayCastStats local;
  RGBA out;
  if (this->Width > 0 && i >= 0 && j >= 0 && i < this->Width && j < this->Height)
  {
    WalkRay ray;
    this->MakeRay(i, j, ray);
    ++local.Rays;
    if (IsCompositing(this->Blend.Mode))
    {
      NativeCompositeSink sink{ this->Blend.Mode == BlendMode::Absorption ? this->AbsorptionTF
                                                                          : this->TF,
        this->Mode, this->TerminationAlpha, {}, {} };
      this->Walk(ray, local, sink);
      sink.Finish();
      local.EarlyTerminations += sink.Terminated ? 1 : 0;
      out = sink.Acc;
    }
    else
    {
      RayBlend blend(this->TF, this->Blend);
      NativeBlendSink sink{ blend };
      this->Walk(ray, local, sink);
      out = blend.Result();
    }
  }
  if (stats)
  {
    stats->Add(local);
  }
  return out;
}

RayCastStats NativeCellWalk::RenderTile(int x0, int x1, int y0, int y1, float* image) const
{
  RayCastStats stats;
  x0 = std::max(x0, 0);
  x1 = std::min(x1, this->Width);
  y0 = std::max(y0, 0);
  y1 = std::min(y1, this->Height);
  for (int j = y0; j < y1; ++j)
  {
    for (int i = x0; i < x1; ++i)
    {
      const RGBA c = this->CastPixel(i, j, &stats);
      const std::size_t px = 4 * (static_cast<std::size_t>(j) * this->Width + i);
      const double bgw = 1.0 - c.A;
      image[px + 0] = static_cast<float>(c.R + bgw * this->Background[0]);
      image[px + 1] = static_cast<float>(c.G + bgw * this->Background[1]);
      image[px + 2] = static_cast<float>(c.B + bgw * this->Background[2]);
      image[px + 3] = static_cast<float>(c.A);
    }
  }
  return stats;
}

std::size_t NativeCellWalk::GetMemoryBytes() const
{
  return this->Cells.capacity() * sizeof(CellRecord) +
    this->CellPoints.capacity() * sizeof(this->CellPoints[0]) +
    this->Points.capacity() * sizeof(double) + this->PointScalars.capacity() * sizeof(double) +
    this->CellScalarValues.capacity() * sizeof(double) +
    this->BoundaryFaces.capacity() * sizeof(std::int64_t) + this->BoundaryTurns.capacity() +
    this->FaceLinks.capacity() * sizeof(this->FaceLinks[0]) + this->Bins.GetMemoryBytes();
}
}
