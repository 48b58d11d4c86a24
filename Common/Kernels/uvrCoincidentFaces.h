// uvrCoincidentFaces: the one count of faces that lie on another face without sharing its point
// ids, the two sides of an unmerged seam (duplicated points, blocks glued without merging). Used by
// uvr::FaceAdjacency (the tets' boundary faces), vtkCrackFreeTetrahedralize (the input's boundary
// polygons) and vtkTetMeshVerifier (the boundary triangles of a split), each with its own map of
// coincident points.
#ifndef uvrCoincidentFaces_h
#define uvrCoincidentFaces_h

#include <algorithm>
#include <cstdint>
#include <vector>

namespace uvr
{
/// Face f is the point ids ids[offsets[f] .. offsets[f + 1]). pointMap sends a point to the one
/// that stands for all points at its place (itself when it coincides with no other). Returns how
/// many faces have the same mapped points as another face that has other ids of its own: every
/// face of a group of mapped-equal faces counts once the group holds two different sets of own
/// ids. With collapseRepeats a point that a face (mapped) holds twice counts once, as in a
/// polygon of a collapsed cell.
inline std::int64_t CountCoincidentFaces(const std::int64_t* ids, const std::int64_t* offsets,
  std::int64_t numberOfFaces, const std::int64_t* pointMap, bool collapseRepeats)
{
  // Per face its mapped points and its own points, each sorted, in two flat arrays.
  std::vector<std::int64_t> mapped, own;
  std::vector<std::int64_t> mappedStart(1, 0), ownStart(1, 0);
  mapped.reserve(static_cast<std::size_t>(offsets[numberOfFaces]));
  own.reserve(static_cast<std::size_t>(offsets[numberOfFaces]));
  for (std::int64_t f = 0; f < numberOfFaces; ++f)
  {
    const auto begin = static_cast<std::ptrdiff_t>(mapped.size());
    const auto ownBegin = static_cast<std::ptrdiff_t>(own.size());
    for (std::int64_t k = offsets[f]; k < offsets[f + 1]; ++k)
    {
      mapped.push_back(pointMap[ids[k]]);
      own.push_back(ids[k]);
    }
    std::sort(mapped.begin() + begin, mapped.end());
    std::sort(own.begin() + ownBegin, own.end());
    if (collapseRepeats)
    {
      mapped.erase(std::unique(mapped.begin() + begin, mapped.end()), mapped.end());
    }
    mappedStart.push_back(static_cast<std::int64_t>(mapped.size()));
    ownStart.push_back(static_cast<std::int64_t>(own.size()));
  }
  auto range = [&](const std::vector<std::int64_t>& values, std::int64_t f)
  {
    const std::vector<std::int64_t>& start = &values == &mapped ? mappedStart : ownStart;
    return std::make_pair(values.begin() + start[f], values.begin() + start[f + 1]);
  };
  auto less = [&](const std::vector<std::int64_t>& values, std::int64_t a, std::int64_t b)
  {
    const auto x = range(values, a), y = range(values, b);
    return std::lexicographical_compare(x.first, x.second, y.first, y.second);
  };
  auto equal = [&](const std::vector<std::int64_t>& values, std::int64_t a, std::int64_t b)
  {
    const auto x = range(values, a), y = range(values, b);
    return std::equal(x.first, x.second, y.first, y.second);
  };
  std::vector<std::int64_t> order(static_cast<std::size_t>(numberOfFaces));
  for (std::int64_t f = 0; f < numberOfFaces; ++f)
  {
    order[f] = f;
  }
  std::sort(order.begin(), order.end(),
    [&](std::int64_t a, std::int64_t b)
    {
      if (!equal(mapped, a, b))
      {
        return less(mapped, a, b);
      }
      return less(own, a, b);
    });
  std::int64_t coincident = 0;
  for (std::size_t run = 0; run < order.size();)
  {
    std::size_t runEnd = run + 1;
    bool otherIds = false;
    while (runEnd < order.size() && equal(mapped, order[run], order[runEnd]))
    {
      otherIds = otherIds || !equal(own, order[run], order[runEnd]);
      ++runEnd;
    }
    if (otherIds)
    {
      coincident += static_cast<std::int64_t>(runEnd - run);
    }
    run = runEnd;
  }
  return coincident;
}
}

#endif
