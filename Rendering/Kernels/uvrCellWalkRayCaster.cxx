#include "uvrCellWalkRayCaster.h"
#include "uvrVector3.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace uvr
{
namespace
{
bool Normalize(double* v)
{
  const double n = std::sqrt(Dot(v, v));
  if (!(n > 0.0) || !std::isfinite(n))
  {
    return false;
  }
  v[0] /= n;
  v[1] /= n;
  v[2] /= n;
  return true;
}

void TwoSum(double a, double b, double& s, double& e)
{
  s = a + b;
  const double bv = s - a;
  const double av = s - bv;
  e = (a - av) + (b - bv);
}

// Exact sign of px*qy - py*qx. A floating-point filter decides almost always; otherwise the four
// exact terms (products split by fma) are summed into a non-overlapping expansion (Shewchuk 1997),
// whose most significant non-zero component carries the sign. Exactness is what keeps the walk
// consistent: rounded signs can make a tet have one crossed face, or three.
#if defined(__GNUC__)
__attribute__((noinline))
#endif
int ExactSignDet2Expansion(double px, double py, double qx, double qy, double a, double b);

// The sign of px*qy - py*qx where the floating-point filter decides it, else 0; det: the
// floating-point value of px*qy - py*qx. Symmetric: swapping p and q swaps the two products, which
// negates the difference exactly and keeps the bound.
inline int FilteredSignDet2(double px, double py, double qx, double qy, double& det)
{
  const double a = px * qy;
  const double b = py * qx;
  det = a - b;
  const double bound = 4.0e-16 * (std::abs(a) + std::abs(b));
  return det > bound ? 1 : (det < -bound ? -1 : 0);
}

inline int FilteredSignDet2(double px, double py, double qx, double qy)
{
  double det;
  return FilteredSignDet2(px, py, qx, qy, det);
}

// The filter is small enough to inline into every edge test; the rare exact path stays out of line.
inline int ExactSignDet2(double px, double py, double qx, double qy)
{
  const int s = FilteredSignDet2(px, py, qx, qy);
  return s != 0 ? s : ExactSignDet2Expansion(px, py, qx, qy, px * qy, py * qx);
}

int ExactSignDet2Expansion(double px, double py, double qx, double qy, double a, double b)
{
  const double terms[4] = { std::fma(px, qy, -a), -std::fma(py, qx, -b), a, -b };
  double expansion[4];
  int n = 0;
  for (double term : terms)
  {
    double q = term;
    for (int k = 0; k < n; ++k)
    {
      double s;
      double e;
      TwoSum(q, expansion[k], s, e);
      expansion[k] = e;
      q = s;
    }
    expansion[n++] = q;
  }
  for (int k = n - 1; k >= 0; --k)
  {
    if (expansion[k] != 0.0)
    {
      return expansion[k] > 0.0 ? 1 : -1;
    }
  }
  return 0;
}
}

struct CellWalkRayCaster::Ray
{
  double O[3];
  double D[3]; ///< unit direction; distances along it are the ray parameter
  double E1[3];
  double E2[3]; ///< (E1, E2, D) is a right-handed orthonormal frame
  double TNear;
  double TFar;
  int I; ///< the pixel
  int J;
};

struct CellWalkRayCaster::Entry
{
  double T;
  double S;
  std::int64_t Tet;
  int Face;
  int Sign; ///< the face's FaceHit orientation
};

/// A point projected onto the ray's orthogonal plane (the ray passes through X = Y = 0), with its
/// depth.
struct CellWalkRayCaster::Vertex
{
  std::int64_t Id;
  double X;
  double Y;
  double T;
  double S;
};

namespace
{

template <typename Vtx, typename Record>
inline void ProjectRecord(const Record& p, std::int64_t id, const double* o, const double* d,
  const double* e1, const double* e2, Vtx& v)
{
  const double q[3] = { p.X[0] - o[0], p.X[1] - o[1], p.X[2] - o[2] };
  v.Id = id;
  v.X = Dot(q, e1);
  v.Y = Dot(q, e2);
  v.T = Dot(q, d);
  v.S = p.S;
}

// Sign of orient(ray, p, q) for p.Id < q.Id, zeros resolved by simulation of simplicity
// (Edelsbrunner and Muecke 1990): each point is perturbed in the plane, lower ids more, the ray
// point not at all.
template <typename Vtx>
#if defined(__GNUC__)
__attribute__((always_inline)) // hot and small once the exact path is out of line
#endif
inline int
SoSOrient(const Vtx& p, const Vtx& q)
{
  const int s = ExactSignDet2(p.X, p.Y, q.X, q.Y);
  if (s != 0)
  {
    return s;
  }
  if (q.Y != 0.0)
  {
    return q.Y > 0.0 ? 1 : -1;
  }
  if (q.X != 0.0)
  {
    return q.X > 0.0 ? -1 : 1;
  }
  if (p.Y != 0.0)
  {
    return p.Y > 0.0 ? -1 : 1;
  }
  return -1;
}

// Exactly antisymmetric as it stands (a product rounds alike either way round, and so does a
// difference negated), so both cells of a face get the same value without ordering by id.
template <typename Vtx>
double EdgeDet(const Vtx& a, const Vtx& b)
{
  return a.X * b.Y - a.Y * b.X;
}

// The sign of edge (a, b) against the ray, with EdgeDet(a, b) from the same pair of products.
// Evaluated in the canonical (lower id first) order so both cells of a face see the same answer.
// The filter is symmetric, so only the rare undecided case needs the order: no branch on the ids
// before it.
template <typename Vtx>
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
inline int
EdgeSignAndDet(const Vtx& a, const Vtx& b, double& det)
{
  const int s = FilteredSignDet2(a.X, a.Y, b.X, b.Y, det);
  if (s != 0)
  {
    return s;
  }
  return a.Id < b.Id ? SoSOrient(a, b) : -SoSOrient(b, a);
}

template <typename Vtx>
inline int EdgeSign(const Vtx& a, const Vtx& b)
{
  double det;
  return EdgeSignAndDet(a, b, det);
}

template <typename Vtx>
bool FaceHit(const Vtx& a, const Vtx& b, const Vtx& c, int& sign)
{
  if (a.Id == b.Id || b.Id == c.Id || c.Id == a.Id)
  {
    return false;
  }
  const int s1 = EdgeSign(a, b);
  if (EdgeSign(b, c) != s1 || EdgeSign(c, a) != s1)
  {
    return false;
  }
  sign = s1;
  return true;
}

// Where the ray crosses face (a, b, c), known to be hit with orientation `sign`. A face seen
// exactly edge-on contains a piece of the ray: an entry takes its near end, an exit its far end, so
// that the walk's lengths telescope to the full chord. detBC, detCA, detAB: EdgeDet of those edges,
// which a caller may already have.
template <typename Vtx>
void FacePointEdgeOn(const Vtx& a, const Vtx& b, const Vtx& c, bool farEnd, double& t, double& s);

template <typename Vtx>
#if defined(__GNUC__)
__attribute__((always_inline)) // once per step; the rare edge-on case stays out of line
#endif
inline void
FacePointFromDets(const Vtx& a, const Vtx& b, const Vtx& c, double detBC, double detCA,
  double detAB, int sign, bool farEnd, double& t, double& s)
{
  const double wa = std::max(0.0, sign * detBC);
  const double wb = std::max(0.0, sign * detCA);
  const double wc = std::max(0.0, sign * detAB);
  const double sum = wa + wb + wc;
  const double size2 =
    std::max({ a.X * a.X + a.Y * a.Y, b.X * b.X + b.Y * b.Y, c.X * c.X + c.Y * c.Y });
  if (sum > 1e-12 * size2)
  {
    const double inverse = 1.0 / sum;
    t = (wa * a.T + wb * b.T + wc * c.T) * inverse;
    s = (wa * a.S + wb * b.S + wc * c.S) * inverse;
    return;
  }
  FacePointEdgeOn(a, b, c, farEnd, t, s);
}

template <typename Vtx>
#if defined(__GNUC__)
__attribute__((noinline))
#endif
void FacePointEdgeOn(const Vtx& a, const Vtx& b, const Vtx& c, bool farEnd, double& t, double& s)
{
  // Edge-on: the projected points lie on a line through the ray; intersect the ray with the
  // triangle inside its own plane, using the coordinate along that line.
  const Vtx* v[3] = { &a, &b, &c };
  int far = 0;
  for (int k = 1; k < 3; ++k)
  {
    if (v[k]->X * v[k]->X + v[k]->Y * v[k]->Y > v[far]->X * v[far]->X + v[far]->Y * v[far]->Y)
    {
      far = k;
    }
  }
  const double lx = v[far]->X;
  const double ly = v[far]->Y;
  double xi[3];
  for (int k = 0; k < 3; ++k)
  {
    xi[k] = v[k]->X * lx + v[k]->Y * ly;
  }
  bool found = false;
  double bestT = 0.0;
  double bestS = 0.0;
  auto consider = [&](double tt, double ss)
  {
    if (!found || (farEnd ? tt > bestT : tt < bestT))
    {
      bestT = tt;
      bestS = ss;
      found = true;
    }
  };
  for (int k = 0; k < 3; ++k)
  {
    const int m = (k + 1) % 3;
    if (xi[k] == 0.0)
    {
      consider(v[k]->T, v[k]->S);
    }
    if ((xi[k] < 0.0 && xi[m] > 0.0) || (xi[k] > 0.0 && xi[m] < 0.0))
    {
      const double w = xi[k] / (xi[k] - xi[m]);
      consider(v[k]->T + w * (v[m]->T - v[k]->T), v[k]->S + w * (v[m]->S - v[k]->S));
    }
  }
  if (!found)
  {
    // All on one side: the perturbation alone put the ray inside; the nearest point stands in.
    int near = 0;
    for (int k = 1; k < 3; ++k)
    {
      if (std::abs(xi[k]) < std::abs(xi[near]))
      {
        near = k;
      }
    }
    consider(v[near]->T, v[near]->S);
  }
  t = bestT;
  s = bestS;
}

template <typename Vtx>
void FacePoint(
  const Vtx& a, const Vtx& b, const Vtx& c, int sign, bool farEnd, double& t, double& s)
{
  FacePointFromDets(a, b, c, EdgeDet(b, c), EdgeDet(c, a), EdgeDet(a, b), sign, farEnd, t, s);
}

// The local vertices other than f, in increasing order.
constexpr int kSortedOthers[4][3] = { { 1, 2, 3 }, { 0, 2, 3 }, { 0, 1, 3 }, { 0, 1, 2 } };

// The local face of `tet` opposite its one vertex that is not in `ids`, or -1 when the tet does
// not hold all three (a seam whose sides keep their own points, a corrupt adjacency).
template <typename Index>
int FaceOpposite(const Index* tetIds, const std::int64_t ids[3])
{
  int opposite = -1;
  int missing = 0;
  for (int k = 0; k < 4; ++k)
  {
    if (tetIds[k] != ids[0] && tetIds[k] != ids[1] && tetIds[k] != ids[2])
    {
      opposite = k;
      ++missing;
    }
  }
  return missing == 1 ? opposite : -1;
}
}

void CellWalkRayCaster::SetMesh(const TetMeshView& mesh, const std::vector<std::int64_t>& neighbors,
  const double* pointScalars, const std::int64_t* joinedTets)
{
  this->GradientsCurrent = false;
  this->BoundaryFaces.clear();
  this->Tets.clear();
  this->PointRecords.clear();
  this->OwnIds.clear();
  this->JoinedIds.clear();
  this->AdjacentTets.clear();
  constexpr std::int64_t kMaxPoints = std::numeric_limits<std::int32_t>::max();
  constexpr std::int64_t kMaxTets = std::int64_t(1) << 29; // 4 * tet + face fits an int32
  if (neighbors.size() != static_cast<std::size_t>(4 * mesh.NumberOfTets) ||
    mesh.NumberOfTets >= kMaxTets || mesh.NumberOfPoints > kMaxPoints)
  {
    return;
  }
  this->PointRecords.resize(static_cast<std::size_t>(mesh.NumberOfPoints));
  double maxNorm = 0.0;
  for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
  {
    const double* x = mesh.Points + 3 * p;
    std::copy(x, x + 3, this->PointRecords[static_cast<std::size_t>(p)].X);
    const double norm = std::fabs(x[0]) + std::fabs(x[1]) + std::fabs(x[2]);
    if (std::isfinite(norm))
    {
      maxNorm = std::max(maxNorm, norm);
    }
  }
  this->CoordinateScale = maxNorm;
  this->Tets.resize(static_cast<std::size_t>(mesh.NumberOfTets));
  const bool joined =
    joinedTets && !std::equal(mesh.Tets, mesh.Tets + 4 * mesh.NumberOfTets, joinedTets);
  if (joined)
  {
    // Kept: which corners join depends on the scalars, so new scalars repack the tets.
    this->OwnIds.assign(mesh.Tets, mesh.Tets + 4 * mesh.NumberOfTets);
    this->JoinedIds.assign(joinedTets, joinedTets + 4 * mesh.NumberOfTets);
    this->AdjacentTets.assign(neighbors.begin(), neighbors.end());
  }
  this->CopyPointScalars(pointScalars);
  this->PackTets(mesh.Tets, joined ? joinedTets : nullptr, neighbors.data());
}

void CellWalkRayCaster::SetPointScalars(const double* pointScalars)
{
  this->CopyPointScalars(pointScalars);
  if (!this->OwnIds.empty())
  {
    this->PackTets(this->OwnIds.data(), this->JoinedIds.data(), this->AdjacentTets.data());
  }
}

void CellWalkRayCaster::SetShading(const ShadingSettings& shading)
{
  this->Shading = shading;
  if (!(shading.Shade || shading.GradientOpacity))
  {
    return;
  }
  if (this->GradientsCurrent && this->Gradients.size() == 3 * this->Tets.size())
  {
    return;
  }
  // Per tet from its packed points and scalars; cell scalars are constant in a tet: no gradient.
  this->Gradients.assign(3 * this->Tets.size(), 0.0);
  if (!this->CellScalars)
  {
    for (std::size_t t = 0; t < this->Tets.size(); ++t)
    {
      const double* p[4];
      double values[4];
      for (int k = 0; k < 4; ++k)
      {
        const PackedPoint& point =
          this->PointRecords[static_cast<std::size_t>(this->Tets[t].Points[k])];
        p[k] = point.X;
        values[k] = point.S;
      }
      TetGradient(p, values, &this->Gradients[3 * t]);
    }
  }
  this->GradientsCurrent = true;
}

void CellWalkRayCaster::CopyPointScalars(const double* pointScalars)
{
  this->GradientsCurrent = false;
  for (std::size_t p = 0; p < this->PointRecords.size(); ++p)
  {
    this->PointRecords[p].S = pointScalars ? pointScalars[p] : 0.0;
  }
}

void CellWalkRayCaster::PackTets(
  const std::int64_t* ownIds, const std::int64_t* joinedIds, const std::int64_t* neighbors)
{
  const std::int64_t numberOfPoints = static_cast<std::int64_t>(this->PointRecords.size());
  const std::int64_t numberOfTets = static_cast<std::int64_t>(this->Tets.size());
  // A corner on a joined seam takes its joined id only where its own scalar equals the joined
  // point's: where the field jumps across the seam both sides keep their own points (and so
  // their own values), the face stays boundary and the walk re-enters across it.
  auto cornerId = [&](std::int64_t t, int k)
  {
    const std::int64_t own = ownIds[4 * t + k];
    if (!joinedIds)
    {
      return own;
    }
    const std::int64_t other = joinedIds[4 * t + k];
    if (other == own || own < 0 || own >= numberOfPoints || other < 0 || other >= numberOfPoints)
    {
      return own;
    }
    const double a = this->PointRecords[static_cast<std::size_t>(own)].S;
    const double b = this->PointRecords[static_cast<std::size_t>(other)].S;
    return a == b || (std::isnan(a) && std::isnan(b)) ? other : own;
  };
  this->BoundaryFaces.clear();
  // Each tet's points in increasing id order (face f stays opposite vertex f, so its neighbours
  // move with them): two tets then list the points of their shared face in the same order, and the
  // walk carries that face's projections and edge signs over without searching or flipping.
  std::vector<bool> valid(static_cast<std::size_t>(numberOfTets));
  for (std::int64_t t = 0; t < numberOfTets; ++t)
  {
    std::int64_t ids[4];
    bool ok = true;
    for (int k = 0; k < 4; ++k)
    {
      ids[k] = cornerId(t, k);
      ok = ok && ids[k] >= 0 && ids[k] < numberOfPoints;
    }
    valid[static_cast<std::size_t>(t)] = ok;
    int order[4] = { 0, 1, 2, 3 };
    std::sort(order, order + 4, [&ids](int a, int b) { return ids[a] < ids[b]; });
    PackedTet& record = this->Tets[static_cast<std::size_t>(t)];
    for (int k = 0; k < 4; ++k)
    {
      // An invalid tet keeps point 0 in every slot: it is never entered (no boundary face, and
      // neighbours of valid tets never point at it), but reads stay in bounds.
      record.Points[k] = ok ? static_cast<std::int32_t>(ids[order[k]]) : 0;
      const std::int64_t nb = neighbors[4 * t + order[k]];
      record.Neighbors[k] = nb >= 0 && nb < numberOfTets ? static_cast<std::int32_t>(nb) : -1;
    }
  }
  // Neighbours as 4 * tet + the local face of the neighbour that is the shared face, -1 at the
  // boundary and where the two tets do not share the face's three points (a corrupt adjacency, or
  // a seam the scalars keep apart).
  for (std::int64_t t = 0; t < numberOfTets; ++t)
  {
    PackedTet& record = this->Tets[static_cast<std::size_t>(t)];
    for (int f = 0; f < 4; ++f)
    {
      const std::int32_t nb = record.Neighbors[f];
      if (nb < 0)
      {
        continue;
      }
      const std::int64_t shared[3] = { record.Points[kSortedOthers[f][0]],
        record.Points[kSortedOthers[f][1]], record.Points[kSortedOthers[f][2]] };
      const int in = FaceOpposite(this->Tets[static_cast<std::size_t>(nb)].Points, shared);
      record.Neighbors[f] = in >= 0 ? 4 * nb + in : -1;
    }
  }
  for (std::int64_t t = 0; t < numberOfTets; ++t)
  {
    if (!valid[static_cast<std::size_t>(t)])
    {
      continue;
    }
    for (int f = 0; f < 4; ++f)
    {
      if (this->Tets[static_cast<std::size_t>(t)].Neighbors[f] < 0)
      {
        this->BoundaryFaces.push_back(BoundaryFace{ t, f });
      }
    }
  }
}

void CellWalkRayCaster::SetBackground(double r, double g, double b)
{
  this->Background[0] = r;
  this->Background[1] = g;
  this->Background[2] = b;
}

bool CellWalkRayCaster::SetView(const SampleView& view)
{
  this->Width = 0;
  this->Height = 0;
  this->Bins.Clear();
  if (!PixelRays::Make(view, this->Rays))
  {
    return false;
  }
  const int width = view.Width, height = view.Height;
  double left[3], right[3];
  this->Rays->Unproject(0.0, 0.5 * height, -1.0, left);
  this->Rays->Unproject(width, 0.5 * height, -1.0, right);
  for (int k = 0; k < 3; ++k)
  {
    this->Right[k] = right[k] - left[k];
  }
  if (!Normalize(this->Right))
  {
    this->Rays.reset();
    return false;
  }
  this->Width = width;
  this->Height = height;

  // Every boundary face's pixel footprint; only faces cut by the eye's plane have no bounded one,
  // and every ray tests those.
  const std::size_t nFaces = this->BoundaryFaces.size();
  std::vector<PixelBox> boxes(nFaces); // X0 > X1 marks "not binned"
  std::vector<std::int64_t> unbounded;
  for (std::size_t f = 0; f < nFaces; ++f)
  {
    const BoundaryFace& bf = this->BoundaryFaces[f];
    const std::int32_t* ids = this->Tets[static_cast<std::size_t>(bf.Tet)].Points;
    const double* corners[3];
    for (int k = 0; k < 3; ++k)
    {
      corners[k] =
        this->PointRecords[static_cast<std::size_t>(ids[kTetFaceVertices[bf.Face][k]])].X;
    }
    PixelBox& box = boxes[f];
    const Footprint footprint = this->Rays->FaceFootprint(corners, 3, box);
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

void CellWalkRayCaster::MakeClippedRay(int i, int j, Ray& ray) const
{
  this->Rays->UnitRay(i + 0.5, j + 0.5, ray.O, ray.D, ray.TFar);
  ray.TNear = 0.0;
}

void CellWalkRayCaster::MakeRay(int i, int j, Ray& ray) const
{
  this->MakeClippedRay(i, j, ray);
  if (this->FarLimits)
  {
    // NaN compares false: no limit.
    const double limit = this->FarLimits[static_cast<std::size_t>(j) * this->Width + i];
    if (limit < ray.TFar)
    {
      ray.TFar = limit;
    }
  }
  ray.I = i;
  ray.J = j;
  const double rd = Dot(this->Right, ray.D);
  for (int k = 0; k < 3; ++k)
  {
    ray.E1[k] = this->Right[k] - rd * ray.D[k];
  }
  Normalize(ray.E1);
  Cross(ray.D, ray.E1, ray.E2);
}

double CellWalkRayCaster::DistanceOfDepth(int i, int j, double z) const
{
  if (!this->Rays)
  {
    return 0.0;
  }
  return this->Rays->DistanceOfDepth(i + 0.5, j + 0.5, z);
}

inline void CellWalkRayCaster::ProjectPoint(const Ray& ray, std::int32_t id, Vertex& v) const
{
  ProjectRecord(
    this->PointRecords[static_cast<std::size_t>(id)], id, ray.O, ray.D, ray.E1, ray.E2, v);
}

void CellWalkRayCaster::ProjectTet(const Ray& ray, std::int64_t tet, Vertex* v) const
{
  const std::int32_t* ids = this->Tets[static_cast<std::size_t>(tet)].Points;
  for (int k = 0; k < 4; ++k)
  {
    this->ProjectPoint(ray, ids[k], v[k]);
  }
}

void CellWalkRayCaster::ProjectFace(const Ray& ray, std::int64_t tet, int face, Vertex* v) const
{
  const std::int32_t* ids = this->Tets[static_cast<std::size_t>(tet)].Points;
  const int* fv = kTetFaceVertices[face];
  for (int k = 0; k < 3; ++k)
  {
    this->ProjectPoint(ray, ids[fv[k]], v[k]);
  }
}

bool CellWalkRayCaster::ClassifyEntry(
  const Ray& ray, std::int64_t tet, int face, double tFace) const
{
  // A boundary crossing enters the mesh when the walk into its tet moves forward along the ray.
  // Only where that walk does not advance (flat tets, edge-on faces) is anything else needed.
  std::int64_t cur = tet;
  int in = face;
  Vertex v[4];
  for (int step = 0; step < 8; ++step)
  {
    this->ProjectTet(ray, cur, v);
    int out = -1;
    int sign = 0;
    for (int f = 0; f < 4 && out < 0; ++f)
    {
      const int* fv = kTetFaceVertices[f];
      if (f != in && FaceHit(v[fv[0]], v[fv[1]], v[fv[2]], sign))
      {
        out = f;
      }
    }
    if (out < 0)
    {
      return false;
    }
    const int* fv = kTetFaceVertices[out];
    double t;
    double s;
    FacePoint(v[fv[0]], v[fv[1]], v[fv[2]], sign, true, t, s);
    // Depths of coplanar points differ by rounding only: a flat tet must not decide by that noise.
    double tMin = v[0].T;
    double tMax = v[0].T;
    for (int k = 1; k < 4; ++k)
    {
      tMin = std::min(tMin, v[k].T);
      tMax = std::max(tMax, v[k].T);
    }
    const double tol = 1e-9 * (tMax - tMin) + 4e-16 * (std::abs(tMin) + std::abs(tMax));
    if (std::abs(t - tFace) > tol)
    {
      return t > tFace;
    }
    if (step == 0)
    {
      // Geometry decides when it can: the face's outward normal against the ray direction.
      const std::int32_t* ids = this->Tets[static_cast<std::size_t>(tet)].Points;
      const int* bv = kTetFaceVertices[face];
      const double* a = this->PointRecords[static_cast<std::size_t>(ids[bv[0]])].X;
      const double* b = this->PointRecords[static_cast<std::size_t>(ids[bv[1]])].X;
      const double* c = this->PointRecords[static_cast<std::size_t>(ids[bv[2]])].X;
      const double* p = this->PointRecords[static_cast<std::size_t>(ids[face])].X;
      const double ab[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
      const double ac[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
      const double ap[3] = { p[0] - a[0], p[1] - a[1], p[2] - a[2] };
      double n[3];
      Cross(ab, ac, n);
      const double side = Dot(n, ap);
      const double facing = Dot(n, ray.D);
      const double nn = std::sqrt(Dot(n, n));
      if (std::abs(side) > 1e-9 * nn * std::sqrt(Dot(ap, ap)) && std::abs(facing) > 1e-9 * nn)
      {
        // Entering means moving towards the opposite vertex's side of the face.
        return (side > 0.0) == (facing > 0.0);
      }
    }
    const std::int32_t across = this->Tets[static_cast<std::size_t>(cur)].Neighbors[out];
    if (across < 0)
    {
      return false;
    }
    in = across & 3;
    cur = across >> 2;
  }
  return false;
}

namespace
{
// Emission-absorption in depth order. Segments wait in a small batch and are integrated together:
// the walk is one long chain of dependent steps, the integrations are independent of it and of
// each other, so apart they overlap in the processor instead of queueing behind each step. They
// are composited in order with the same termination test, so the image is the same; at most a
// batch's worth of steps is walked past the termination.
struct CompositeSink
{
  const TransferFunction& TF;
  IntegrationMode Mode;
  double TerminationAlpha;
  RayCastStats& Stats;
  /// Lighting and gradient opacity (nullptr: neither): the settings, the tets' gradients and the
  /// ray's direction.
  const ShadingSettings* Shading;
  const double* Gradients;
  const double* Direction;
  RGBA Acc;
  IntervalHint Interval; // the transfer-function interval of the last segment, along this ray
  struct Segment
  {
    double SFront, SBack, Length;
    std::int64_t Tet;
  };
  static constexpr int kBatch = 16;
  Segment Batch[kBatch];
  int Pending = 0;
  bool Terminated = false;

  /// True once the ray's opacity reached the termination: the walk stops.
  bool Add(double sFront, double sBack, double length, std::int64_t tet)
  {
    this->Batch[this->Pending++] = Segment{ sFront, sBack, length, tet };
    return this->Pending == kBatch && this->Finish();
  }
  bool Finish()
  {
    for (int k = 0; k < this->Pending && !this->Terminated; ++k)
    {
      const Segment& segment = this->Batch[k];
      if (this->Shading)
      {
        this->CompositeShaded(segment);
      }
      else
      {
        CompositeFrontToBack(this->Acc,
          IntegrateSegment(
            this->TF, segment.SFront, segment.SBack, segment.Length, this->Mode, this->Interval));
      }
      if (this->Acc.A >= this->TerminationAlpha)
      {
        ++this->Stats.EarlyTerminations;
        this->Terminated = true;
      }
    }
    this->Pending = 0;
    return this->Terminated;
  }
  void CompositeShaded(const Segment& segment)
  {
    const double* g = this->Gradients + 3 * segment.Tet;
    double length = segment.Length;
    if (this->Shading->GradientOpacity)
    {
      length *= this->Shading->GradientOpacityFunction.Evaluate(std::sqrt(Dot(g, g)));
    }
    RGBA rgba =
      IntegrateSegment(this->TF, segment.SFront, segment.SBack, length, this->Mode, this->Interval);
    if (this->Shading->Shade)
    {
      double a[3], b[3];
      ShadingFactors(*this->Shading, g, this->Direction, a, b);
      ApplyShading(rgba, a, b);
    }
    CompositeFrontToBack(this->Acc, rgba);
  }
};

// The order-independent blend modes: every segment of the ray counts.
struct BlendSink
{
  RayBlend& Blend;
  bool Add(double sFront, double sBack, double length, std::int64_t)
  {
    this->Blend.Add(sFront, sBack, length);
    return false;
  }
  bool Finish() { return false; }
};
}

template <class Sink>
void CellWalkRayCaster::Walk(const Ray& ray, RayCastStats& stats, std::vector<Entry>& entries,
  Sink& sink, bool skipInvisible) const
{
  if (this->Width <= 0 || this->BoundaryFaces.empty() || !(ray.TFar > ray.TNear))
  {
    return;
  }
  entries.clear();
  auto test = [&](std::int64_t f)
  {
    const BoundaryFace& bf = this->BoundaryFaces[static_cast<std::size_t>(f)];
    Vertex v[3];
    this->ProjectFace(ray, bf.Tet, bf.Face, v);
    int sign = 0;
    if (!FaceHit(v[0], v[1], v[2], sign))
    {
      return;
    }
    double t;
    double s;
    FacePoint(v[0], v[1], v[2], sign, false, t, s);
    if (t < ray.TFar && this->ClassifyEntry(ray, bf.Tet, bf.Face, t))
    {
      entries.push_back(Entry{ t, s, bf.Tet, bf.Face, sign });
    }
  };
  this->Bins.ForPixel(ray.I, ray.J, test);
  std::sort(
    entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.T < b.T; });

  const std::int64_t maxSteps = static_cast<std::int64_t>(this->Tets.size()) + 16;
  double lastExit = -std::numeric_limits<double>::infinity();
  // The walk carries the face it entered by: its three projected points (the ray crosses it with
  // orientation Sign: EdgeSign(F[i], F[i+1]) == Sign for each of its edges), their edge
  // determinants, and the tet's fourth point D. The ray leaves by one of the three faces that
  // contain D, the one between the two face points on either side of the ray as seen from D:
  // three new edge signs decide it, and that face, with D, is the next tet's entry face.
  struct WalkFace
  {
    Vertex F[3];
    double Det[3]; ///< EdgeDet(F[i], F[(i + 1) % 3])
    int Sign;
  };
  WalkFace face;
  for (const Entry& e : entries)
  {
    // A boundary face the walk left by may lie on another one (a seam kept apart, blocks that
    // touch): the same point computed from the other face's points differs by rounding, so an
    // entry that far before the last exit is that face's twin, not a cell already walked through.
    const double slack = 1e-10 * (std::fabs(lastExit) + this->CoordinateScale);
    if (e.T < lastExit - slack)
    {
      continue;
    }
    if (e.T >= ray.TFar)
    {
      break;
    }
    ++stats.Entries;
    std::int64_t cur = e.Tet;
    int in = e.Face;
    double t0 = e.T;
    double s0 = e.S;
    this->ProjectFace(ray, cur, in, face.F);
    for (int m = 0; m < 3; ++m)
    {
      face.Det[m] = EdgeDet(face.F[m], face.F[(m + 1) % 3]);
    }
    face.Sign = e.Sign;
    for (std::int64_t step = 0;; ++step)
    {
      if (step > maxSteps)
      {
        ++stats.GuardHits;
        sink.Finish();
        return;
      }
      const PackedTet& tet = this->Tets[static_cast<std::size_t>(cur)];
      Vertex d;
      this->ProjectPoint(ray, tet.Points[in], d);
      Vertex* f = face.F;
      double dd[3];
      int q[3];
      for (int m = 0; m < 3; ++m)
      {
        q[m] = face.Sign * EdgeSignAndDet(f[m], d, dd[m]);
      }
      // Exit (F[k+1], F[k+2], D) leaves out F[k]: its edges F[k+2]->D and D->F[k+1] turn with
      // the ray like the entry face's, i.e. q[k+2] > 0 and q[k+1] < 0; at most one k can.
      // Which of the three it is, is a coin toss per step: arithmetic, not branches, picks it.
      const int drop2 = (q[1] > 0) & (q[0] < 0);
      const int drop0 = (q[2] > 0) & (q[1] < 0);
      const int drop1 = (q[0] > 0) & (q[2] < 0);
      // A tet with a repeated point is never walked into: SetMesh links no face to it (its three
      // distinct points leave no opposite point) and ClassifyEntry finds that no boundary crossing
      // of it enters the mesh. Should one still be reached, it is a dead end like a tet without
      // exit.
      const bool distinct = d.Id != f[0].Id && d.Id != f[1].Id && d.Id != f[2].Id;
      if (!distinct || !(drop0 | drop1 | drop2))
      {
        ++stats.DeadEnds;
        lastExit = t0;
        break;
      }
      const int drop = 2 * drop2 + drop1; // the entry-face point the exit face leaves out
      static constexpr int kNextOf[3] = { 1, 2, 0 };
      static constexpr int kPrevOf[3] = { 2, 0, 1 };
      const int k1 = kNextOf[drop];
      const int k2 = kPrevOf[drop];
      const double exitDet[3] = { face.Det[k1], dd[k2], -dd[k1] };
      // The exit face's local index is the dropped point's: its rank in the tet's sorted ids.
      const std::int64_t dropped = f[drop].Id;
      const int out = (tet.Points[0] < dropped) + (tet.Points[1] < dropped) +
        (tet.Points[2] < dropped) + (tet.Points[3] < dropped);
      const Vertex kept1 = f[k1];
      const Vertex kept2 = f[k2];
      f[0] = kept1;
      f[1] = kept2;
      f[2] = d;
      ++stats.Steps;
      double t1;
      double s1;
      // The exit face keeps the entry face's orientation (its edge F[0]->F[1] is one of the entry
      // face's).
      FacePointFromDets(
        f[0], f[1], f[2], exitDet[1], exitDet[2], exitDet[0], face.Sign, true, t1, s1);
      std::copy(exitDet, exitDet + 3, face.Det);
      t1 = std::max(t1, t0);
      const double a = std::max(t0, ray.TNear);
      const double b = std::min(t1, ray.TFar);
      if (b > a && (!skipInvisible || !this->TetVisibility || this->TetVisibility[cur]))
      {
        const double span = t1 - t0;
        double sa, sb;
        if (this->CellScalars)
        {
          sa = sb = this->CellScalars[cur];
        }
        else
        {
          // Unclipped ends (the usual case) give the ratios 0 and 1 that the divisions would.
          const double ra = a == t0 ? 0.0 : (a - t0) / span;
          const double rb = b == t1 && std::isfinite(span) ? 1.0 : (b - t0) / span;
          sa = s0 + (s1 - s0) * ra;
          sb = s0 + (s1 - s0) * rb;
        }
        // A tet with a non-finite scalar is transparent (every crossing of it has one at an end).
        if (std::isfinite(sa) && std::isfinite(sb))
        {
          if (sink.Add(sa, sb, b - a, cur))
          {
            return;
          }
        }
      }
      if (t1 >= ray.TFar)
      {
        sink.Finish();
        return;
      }
      const std::int32_t across = tet.Neighbors[out];
      if (across < 0)
      {
        lastExit = t1;
        break;
      }
      cur = across >> 2;
      in = across & 3;
      t0 = t1;
      s0 = s1;
    }
  }
  sink.Finish();
}

RGBA CellWalkRayCaster::Cast(const Ray& ray, RayCastStats& stats, std::vector<Entry>& entries) const
{
  ++stats.Rays;
  if (IsCompositing(this->Blend.Mode))
  {
    const TransferFunction& tf =
      this->Blend.Mode == BlendMode::Absorption ? this->AbsorptionTF : this->TF;
    const bool shaded = (this->Shading.Shade || this->Shading.GradientOpacity) &&
      this->Gradients.size() == 3 * this->Tets.size();
    CompositeSink sink{ tf, this->Mode, this->TerminationAlpha, stats,
      shaded ? &this->Shading : nullptr, this->Gradients.data(), ray.D, {}, {}, {}, 0, false };
    this->Walk(ray, stats, entries, sink, true);
    return sink.Acc;
  }
  // Opacity does not select what these modes see: no tet is skipped.
  RayBlend blend(this->TF, this->Blend);
  BlendSink sink{ blend };
  this->Walk(ray, stats, entries, sink, false);
  return blend.Result();
}

RGBA CellWalkRayCaster::CastPixel(int i, int j, RayCastStats* stats) const
{
  RayCastStats local;
  std::vector<Entry> entries;
  RGBA out;
  if (this->Width > 0 && i >= 0 && j >= 0 && i < this->Width && j < this->Height)
  {
    Ray ray;
    this->MakeRay(i, j, ray);
    out = this->Cast(ray, local, entries);
  }
  if (stats)
  {
    stats->Add(local);
  }
  return out;
}

RayCastStats CellWalkRayCaster::RenderRows(
  int rowBegin, int rowEnd, float* image, float* volume) const
{
  return this->RenderTile(0, this->Width, rowBegin, rowEnd, image, volume);
}

RayCastStats CellWalkRayCaster::RenderTile(
  int x0, int x1, int y0, int y1, float* image, float* volume) const
{
  RayCastStats stats;
  std::vector<Entry> entries;
  x0 = std::max(x0, 0);
  x1 = std::min(x1, this->Width);
  y0 = std::max(y0, 0);
  y1 = std::min(y1, this->Height);
  for (int j = y0; j < y1; ++j)
  {
    for (int i = x0; i < x1; ++i)
    {
      Ray ray;
      this->MakeRay(i, j, ray);
      const RGBA c = this->Cast(ray, stats, entries);
      const std::size_t px = 4 * (static_cast<std::size_t>(j) * this->Width + i);
      const double bgw = 1.0 - c.A;
      image[px + 0] = static_cast<float>(c.R + bgw * this->Background[0]);
      image[px + 1] = static_cast<float>(c.G + bgw * this->Background[1]);
      image[px + 2] = static_cast<float>(c.B + bgw * this->Background[2]);
      image[px + 3] = static_cast<float>(c.A);
      if (volume)
      {
        volume[px + 0] = static_cast<float>(c.R);
        volume[px + 1] = static_cast<float>(c.G);
        volume[px + 2] = static_cast<float>(c.B);
        volume[px + 3] = static_cast<float>(c.A);
      }
    }
  }
  return stats;
}

RayCastStats CellWalkRayCaster::Render(std::vector<float>& image, std::vector<float>* volume) const
{
  const std::size_t n =
    4 * static_cast<std::size_t>(std::max(this->Width, 0)) * std::max(this->Height, 0);
  image.assign(n, 0.0f);
  if (volume)
  {
    volume->assign(n, 0.0f);
  }
  return this->RenderRows(0, this->Height, image.data(), volume ? volume->data() : nullptr);
}
}

namespace uvr
{
std::size_t CellWalkRayCaster::GetMemoryBytes() const
{
  return this->Tets.capacity() * sizeof(PackedTet) +
    this->PointRecords.capacity() * sizeof(PackedPoint) +
    (this->OwnIds.capacity() + this->JoinedIds.capacity() + this->AdjacentTets.capacity()) *
    sizeof(std::int64_t) +
    this->Gradients.capacity() * sizeof(double) +
    this->BoundaryFaces.capacity() * sizeof(BoundaryFace) + this->Bins.GetMemoryBytes();
}
}
