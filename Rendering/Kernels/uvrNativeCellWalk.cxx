#include "uvrNativeCellWalk.h"
#include "uvrVector3.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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
const FaceTable kTetraFaces = { 4, { 3, 3, 3, 3, 0, 0 },
  { { 0, 1, 3, -1 }, { 1, 2, 3, -1 }, { 2, 0, 3, -1 }, { 0, 2, 1, -1 } } };
const FaceTable kHexFaces = { 6, { 4, 4, 4, 4, 4, 4 },
  { { 0, 4, 7, 3 }, { 1, 2, 6, 5 }, { 0, 1, 5, 4 }, { 3, 7, 6, 2 }, { 0, 3, 2, 1 },
    { 4, 5, 6, 7 } } };
const FaceTable kWedgeFaces = { 5, { 3, 3, 4, 4, 4, 0 },
  { { 0, 1, 2, -1 }, { 3, 5, 4, -1 }, { 0, 3, 4, 1 }, { 1, 4, 5, 2 }, { 2, 5, 3, 0 } } };
const FaceTable kPyramidFaces = { 5, { 4, 3, 3, 3, 3, 0 },
  { { 0, 3, 2, 1 }, { 0, 1, 4, -1 }, { 1, 2, 4, -1 }, { 2, 3, 4, -1 }, { 3, 0, 4, -1 } } };

const FaceTable& Faces(NativeCellType type)
{
  switch (type)
  {
    case NativeCellType::Tetra:
      return kTetraFaces;
    case NativeCellType::Wedge:
      return kWedgeFaces;
    case NativeCellType::Pyramid:
      return kPyramidFaces;
    default:
      return kHexFaces; // hexahedra and voxels
  }
}

// Parametric corners of the hexahedron, VTK's order.
const int kHexCorner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
  { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };

