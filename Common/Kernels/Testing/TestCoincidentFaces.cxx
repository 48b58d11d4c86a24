// Unit test of uvr::CountCoincidentFaces on face lists small enough to count by hand.
#include "uvrCoincidentFaces.h"
#include "uvrUnitTest.h"

#include <cstdint>
#include <vector>

namespace
{
std::int64_t Count(const std::vector<std::vector<std::int64_t>>& faces,
  const std::vector<std::int64_t>& map, bool collapseRepeats = false)
{
  std::vector<std::int64_t> ids, offsets(1, 0);
  for (const auto& face : faces)
  {
    ids.insert(ids.end(), face.begin(), face.end());
    offsets.push_back(static_cast<std::int64_t>(ids.size()));
  }
  return uvr::CountCoincidentFaces(ids.data(), offsets.data(),
    static_cast<std::int64_t>(faces.size()), map.data(), collapseRepeats);
}

std::vector<std::int64_t> Identity(int n)
{
  std::vector<std::int64_t> map(n);
  for (int i = 0; i < n; ++i)
  {
    map[i] = i;
  }
  return map;
}
}

int main()
{
  using uvrtest::Check;
  // A seam: triangle 3 4 5 lies on 0 1 2 (points 3, 4, 5 duplicate 0, 1, 2); both sides count.
  std::vector<std::int64_t> seam = Identity(9);
  seam[3] = 0;
  seam[4] = 1;
  seam[5] = 2;
  Check(Count({ { 0, 1, 2 }, { 5, 3, 4 } }, seam) == 2, "the two sides of a seam");
  Check(Count({ { 0, 1, 2 }, { 3, 4, 6 } }, seam) == 0, "faces sharing two of three points");
  // Three copies of one place (a seam of three blocks): all three.
  seam[6] = 0;
  seam[7] = 1;
  seam[8] = 2;
  Check(Count({ { 0, 1, 2 }, { 3, 4, 5 }, { 8, 7, 6 } }, seam) == 3, "three faces at one place");
  // The same ids twice (a non-manifold face used twice) do not lie on another face with other ids.
  Check(Count({ { 0, 1, 2 }, { 2, 1, 0 } }, Identity(3)) == 0, "one face listed twice");
  Check(Count({ { 0, 1, 2 }, { 2, 1, 0 }, { 3, 4, 5 } }, seam) == 3,
    "a face listed twice and its seam twin");
  // A quadrilateral collapsed to a triangle (ids 1 twice) on a triangle: only with collapseRepeats.
  std::vector<std::int64_t> collapsed = Identity(7);
  collapsed[4] = 0;
  collapsed[5] = 1;
  collapsed[6] = 2;
  Check(
    Count({ { 0, 1, 1, 2 }, { 4, 5, 6 } }, collapsed, true) == 2, "a collapsed quad on a triangle");
  Check(Count({ { 0, 1, 1, 2 }, { 4, 5, 6 } }, collapsed, false) == 0, "repeats kept: no match");
  // Quadrilaterals of two glued blocks.
  std::vector<std::int64_t> glued = Identity(8);
  for (int i = 4; i < 8; ++i)
  {
    glued[i] = i - 4;
  }
  Check(
    Count({ { 0, 1, 2, 3 }, { 7, 6, 5, 4 }, { 0, 1, 5, 4 } }, glued) == 2, "glued quadrilaterals");
  Check(Count({}, Identity(1)) == 0, "no faces");
  return uvrtest::Finish("TestCoincidentFaces");
}
