#include "uvrPolyhedronTetrahedralizer.h"

#include "uvrExactPredicates.h"
#include "uvrTetMeshVerifier.h"

// Without TETLIBRARY the header's terminatetetgen() calls exit(); with it, it throws the error
// code.
#ifndef TETLIBRARY
#define TETLIBRARY
#endif
#include <tetgen.h>

#include <algorithm>
#include <array>
#include <exception>
#include <mutex>

namespace uvr
{
namespace
{
std::mutex& TetGenMutex()
{
  static std::mutex m;
  return m;
}

// det(b-a, c-a, n) > 0: the triangle winds counter-clockwise about n.
int OrientAbout(const double* a, const double* b, const double* c, const double n[3])
{
  const double an[3] = { a[0] + n[0], a[1] + n[1], a[2] + n[2] };
  return Orient3D(a, b, c, an);
}

// Polygons with 5 or more nodes. `canonical` starts at the smallest id and runs towards its
// smaller neighbour, so both cells sharing the face compute bit-identical normals and choices.
void TriangulateCanonical(const std::vector<std::int64_t>& canonical, const double* points,
  std::vector<std::array<std::int64_t, 3>>& out)
{
  const int n = static_cast<int>(canonical.size());
  const auto P = [&](std::int64_t id) { return points + 3 * id; };
  double normal[3] = { 0, 0, 0 };
  for (int i = 0; i < n; ++i)
  {
    const double* p = P(canonical[i]);
    const double* q = P(canonical[(i + 1) % n]);
    normal[0] += (p[1] - q[1]) * (p[2] + q[2]);
    normal[1] += (p[2] - q[2]) * (p[0] + q[0]);
    normal[2] += (p[0] - q[0]) * (p[1] + q[1]);
  }

  bool fanValid = true;
  for (int t = 1; t + 1 < n && fanValid; ++t)
  {
    fanValid = OrientAbout(P(canonical[0]), P(canonical[t]), P(canonical[t + 1]), normal) > 0;
  }
  if (!fanValid)
  {
    std::vector<std::int64_t> ring = canonical;
    while (ring.size() > 3)
    {
      const int m = static_cast<int>(ring.size());
      int bestEar = -1;
      std::array<std::int64_t, 3> bestKey{};
      for (int i = 0; i < m; ++i)
      {
        const std::int64_t a = ring[(i + m - 1) % m], b = ring[i], c = ring[(i + 1) % m];
        if (OrientAbout(P(a), P(b), P(c), normal) <= 0)
        {
          continue;
        }
        bool empty = true;
        for (int j = 0; j < m && empty; ++j)
        {
          const std::int64_t q = ring[j];
          if (q == a || q == b || q == c)
          {
            continue;
          }
          empty = !(OrientAbout(P(a), P(b), P(q), normal) >= 0 &&
            OrientAbout(P(b), P(c), P(q), normal) >= 0 &&
            OrientAbout(P(c), P(a), P(q), normal) >= 0);
        }
        if (!empty)
        {
          continue;
        }
        std::array<std::int64_t, 3> key = { a, b, c };
        std::sort(key.begin(), key.end());
        if (bestEar < 0 || key < bestKey)
        {
          bestEar = i;
          bestKey = key;
        }
      }
      if (bestEar < 0)
      {
        break; // degenerate polygon: finish with the fan below
      }
      out.push_back({ ring[(bestEar + m - 1) % m], ring[bestEar], ring[(bestEar + 1) % m] });
      ring.erase(ring.begin() + bestEar);
    }
    if (ring.size() == 3)
    {
      out.push_back({ ring[0], ring[1], ring[2] });
      return;
    }
    // A degenerate remainder is fanned so the output still covers the face combinatorially.
    for (std::size_t t = 1; t + 1 < ring.size(); ++t)
    {
      out.push_back({ ring[0], ring[t], ring[t + 1] });
    }
    return;
  }
  for (int t = 1; t + 1 < n; ++t)
  {
    out.push_back({ canonical[0], canonical[t], canonical[t + 1] });
  }
}
}

void PolyhedronTetrahedralizer::TriangulateFace(
  const std::int64_t* face, int n, const double* points, std::vector<std::int64_t>& triangles)
{
  if (n < 3)
  {
    return;
  }
  if (n <= 4)
  {
    CellSplitter::AppendFanTriangulation(face, n, triangles);
    return;
  }
  const int start = static_cast<int>(std::min_element(face, face + n) - face);
  const bool reversed = face[(start + n - 1) % n] < face[(start + 1) % n];
  std::vector<std::int64_t> canonical(n);
  for (int i = 0; i < n; ++i)
  {
    canonical[i] = face[(start + (reversed ? n - i : i)) % n];
  }
  std::vector<std::array<std::int64_t, 3>> out;
  TriangulateCanonical(canonical, points, out);
  for (auto& t : out)
  {
    if (reversed)
    {
      std::swap(t[1], t[2]);
    }
    triangles.insert(triangles.end(), t.begin(), t.end());
  }
}

PolyhedronReport PolyhedronTetrahedralizer::TetrahedralizeCell(LinearCellType type,
  const std::int64_t* ids, const double* points, std::vector<std::int64_t>& tets,
  std::vector<SteinerPoint>& steiner) const
{
  const std::vector<int>* nodes;
  const std::vector<int>* offsets;
  if (!ids || !CellSplitter::FaceTable(type, nodes, offsets))
  {
    PolyhedronReport bad;
    bad.Error = "unsupported cell type";
    return bad;
  }
  std::vector<std::int64_t> faceIds, faceOffsets;
  for (int node : *nodes)
  {
    faceIds.push_back(ids[node]);
  }
  faceOffsets.assign(offsets->begin(), offsets->end());
  return this->Tetrahedralize(faceIds.data(), faceOffsets.data(),
    static_cast<std::int64_t>(faceOffsets.size()) - 1, points, tets, steiner);
}

PolyhedronReport PolyhedronTetrahedralizer::Tetrahedralize(const std::int64_t* faceIds,
  const std::int64_t* faceOffsets, std::int64_t numberOfFaces, const double* points,
  std::vector<std::int64_t>& tets, std::vector<SteinerPoint>& steiner) const
{
  PolyhedronReport report;
  if (!faceIds || !faceOffsets || !points || numberOfFaces < 4)
  {
    report.Error = "fewer than 4 faces or null input";
    return report;
  }

  std::vector<std::int64_t> triangles;
  for (std::int64_t f = 0; f < numberOfFaces; ++f)
  {
    const std::int64_t n = faceOffsets[f + 1] - faceOffsets[f];
    TriangulateFace(faceIds + faceOffsets[f], static_cast<int>(n), points, triangles);
  }
  std::vector<std::int64_t> unique(triangles);
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  const auto localOf = [&](std::int64_t id)
  { return static_cast<int>(std::lower_bound(unique.begin(), unique.end(), id) - unique.begin()); };
  const int m = static_cast<int>(unique.size());
  const int numberOfTriangles = static_cast<int>(triangles.size() / 3);

  // TetGen 1.5 frees its mesh in terminatetetgen() and again while unwinding (a double free), so
  // its error paths cannot be trusted: reject the inputs that lead there before calling it.
  {
    std::vector<std::pair<std::int64_t, std::int64_t>> edges;
    for (int t = 0; t < numberOfTriangles; ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        const std::int64_t a = triangles[3 * t + k], b = triangles[3 * t + (k + 1) % 3];
        edges.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();)
    {
      std::size_t j = i;
      while (j < edges.size() && edges[j] == edges[i])
      {
        ++j;
      }
      if (j - i != 2)
      {
        report.Error =
          "surface is not closed and manifold (an edge used " + std::to_string(j - i) + " times)";
        return report;
      }
      i = j;
    }
    if (TriangleSurfaceSelfIntersects(points, triangles.data(), numberOfTriangles))
    {
      report.Error = "surface is self-intersecting or has a zero-area triangle";
      return report;
    }
  }

  // Local copies for the check: input points first, then TetGen's Steiner points, as TetGen numbers
  // them.
  std::vector<double> localPoints;
  std::vector<std::int64_t> localTets;
  {
    std::lock_guard<std::mutex> lock(TetGenMutex());
    tetgenio in, out;
    in.firstnumber = 0;
    // tetgenio's destructor frees these lists with delete[], so they must come from new[].
    in.numberofpoints = m;
    in.pointlist = new REAL[3 * static_cast<std::size_t>(m)];
    for (int i = 0; i < m; ++i)
    {
      std::copy(points + 3 * unique[i], points + 3 * unique[i] + 3, in.pointlist + 3 * i);
    }
    in.numberoffacets = numberOfTriangles;
    in.facetlist = new tetgenio::facet[numberOfTriangles];
    for (int t = 0; t < numberOfTriangles; ++t)
    {
      tetgenio::facet& facet = in.facetlist[t];
      tetgenio::init(&facet);
      facet.numberofpolygons = 1;
      facet.polygonlist = new tetgenio::polygon[1];
      tetgenio::init(&facet.polygonlist[0]);
      facet.polygonlist[0].numberofvertices = 3;
      facet.polygonlist[0].vertexlist = new int[3];
      for (int k = 0; k < 3; ++k)
      {
        facet.polygonlist[0].vertexlist[k] = localOf(triangles[3 * t + k]);
      }
    }

    char switches[] = "pYQ";
    try
    {
      tetrahedralize(switches, &in, &out);
    }
    catch (int code)
    {
      report.TetGenCode = code;
      report.Error = "TetGen failed with code " + std::to_string(code) +
        (code == 3 ? " (self-intersecting surface)" : "");
      return report;
    }
    catch (const std::exception& e)
    {
      report.Error = std::string("TetGen threw: ") + e.what();
      return report;
    }

    if (out.numberoftetrahedra <= 0 || out.numberofcorners < 4 || out.numberofpoints < m)
    {
      report.Error = "TetGen returned no tetrahedra";
      return report;
    }
    localPoints.assign(
      out.pointlist, out.pointlist + 3 * static_cast<std::size_t>(out.numberofpoints));
    for (int t = 0; t < out.numberoftetrahedra; ++t)
    {
      for (int k = 0; k < 4; ++k)
      {
        localTets.push_back(out.tetrahedronlist[t * out.numberofcorners + k] - out.firstnumber);
      }
    }
  }

  // Input points must come back unchanged in place, or the id mapping would be wrong.
  for (int i = 0; i < m; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      if (localPoints[3 * i + k] != points[3 * unique[i] + k])
      {
        report.Error = "TetGen moved or renumbered an input point";
        return report;
      }
    }
  }