// A face's global point ids in the canonical order: a triangle sorted, a quadrilateral from its
// smallest id towards the smaller of that point's two neighbours. Returns the size.
int CanonicalFace(
  const std::int32_t* cellPoints, const FaceTable& table, int face, std::int32_t out[4])
{
  const int n = table.Size[face];
  std::int32_t ids[4];
  for (int k = 0; k < n; ++k)
  {
    ids[k] = cellPoints[table.Vertex[face][k]];
  }
  if (n == 3)
  {
    std::copy(ids, ids + 3, out);
    std::sort(out, out + 3);
    return 3;
  }
  int first = 0;
  for (int k = 1; k < 4; ++k)
  {
    if (ids[k] < ids[first])
    {
      first = k;
    }
  }
  const int step = ids[(first + 1) % 4] < ids[(first + 3) % 4] ? 1 : 3;
  for (int k = 0; k < 4; ++k)
  {
    out[k] = ids[(first + step * k) % 4];
  }
  return 4;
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

bool IsNativeCellType(int vtkType)
{
  return vtkType >= 10 && vtkType <= 14;
}

int NativeCellSize(NativeCellType type)
{
  switch (type)
  {
    case NativeCellType::Tetra:
      return 4;
    case NativeCellType::Wedge:
      return 6;
    case NativeCellType::Pyramid:
      return 5;
    default:
      return 8;
  }
}

void NativeShapeFunctions(NativeCellType type, const double r[3], double* w, double* d)
{
  switch (type)
  {
    case NativeCellType::Tetra:
      w[0] = 1.0 - r[0] - r[1] - r[2];
      w[1] = r[0];
      w[2] = r[1];
      w[3] = r[2];
      if (d)
      {
        const double dd[12] = { -1, 1, 0, 0, -1, 0, 1, 0, -1, 0, 0, 1 };
        std::copy(dd, dd + 12, d);
      }
      return;
    case NativeCellType::Wedge:
    {
      const double l[3] = { 1.0 - r[0] - r[1], r[0], r[1] };
      const double dlr[3] = { -1.0, 1.0, 0.0 }, dls[3] = { -1.0, 0.0, 1.0 };
      for (int k = 0; k < 3; ++k)
      {
        w[k] = l[k] * (1.0 - r[2]);
        w[k + 3] = l[k] * r[2];
        if (d)
        {
          d[k] = dlr[k] * (1.0 - r[2]);
          d[k + 3] = dlr[k] * r[2];
          d[6 + k] = dls[k] * (1.0 - r[2]);
          d[6 + k + 3] = dls[k] * r[2];
          d[12 + k] = -l[k];
          d[12 + k + 3] = l[k];
        }
      }
      return;
    }
    case NativeCellType::Pyramid:
    {
      const double rm = 1.0 - r[0], sm = 1.0 - r[1], tm = 1.0 - r[2];
      w[0] = rm * sm * tm;
      w[1] = r[0] * sm * tm;
      w[2] = r[0] * r[1] * tm;
      w[3] = rm * r[1] * tm;
      w[4] = r[2];
      if (d)
      {
        const double dd[15] = { -sm * tm, sm * tm, r[1] * tm, -r[1] * tm, 0.0, //
          -rm * tm, -r[0] * tm, r[0] * tm, rm * tm, 0.0,                       //
          -rm * sm, -r[0] * sm, -r[0] * r[1], -rm * r[1], 1.0 };
        std::copy(dd, dd + 15, d);
      }
      return;
    }
    default:
      for (int k = 0; k < 8; ++k)
      {
        double f[3], df[3];
        for (int a = 0; a < 3; ++a)
        {
          f[a] = kHexCorner[k][a] ? r[a] : 1.0 - r[a];
          df[a] = kHexCorner[k][a] ? 1.0 : -1.0;
        }
        w[k] = f[0] * f[1] * f[2];
        if (d)
        {
          d[k] = df[0] * f[1] * f[2];
          d[8 + k] = f[0] * df[1] * f[2];
          d[16 + k] = f[0] * f[1] * df[2];
        }
      }
      return;
  }
}

bool NativeParametricCoordinates(
  NativeCellType type, const double* const* points, const double x[3], double r[3])
{
  const int n = NativeCellSize(type);
  double w[8], d[24];
  for (int iteration = 0; iteration < 20; ++iteration)
  {
    NativeShapeFunctions(type, r, w, d);
    double f[3] = { -x[0], -x[1], -x[2] };
    double j[3][3] = {}; // j[i][a] = d x_i / d r_a
    for (int k = 0; k < n; ++k)
    {
      for (int i = 0; i < 3; ++i)
      {
        f[i] += w[k] * points[k][i];
        for (int a = 0; a < 3; ++a)
        {
          j[i][a] += d[a * n + k] * points[k][i];
        }
      }
    }
    // Solve j delta = -f by Cramer's rule.
    const double c0[3] = { j[1][1] * j[2][2] - j[1][2] * j[2][1],
      j[1][2] * j[2][0] - j[1][0] * j[2][2], j[1][0] * j[2][1] - j[1][1] * j[2][0] };
    const double det = j[0][0] * c0[0] + j[0][1] * c0[1] + j[0][2] * c0[2];
    if (!(std::fabs(det) > 0.0) || !std::isfinite(det))
    {
      return false;
    }
    double delta[3];
    for (int a = 0; a < 3; ++a)
    {
      double m[3][3];
      for (int i = 0; i < 3; ++i)
      {
        for (int b = 0; b < 3; ++b)
        {
          m[i][b] = b == a ? -f[i] : j[i][b];
        }
      }
      delta[a] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                   m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                   m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) /
        det;
    }
    double change = 0.0;
    for (int a = 0; a < 3; ++a)
    {
      r[a] += delta[a];
      change = std::max(change, std::fabs(delta[a]));
    }
    if (change < 1e-11)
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
  std::size_t Bin;
};

struct NativeCellWalk::Hit
{
  double T;
  std::int64_t Cell;
  int Face;
};

std::string NativeCellWalk::SetMesh(const NativeMeshView& mesh)
{
  this->Types.clear();
  this->CellPoints.clear();
  this->Neighbors.clear();
  this->Points.clear();
  this->BoundaryFaces.clear();
  this->NonManifoldFaces = 0;
  this->Visible.clear();
  if (mesh.NumberOfPoints >= std::numeric_limits<std::int32_t>::max() ||
    mesh.NumberOfCells >= (std::int64_t(1) << 28))
  {
    return "The mesh has more points (2^31 - 1) or cells (2^28 - 1) than the native walk takes.";
  }
  const std::size_t nCells = static_cast<std::size_t>(mesh.NumberOfCells);
  this->Types.resize(nCells);
  this->CellPoints.resize(nCells);
  for (std::size_t c = 0; c < nCells; ++c)
  {
    const int type = mesh.Types[c];
    if (!IsNativeCellType(type))
    {
      this->Types.clear();
      this->CellPoints.clear();
      return "Cell " + std::to_string(c) + " has VTK cell type " + std::to_string(type) +
        ", which the native walk does not take (tetrahedra, voxels, hexahedra, wedges and "
        "pyramids only).";
    }
    const NativeCellType t = static_cast<NativeCellType>(type);
    const std::int64_t begin = mesh.Offsets[c], end = mesh.Offsets[c + 1];
    const int size = NativeCellSize(t);
    if (end - begin != size)
    {
      this->Types.clear();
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
        mesh.Connectivity[begin + (t == NativeCellType::Voxel ? kVoxelToHex[k] : k)];
      if (id < 0 || id >= mesh.NumberOfPoints)
      {
        this->Types.clear();
        this->CellPoints.clear();
        return "Cell " + std::to_string(c) + " uses point " + std::to_string(id) +
          ", beyond the mesh's " + std::to_string(mesh.NumberOfPoints) + " points.";
      }
      ids[k] = static_cast<std::int32_t>(id);
    }
    this->Types[c] = t == NativeCellType::Voxel ? NativeCellType::Hexahedron : t;
    this->CellPoints[c] = ids;
  }
  this->Points.assign(mesh.Points, mesh.Points + 3 * mesh.NumberOfPoints);
  this->CoordinateScale = 0.0;
  for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
  {
    const double* x = mesh.Points + 3 * p;
    this->CoordinateScale =
      std::max(this->CoordinateScale, std::fabs(x[0]) + std::fabs(x[1]) + std::fabs(x[2]));
  }

  // Face matching: every face by its sorted point ids (a triangle's fourth is -1).
  struct FaceKey
  {
    std::array<std::int32_t, 4> Ids;
    std::int64_t Slot; // 8 * cell + face
  };
  std::vector<FaceKey> keys;
  keys.reserve(6 * nCells);
  for (std::size_t c = 0; c < nCells; ++c)
  {
    const FaceTable& table = Faces(this->Types[c]);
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
  std::sort(keys.begin(), keys.end(),
    [](const FaceKey& a, const FaceKey& b)
    { return a.Ids < b.Ids || (a.Ids == b.Ids && a.Slot < b.Slot); });
  std::array<std::int32_t, 6> none;
  none.fill(-1);
  this->Neighbors.assign(nCells, none);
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
      this->Neighbors[static_cast<std::size_t>(a / 8)][a % 8] = static_cast<std::int32_t>(b);
      this->Neighbors[static_cast<std::size_t>(b / 8)][b % 8] = static_cast<std::int32_t>(a);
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
  std::sort(this->BoundaryFaces.begin(), this->BoundaryFaces.end());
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
    this->CellScalarValues.assign(scalars, scalars + this->Types.size());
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
  const std::size_t nCells = this->Types.size();
  this->Visible.assign(nCells, 0);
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
      for (int k = 0; k < NativeCellSize(this->Types[c]); ++k)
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
    this->Visible[c] = this->TF.GetNumberOfNodes() > 0 && HasOpacity(this->TF, cLo, cHi) ? 1 : 2;
  }
  // 1: integrated in every mode; 2: finite but transparent (skipped when compositing).
  this->ScalarSpan = hi > lo ? hi - lo : 1.0;
}

bool NativeCellWalk::SetView(const SampleView& view)
{
  this->Width = this->Height = 0;
  this->BinStart.clear();
  this->BinFaces.clear();
  this->EveryBinFaces.clear();
  this->Rays.reset();
  if (view.Width <= 0 || view.Height <= 0)
  {
    return false;
  }
  try
  {
    this->Rays.emplace(view);
  }
  catch (const std::invalid_argument&)
  {
    return false;
  }
  const int width = view.Width, height = view.Height;
  this->Width = width;
  this->Height = height;
  const std::size_t nFaces = this->BoundaryFaces.size();
  std::vector<PixelBox> boxes(nFaces);
  double sideSum = 0.0;
  std::int64_t sideCount = 0;
  for (std::size_t f = 0; f < nFaces; ++f)
  {
    const std::int64_t slot = this->BoundaryFaces[f];
    const std::size_t c = static_cast<std::size_t>(slot / 8);
    const FaceTable& table = Faces(this->Types[c]);
    const int face = static_cast<int>(slot % 8);
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    bool bounded = true;
    for (int k = 0; k < table.Size[face] && bounded; ++k)
    {
      const double* p =
        &this->Points[3 * static_cast<std::size_t>(this->CellPoints[c][table.Vertex[face][k]])];
      double x, y;
      bounded = this->Rays->Project(p, x, y);
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
    PixelBox& box = boxes[f];
    if (!bounded)
    {
      this->EveryBinFaces.push_back(static_cast<std::int64_t>(f));
      continue;
    }
    // Pixel i's centre is i + 0.5; a patch lies in the hull of its corners.
    const double slack = 1e-3;
    const double bx0 = std::ceil(x0 - 0.5 - slack), bx1 = std::floor(x1 - 0.5 + slack);
    const double by0 = std::ceil(y0 - 0.5 - slack), by1 = std::floor(y1 - 0.5 + slack);
    if (bx1 < 0.0 || by1 < 0.0 || bx0 > width - 1 || by0 > height - 1 || bx0 > bx1 || by0 > by1)
    {
      continue;
    }
    box.X0 = static_cast<int>(std::max(0.0, bx0));
    box.X1 = static_cast<int>(std::min<double>(width - 1, bx1));
    box.Y0 = static_cast<int>(std::max(0.0, by0));
    box.Y1 = static_cast<int>(std::min<double>(height - 1, by1));
    sideSum += 0.5 * (box.X1 - box.X0 + box.Y1 - box.Y0 + 2);
    ++sideCount;
  }
  const double meanSide = sideCount ? sideSum / sideCount : 1.0;
  this->BinSize = std::max(1, std::min(16, static_cast<int>(meanSide)));
  this->BinsX = (width + this->BinSize - 1) / this->BinSize;
  this->BinsY = (height + this->BinSize - 1) / this->BinSize;
  const std::size_t nBins = static_cast<std::size_t>(this->BinsX) * this->BinsY;
  this->BinStart.assign(nBins + 1, 0);
  for (int pass = 0; pass < 2; ++pass)
  {
    std::vector<std::int64_t> cursor;
    if (pass == 1)
    {
      for (std::size_t b = 0; b < nBins; ++b)
      {
        this->BinStart[b + 1] += this->BinStart[b];
      }
      this->BinFaces.resize(static_cast<std::size_t>(this->BinStart[nBins]));
      cursor.assign(this->BinStart.begin(), this->BinStart.end() - 1);
    }
    for (std::size_t f = 0; f < nFaces; ++f)
    {
      const PixelBox& box = boxes[f];
      if (box.X0 > box.X1)
      {
        continue;
      }
      for (int by = box.Y0 / this->BinSize; by <= box.Y1 / this->BinSize; ++by)
      {
        for (int bx = box.X0 / this->BinSize; bx <= box.X1 / this->BinSize; ++bx)
        {
          const std::size_t bin = static_cast<std::size_t>(by) * this->BinsX + bx;
          if (pass == 0)
          {
            ++this->BinStart[bin + 1];
          }
          else
          {
            this->BinFaces[static_cast<std::size_t>(cursor[bin]++)] = static_cast<std::int64_t>(f);
          }
        }
      }
    }
  }
  return true;
}

void NativeCellWalk::MakeRay(int i, int j, WalkRay& ray) const
{
  double farPoint[3];
  this->Rays->Segment(i + 0.5, j + 0.5, ray.O, farPoint);
  for (int k = 0; k < 3; ++k)
  {
    ray.D[k] = farPoint[k] - ray.O[k];
  }
  const double length = std::sqrt(Dot(ray.D, ray.D));
  for (double& c : ray.D)
  {
    c /= length;
  }
  ray.TNear = 0.0;
  ray.TFar = length;
  if (this->FarLimits)
  {
    const double limit = this->FarLimits[static_cast<std::size_t>(j) * this->Width + i];
    if (limit < ray.TFar) // NaN compares false: no limit
    {
      ray.TFar = limit;
    }
  }
  ray.Bin = static_cast<std::size_t>(j / this->BinSize) * this->BinsX + i / this->BinSize;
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
}

double NativeCellWalk::DistanceOfDepth(int i, int j, double z) const
{
  if (!this->Rays)
  {
    return 0.0;
  }
  double nearPoint[3], farPoint[3], p[3];
  this->Rays->Segment(i + 0.5, j + 0.5, nearPoint, farPoint);
  this->Rays->Unproject(i + 0.5, j + 0.5, z, p);
  double d[3], q[3];
  for (int k = 0; k < 3; ++k)
  {
    d[k] = farPoint[k] - nearPoint[k];
    q[k] = p[k] - nearPoint[k];
  }
  return Dot(q, d) / std::sqrt(Dot(d, d));
}

int NativeCellWalk::IntersectFace(
  const WalkRay& ray, std::int64_t cell, int face, double t[2]) const
{
  const std::size_t c = static_cast<std::size_t>(cell);
  std::int32_t ids[4];
  const int n = CanonicalFace(this->CellPoints[c].data(), Faces(this->Types[c]), face, ids);
  const double* p[4];
  for (int k = 0; k < n; ++k)
  {
    p[k] = &this->Points[3 * static_cast<std::size_t>(ids[k])];
  }
  // Inclusive tests with a margin of 1e-9 in the face's own coordinates: a ray through an edge
  // crosses both faces that share it rather than neither.
  const double eps = 1e-9;
  if (n == 3)
  {
    double e1[3], e2[3], s[3], h[3], q[3];
    for (int k = 0; k < 3; ++k)
    {
      e1[k] = p[1][k] - p[0][k];
      e2[k] = p[2][k] - p[0][k];
      s[k] = ray.O[k] - p[0][k];
    }
    Cross(ray.D, e2, h);
    const double det = Dot(e1, h);
    if (!(std::fabs(det) > 0.0))
    {
      return 0;
    }
    const double u = Dot(s, h) / det;
    Cross(s, e1, q);
    const double v = Dot(ray.D, q) / det;
    if (u < -eps || v < -eps || u + v > 1.0 + eps)
    {
      return 0;
    }
    t[0] = Dot(e2, q) / det;
    return 1;
  }
  // The bilinear patch P(u, v) = p0 + u b + v c + u v a through p0 (0,0), p1 (1,0), p2 (1,1),
  // p3 (0,1): both components of P - O orthogonal to the ray vanish, two bilinear equations
  // whose elimination leaves a quadratic in u.
  double a[3], b[3], cc[3], e[3];
  for (int k = 0; k < 3; ++k)
  {
    a[k] = p[2][k] - p[1][k] - p[3][k] + p[0][k];
    b[k] = p[1][k] - p[0][k];
    cc[k] = p[3][k] - p[0][k];
    e[k] = p[0][k] - ray.O[k];
  }
  const double A1 = Dot(a, ray.E1), B1 = Dot(b, ray.E1), C1 = Dot(cc, ray.E1), D1 = Dot(e, ray.E1);
  const double A2 = Dot(a, ray.E2), B2 = Dot(b, ray.E2), C2 = Dot(cc, ray.E2), D2 = Dot(e, ray.E2);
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
    const double q = -0.5 * (qb + (qb >= 0.0 ? sq : -sq));
    roots[nRoots++] = q / qa;
    if (q != 0.0)
    {
      roots[nRoots++] = qc / q;
    }
  }
  int hits = 0;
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
    double point[3];
    for (int k = 0; k < 3; ++k)
    {
      point[k] = e[k] + u * b[k] + v * cc[k] + u * v * a[k];
    }
    t[hits++] = Dot(point, ray.D);
  }
  if (hits == 2 && t[1] < t[0])
  {
    std::swap(t[0], t[1]);
  }
  return hits;
}

