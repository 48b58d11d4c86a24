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
namespace detail
{
/// One sorted set of point ids a face, in one flat array.
struct FaceKeys
{
  std::vector<std::int64_t> Values;
  std::vector<std::int64_t> Start{ 0 };
  std::vector<std::int64_t>::const_iterator Begin(std::int64_t f) const
  {
    return this->Values.begin() + this->Start[f];
  }
  std::vector<std::int64_t>::const_iterator End(std::int64_t f) const
  {
    return this->Values.begin() + this->Start[f + 1];
  }
  bool Less(std::int64_t a, std::int64_t b) const
  {
    return std::lexicographical_compare(this->Begin(a), this->End(a), this->Begin(b), this->End(b));
  }
  bool Equal(std::int64_t a, std::int64_t b) const
  {
    return std::equal(this->Begin(a), this->End(a), this->Begin(b), this->End(b));
  }
  /// Appends a face's ids, sorted, once each with unique.
  template <typename Ids>
  void Add(Ids first, Ids last, bool unique)
  {
    const auto begin = static_cast<std::ptrdiff_t>(this->Values.size());
    this->Values.insert(this->Values.end(), first, last);
    std::sort(this->Values.begin() + begin, this->Values.end());
    if (unique)
    {
      this->Values.erase(
        std::unique(this->Values.begin() + begin, this->Values.end()), this->Values.end());
    }
    this->Start.push_back(static_cast<std::int64_t>(this->Values.size()));
  }
};
}

inline std::int64_t CountCoincidentFaces(const std::int64_t* ids, const std::int64_t* offsets,
  std::int64_t numberOfFaces, const std::int64_t* pointMap, bool collapseRepeats)
{
  // Per face its mapped points and its own points, each sorted.
  detail::FaceKeys mapped, own;
  std::vector<std::int64_t> face;
  for (std::int64_t f = 0; f < numberOfFaces; ++f)
  {
    face.clear();
    for (std::int64_t k = offsets[f]; k < offsets[f + 1]; ++k)
    {
      face.push_back(pointMap[ids[k]]);
    }
    mapped.Add(face.begin(), face.end(), collapseRepeats);
    own.Add(ids + offsets[f], ids + offsets[f + 1], false);
  }
  std::vector<std::int64_t> order(static_cast<std::size_t>(numberOfFaces));
  for (std::int64_t f = 0; f < numberOfFaces; ++f)
  {
    order[f] = f;
  }
  std::sort(order.begin(), order.end(),
    [&](std::int64_t a, std::int64_t b)
    { return mapped.Equal(a, b) ? own.Less(a, b) : mapped.Less(a, b); });
  std::int64_t coincident = 0;
  for (std::size_t run = 0; run < order.size();)
  {
    std::size_t runEnd = run + 1;
    bool otherIds = false;
    while (runEnd < order.size() && mapped.Equal(order[run], order[runEnd]))
    {
      otherIds = otherIds || !own.Equal(order[run], order[runEnd]);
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
