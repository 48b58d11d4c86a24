#include "uvrImageSpaceOrder.h"
#include "uvrVector3.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uvr
{
BoundaryFaceRaster::BoundaryFaceRaster() = default;
BoundaryFaceRaster::~BoundaryFaceRaster() = default;

void BoundaryFaceRaster::Prepare(
  const TetMeshView& mesh, const FaceAdjacency& adjacency, const SampleView& view)
{
  if (adjacency.GetNumberOfTets() != mesh.NumberOfTets)
    throw std::invalid_argument(
      "uvr::BoundaryFaceRaster: the face adjacency was built for another mesh");
  this->Rays = std::make_unique<PixelRays>(view); // throws before anything changes
  this->Faces.clear();
  const std::uint8_t* status = adjacency.TetStatuses().data();
  const int w = view.Width, h = view.Height;
  for (const std::int64_t tf : adjacency.BoundaryTetFaces())
  {
    const std::int64_t t = tf / 4;
    const int f = static_cast<int>(tf % 4);
    if (status[t] != FaceAdjacency::TetValid) // no volume, no ray segment to order
      continue;
    {
      Face face;
      const double* p[3];
      for (int i = 0; i < 3; ++i)
        p[i] = mesh.Points + 3 * mesh.Tets[4 * t + kTetFaceVertices[f][i]];
      PixelBox box;
      const Footprint footprint = this->Rays->FaceFootprint(p, 3, box);
      if (footprint == Footprint::Outside)
        continue;
      if (footprint == Footprint::Unbounded)
        box = { 0, w - 1, 0, h - 1 };
      const double* opposite = mesh.Points + 3 * mesh.Tets[4 * t + f];
      double toOpposite[3];
      for (int k = 0; k < 3; ++k)
      {
        face.P0[k] = p[0][k];
        face.E1[k] = p[1][k] - p[0][k];
        face.E2[k] = p[2][k] - p[0][k];
        toOpposite[k] = opposite[k] - p[0][k];
      }
      Cross(face.E1, face.E2, face.Outward);
      if (Dot(face.Outward, toOpposite) > 0.0)
        for (double& c : face.Outward)
          c = -c;
      face.Cell = static_cast<std::int32_t>(t);
      face.X0 = box.X0;
      face.X1 = box.X1;
      face.Y0 = box.Y0;
      face.Y1 = box.Y1;
      this->Faces.push_back(face);
    }
  }
}

void BoundaryFaceRaster::Rasterize(
  int rowBegin, int rowEnd, Scratch& scratch, std::vector<CellRelation>& out) const
{
  if (!this->Rays || rowEnd <= rowBegin)
    return;
  using Crossing = Scratch::Crossing;
  const int w = this->Rays->View().Width;
  std::vector<Crossing>& crossings = scratch.Crossings;
  crossings.clear();
  // The band's rays once, not once per face that covers a pixel.
  std::vector<Ray>& bandRays = scratch.Rays;
  bandRays.resize(static_cast<std::size_t>(rowEnd - rowBegin) * w);
  for (int y = rowBegin; y < rowEnd; ++y)
    for (int x = 0; x < w; ++x)
      this->Rays->At(x + 0.5, y + 0.5, bandRays[static_cast<std::size_t>(y - rowBegin) * w + x]);
  for (const Face& face : this->Faces)
  {
    if (face.Y1 < rowBegin || face.Y0 >= rowEnd)
      continue;
    const int y0 = std::max(face.Y0, rowBegin), y1 = std::min(face.Y1, rowEnd - 1);
    for (int y = y0; y <= y1; ++y)
      for (int x = face.X0; x <= face.X1; ++x)
      {
        const Ray& ray = bandRays[static_cast<std::size_t>(y - rowBegin) * w + x];
        // Moller-Trumbore, edges inclusive: a ray through a shared edge meets both faces.
        double pv[3], tv[3], qv[3];
        Cross(ray.Direction, face.E2, pv);
        const double det = Dot(face.E1, pv);
        if (det == 0.0 || !std::isfinite(det))
          continue; // the ray lies in the face's plane: no crossing
        const double inv = 1.0 / det;
        for (int k = 0; k < 3; ++k)
          tv[k] = ray.Origin[k] - face.P0[k];
        const double u = Dot(tv, pv) * inv;
        if (u < 0.0 || u > 1.0)
          continue;
        Cross(tv, face.E1, qv);
        const double v = Dot(ray.Direction, qv) * inv;
        if (v < 0.0 || u + v > 1.0)
          continue;
        const double t = Dot(face.E2, qv) * inv;
        if (t < ray.TMin)
          continue;
        crossings.push_back(
          { t, (y - rowBegin) * w + x, face.Cell, Dot(face.Outward, ray.Direction) > 0.0 });
      }
  }
  // Counting sort by pixel, then each pixel's few crossings by distance.
  const int pixels = (rowEnd - rowBegin) * w;
  std::vector<std::int32_t>& counts = scratch.Counts;
  counts.assign(pixels + 1, 0);
  for (const Crossing& c : crossings)
    ++counts[c.Pixel + 1];
  for (int i = 0; i < pixels; ++i)
    counts[i + 1] += counts[i];
  std::vector<Crossing>& sorted = scratch.Sorted;
  sorted.resize(crossings.size());
  {
    // counts[i] is the fill position of pixel i; afterwards counts[i] is where pixel i ends.
    for (const Crossing& c : crossings)
      sorted[counts[c.Pixel]++] = c;
  }
  std::int32_t begin = 0;
  for (int i = 0; i < pixels; ++i)
  {
    const std::int32_t end = counts[i];
    if (end - begin >= 2) // an exit and a later entry at least
    {
      // At equal distance exits first: a cell touching another across a face (glued by
      // coordinates only) is entered where the first is left, and is behind it.
      std::sort(sorted.begin() + begin, sorted.begin() + end,
        [](const Crossing& a, const Crossing& b)
        { return a.T != b.T ? a.T < b.T : (a.Exit != b.Exit ? a.Exit : a.Cell < b.Cell); });
      // Every exit since the last entry is related to the next entry.
      std::int32_t pendingBegin = begin, pendingEnd = begin;
      for (std::int32_t k = begin; k < end; ++k)
      {
        const Crossing& c = sorted[k];
        if (c.Exit)
          pendingEnd = k + 1;
        else
        {
          for (std::int32_t e = pendingBegin; e < pendingEnd; ++e)
            if (sorted[e].Cell != c.Cell)
              out.push_back({ c.Cell, sorted[e].Cell });
          pendingBegin = pendingEnd = k + 1;
        }
      }
    }
    begin = end;
  }
}

void BoundaryFaceRaster::SortUnique(std::vector<CellRelation>& relations)
{
  std::sort(relations.begin(), relations.end());
  relations.erase(std::unique(relations.begin(), relations.end()), relations.end());
}

void BoundaryFaceRaster::ComputeRelations(const TetMeshView& mesh, const FaceAdjacency& adjacency,
  const SampleView& view, std::vector<CellRelation>& relations)
{
  this->Prepare(mesh, adjacency, view);
  relations.clear();
  Scratch scratch;
  // Bands of rows keep the per-pixel counts small.
  const int band = 32;
  for (int y = 0; y < view.Height; y += band)
    this->Rasterize(y, std::min(view.Height, y + band), scratch, relations);
  SortUnique(relations);
}
}