  const std::int64_t numberOfLocalPoints = static_cast<std::int64_t>(localPoints.size() / 3);
  for (std::size_t t = 0; t < localTets.size(); t += 4)
  {
    std::int64_t* v = &localTets[t];
    for (int k = 0; k < 4; ++k)
    {
      if (v[k] < 0 || v[k] >= numberOfLocalPoints)
      {
        report.Error = "TetGen returned an invalid point index";
        return report;
      }
    }
    const double* p[4] = { &localPoints[3 * v[0]], &localPoints[3 * v[1]], &localPoints[3 * v[2]],
      &localPoints[3 * v[3]] };
    if (Orient3D(p[0], p[1], p[2], p[3]) < 0)
    {
      std::swap(v[1], v[2]);
      ++report.InvertedFixed;
    }
  }

  std::vector<std::int64_t> localTriangles(triangles.size());
  std::transform(triangles.begin(), triangles.end(), localTriangles.begin(), localOf);
  TetMeshView view;
  view.Points = localPoints.data();
  view.NumberOfPoints = numberOfLocalPoints;
  view.Tets = localTets.data();
  view.NumberOfTets = static_cast<std::int64_t>(localTets.size() / 4);
  const TetMeshReport check =
    TetMeshVerifier::Verify(view, localTriangles.data(), numberOfTriangles);
  if (!check.IsClean())
  {
    report.Error = "TetGen output fails the check: " + check.Summary();
    return report;
  }

  const std::int64_t firstSteiner = static_cast<std::int64_t>(steiner.size());
  for (std::int64_t i = m; i < numberOfLocalPoints; ++i)
  {
    SteinerPoint sp;
    std::copy(&localPoints[3 * i], &localPoints[3 * i] + 3, sp.Position);
    sp.PointIds = unique;
    sp.Weights.assign(unique.size(), 1.0 / static_cast<double>(unique.size()));
    steiner.push_back(std::move(sp));
  }
  for (std::int64_t local : localTets)
  {
    tets.push_back(local < m ? unique[local] : -1 - (firstSteiner + (local - m)));
  }
  report.Ok = true;
  report.TetsAppended = static_cast<int>(localTets.size() / 4);
  report.SteinerPointsAdded = static_cast<int>(numberOfLocalPoints - m);
  return report;
}
}