bool NativeCellWalk::Enters(const WalkRay& ray, std::int64_t cell, int face, double) const
{
  // The face's normal (Newell's, over its corners) turned away from the cell's centroid.
  const std::size_t c = static_cast<std::size_t>(cell);
  const FaceTable& table = Faces(this->Types[c]);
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
  const int size = NativeCellSize(this->Types[c]);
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
  return side * Dot(normal, ray.D) < 0.0;
}

double NativeCellWalk::ScalarAt(const WalkRay& ray, std::int64_t cell, double t, double r[3]) const
{
  const std::size_t c = static_cast<std::size_t>(cell);
  const NativeCellType type = this->Types[c];
  const int n = NativeCellSize(type);
  const double* p[8];
  for (int k = 0; k < n; ++k)
  {
    p[k] = &this->Points[3 * static_cast<std::size_t>(this->CellPoints[c][k])];
  }
  const double x[3] = { ray.O[0] + t * ray.D[0], ray.O[1] + t * ray.D[1], ray.O[2] + t * ray.D[2] };
  NativeParametricCoordinates(type, p, x, r);
  double w[8];
  NativeShapeFunctions(type, r, w);
  double s = 0.0;
  for (int k = 0; k < n; ++k)
  {
    s += w[k] * this->PointScalars[static_cast<std::size_t>(this->CellPoints[c][k])];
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
  bool Add(double s0, double s1, double length)
  {
    CompositeFrontToBack(
      this->Acc, IntegrateSegment(this->TF, s0, s1, length, this->Mode, this->Interval));
    return this->Acc.A >= this->TerminationAlpha;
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

template <class Sink>
bool NativeCellWalk::Integrate(
  const WalkRay& ray, std::int64_t cell, double t0, double t1, Sink& sink) const
{
  const std::size_t c = static_cast<std::size_t>(cell);
  if (!(t1 > t0))
  {
    return false;
  }
  if (!this->CellScalarValues.empty())
  {
    const double s = this->CellScalarValues[c];
    return sink.Add(s, s, t1 - t0);
  }
  const NativeCellType type = this->Types[c];
  double r0[3] = { 0.25, 0.25, 0.25 }, r1[3];
  const double s0 = this->ScalarAt(ray, cell, t0, r0);
  std::copy(r0, r0 + 3, r1);
  const double s1 = this->ScalarAt(ray, cell, t1, r1);
  if (type == NativeCellType::Tetra)
  {
    return sink.Add(s0, s1, t1 - t0);
  }
  const double tolerance = this->Tolerance * this->ScalarSpan;
  // Bisection, front piece first (the order compositing needs), depth at most 8.
  struct Piece
  {
    double T0, T1, S0, S1;
    double R0[3], R1[3];
    int Depth;
  };
  Piece stack[16];
  int top = 0;
  stack[top++] = Piece{ t0, t1, s0, s1, { r0[0], r0[1], r0[2] }, { r1[0], r1[1], r1[2] }, 0 };
  while (top > 0)
  {
    const Piece piece = stack[--top];
    double ts[5], ss[5], rs[5][3];
    ts[0] = piece.T0;
    ts[4] = piece.T1;
    ss[0] = piece.S0;
    ss[4] = piece.S1;
    bool linear = true;
    for (int k = 1; k < 4; ++k)
    {
      const double f = 0.25 * k;
      ts[k] = piece.T0 + f * (piece.T1 - piece.T0);
      for (int a = 0; a < 3; ++a)
      {
        rs[k][a] = piece.R0[a] + f * (piece.R1[a] - piece.R0[a]);
      }
      ss[k] = this->ScalarAt(ray, cell, ts[k], rs[k]);
      linear = linear && std::fabs(ss[k] - (piece.S0 + f * (piece.S1 - piece.S0))) <= tolerance;
    }
    if (linear || piece.Depth >= 7)
    {
      for (int k = 0; k < 4; ++k)
      {
        if (sink.Add(ss[k], ss[k + 1], ts[k + 1] - ts[k]))
        {
          return true;
        }
      }
      continue;
    }
    // The back half first onto the stack, so that the front half is taken next.
    Piece back{ ts[2], piece.T1, ss[2], piece.S1, { rs[2][0], rs[2][1], rs[2][2] },
      { piece.R1[0], piece.R1[1], piece.R1[2] }, piece.Depth + 1 };
    Piece front{ piece.T0, ts[2], piece.S0, ss[2], { piece.R0[0], piece.R0[1], piece.R0[2] },
      { rs[2][0], rs[2][1], rs[2][2] }, piece.Depth + 1 };
    stack[top++] = back;
    stack[top++] = front;
  }
  return false;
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
    double t[2];
    const int n = this->IntersectFace(ray, slot / 8, static_cast<int>(slot % 8), t);
    for (int k = 0; k < n; ++k)
    {
      if (t[k] < ray.TFar && this->Enters(ray, slot / 8, static_cast<int>(slot % 8), t[k]))
      {
        entries.push_back(Hit{ t[k], slot / 8, static_cast<int>(slot % 8) });
      }
    }
  };
  for (std::int64_t k = this->BinStart[ray.Bin]; k < this->BinStart[ray.Bin + 1]; ++k)
  {
    test(this->BinFaces[static_cast<std::size_t>(k)]);
  }
  for (std::int64_t f : this->EveryBinFaces)
  {
    test(f);
  }
  std::sort(entries.begin(), entries.end(), [](const Hit& a, const Hit& b) { return a.T < b.T; });

  const double slack = 1e-10 * (this->CoordinateScale + std::fabs(ray.TFar));
  const std::int64_t maxSteps = static_cast<std::int64_t>(this->Types.size()) + 16;
  double lastExit = -std::numeric_limits<double>::infinity();
  for (const Hit& entry : entries)
  {
    if (entry.T < lastExit - slack)
    {
      continue; // inside a part of the line already walked (or the twin of a seam's face)
    }
    if (entry.T >= ray.TFar)
    {
      break;
    }
    ++stats.Entries;
    std::int64_t cell = entry.Cell;
    int face = entry.Face;
    double tIn = entry.T;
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
      const FaceTable& table = Faces(this->Types[c]);
      // The nearest crossing beyond the entry; failing that (the ray touches the cell at an edge or
      // a vertex), a crossing at the entry into a cell not yet in this touch chain.
      double bestT = std::numeric_limits<double>::infinity();
      int bestFace = -1;
      double touchGap = std::numeric_limits<double>::infinity();
      int touchFace = -1;
      double touchT = tIn;
      for (int f = 0; f < table.Count; ++f)
      {
        if (f == face)
        {
          continue;
        }
        double t[2];
        const int n = this->IntersectFace(ray, cell, f, t);
        for (int k = 0; k < n; ++k)
        {
          if (t[k] > tIn + slack)
          {
            if (t[k] < bestT)
            {
              bestT = t[k];
              bestFace = f;
            }
            break;
          }
          if (t[k] >= tIn - slack && std::fabs(t[k] - tIn) < touchGap)
          {
            const std::int32_t across = this->Neighbors[c][f];
            bool seen = false;
            for (int q = 0; q < touches && across >= 0; ++q)
            {
              seen = seen || touchChain[q] == across / 8;
            }
            if (!seen)
            {
              touchGap = std::fabs(t[k] - tIn);
              touchFace = f;
              touchT = t[k];
            }
          }
        }
      }
      double tOut;
      int exitFace;
      if (bestFace >= 0)
      {
        tOut = bestT;
        exitFace = bestFace;
        touches = 0;
      }
      else if (touchFace >= 0 && touches < 32)
      {
        tOut = std::max(tIn, touchT);
        exitFace = touchFace;
        touchChain[touches++] = cell;
      }
      else
      {
        ++stats.DeadEnds;
        lastExit = tIn;
        break;
      }
      const double a = std::max(tIn, ray.TNear), b = std::min(tOut, ray.TFar);
      if (b > a && (!compositing || this->Visible[c] == 1) && this->Visible[c] != 0)
      {
        if (this->Integrate(ray, cell, a, b, sink))
        {
          ++stats.EarlyTerminations;
          return;
        }
      }
      if (tOut >= ray.TFar)
      {
        return;
      }
      const std::int32_t across = this->Neighbors[c][exitFace];
      if (across < 0)
      {
        lastExit = tOut;
        break;
      }
      cell = across / 8;
      face = across % 8;
      tIn = tOut;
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
  return this->Types.capacity() * sizeof(NativeCellType) +
    this->CellPoints.capacity() * sizeof(this->CellPoints[0]) +
    this->Neighbors.capacity() * sizeof(this->Neighbors[0]) +
    this->Points.capacity() * sizeof(double) + this->PointScalars.capacity() * sizeof(double) +
    this->CellScalarValues.capacity() * sizeof(double) + this->Visible.capacity() +
    (this->BoundaryFaces.capacity() + this->BinStart.capacity() + this->BinFaces.capacity() +
      this->EveryBinFaces.capacity()) *
    sizeof(std::int64_t);
}
}
