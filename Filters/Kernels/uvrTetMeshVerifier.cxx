#include "uvrTetMeshVerifier.h"

#include "uvrExactPredicates.h"

#include <algorithm>
#include <sstream>
#include <vector>

namespace uvr
{
namespace
{
struct FaceKey
{
  std::int64_t A, B, C;
  // Parity of the permutation that sorted the outward winding: two tets on opposite sides of a
  // face see it with opposite windings, hence opposite parities.
  int Parity;
};

bool KeyLess(const FaceKey& x, const FaceKey& y)
{
  if (x.A != y.A)
  {
    return x.A < y.A;
  }
  if (x.B != y.B)
  {
    return x.B < y.B;
  }
  return x.C < y.C;
}

bool KeyEqual(const FaceKey& x, const FaceKey& y)
{
  return x.A == y.A && x.B == y.B && x.C == y.C;
}

FaceKey MakeKey(std::int64_t a, std::int64_t b, std::int64_t c)
{
  int parity = 0;
  if (a > b)
  {
    std::swap(a, b);
    parity ^= 1;
  }
  if (b > c)
  {
    std::swap(b, c);
    parity ^= 1;
  }
  if (a > b)
  {
    std::swap(a, b);
    parity ^= 1;
  }
  return { a, b, c, parity };
}
}

bool TetMeshReport::IsClean() const
{
  return InvalidTets == 0 && NonManifoldTriangles == 0 && SameSideTriangles == 0 && Cracks == 0 &&
    UncoveredBoundary == 0 && InvertedTets == 0 && ZeroVolumeTets == 0;
}

std::string TetMeshReport::Summary() const
{
  std::ostringstream os;
  os << NumberOfTets << " tets, volume " << TotalVolume;
  const auto item = [&](const char* name, std::int64_t value)
  {
    if (value != 0)
    {
      os << ", " << name << " " << value;
    }
  };
  item("invalid", InvalidTets);
  item("non-manifold triangles", NonManifoldTriangles);
  item("same-side triangles", SameSideTriangles);
  item("cracks", Cracks);
  item("uncovered boundary", UncoveredBoundary);
  item("inverted", InvertedTets);
  item("zero-volume", ZeroVolumeTets);
  os << (IsClean() ? " (clean)" : " (NOT clean)");
  return os.str();
}

TetMeshReport TetMeshVerifier::Verify(const TetMeshView& mesh,
  const std::int64_t* boundaryTriangles, std::int64_t numberOfBoundaryTriangles)
{
  TetMeshReport report;
  report.NumberOfTets = mesh.NumberOfTets;
  std::vector<FaceKey> faces;
  faces.reserve(static_cast<std::size_t>(4 * std::max<std::int64_t>(mesh.NumberOfTets, 0)));

  for (std::int64_t t = 0; t < mesh.NumberOfTets; ++t)
  {
    const std::int64_t* v = mesh.Tets + 4 * t;
    bool valid = true;
    for (int i = 0; i < 4 && valid; ++i)
    {
      valid = v[i] >= 0 && v[i] < mesh.NumberOfPoints;
      for (int j = 0; j < i && valid; ++j)
      {
        valid = v[i] != v[j];
      }
    }
    if (!valid)
    {
      ++report.InvalidTets;
      continue;
    }
    const double* p[4] = { mesh.Points + 3 * v[0], mesh.Points + 3 * v[1], mesh.Points + 3 * v[2],
      mesh.Points + 3 * v[3] };
    const int s = Orient3D(p[0], p[1], p[2], p[3]);
    report.InvertedTets += s < 0;
    report.ZeroVolumeTets += s == 0;
    const double volume = SignedTetVolume(p[0], p[1], p[2], p[3]);
    report.TotalVolume += volume;
    report.AbsoluteVolume += volume < 0 ? -volume : volume;
    for (const auto& f : kTetFaceVertices)
    {
      FaceKey key = MakeKey(v[f[0]], v[f[1]], v[f[2]]);
      // An inverted tet's listed winding points inward; flip it so the side test stays geometric.
      key.Parity ^= s < 0 ? 1 : 0;
      faces.push_back(key);
    }
  }

  std::sort(faces.begin(), faces.end(), KeyLess);

  std::vector<FaceKey> once;
  for (std::size_t i = 0; i < faces.size();)
  {
    std::size_t j = i + 1;
    while (j < faces.size() && KeyEqual(faces[i], faces[j]))
    {
      ++j;
    }
    const std::size_t count = j - i;
    ++report.DistinctTriangles;
    if (count == 1)
    {
      ++report.BoundaryTriangles;
      once.push_back(faces[i]);
    }
    else if (count == 2)
    {
      ++report.InteriorTriangles;
      report.SameSideTriangles += faces[i].Parity == faces[i + 1].Parity;
    }
    else
    {
      ++report.NonManifoldTriangles;
    }
    i = j;
  }

  if (boundaryTriangles)
  {
    report.BoundaryGiven = true;
    std::vector<FaceKey> given;
    given.reserve(static_cast<std::size_t>(std::max<std::int64_t>(numberOfBoundaryTriangles, 0)));
    for (std::int64_t t = 0; t < numberOfBoundaryTriangles; ++t)
    {
      const std::int64_t* v = boundaryTriangles + 3 * t;
      given.push_back(MakeKey(v[0], v[1], v[2]));
    }
    std::sort(given.begin(), given.end(), KeyLess);

    // Merge walk of two sorted lists; a duplicated given triangle can match only once.
    std::size_t i = 0, j = 0;
    while (i < once.size() || j < given.size())
    {
      if (j == given.size() || (i < once.size() && KeyLess(once[i], given[j])))
      {
        ++report.Cracks;
        ++i;
      }
      else if (i == once.size() || KeyLess(given[j], once[i]))
      {
        ++report.UncoveredBoundary;
        ++j;
      }
      else
      {
        ++i;
        ++j;
      }
    }
    report.BoundaryMismatch = report.Cracks + report.UncoveredBoundary;
  }
  return report;
}
}
