// uvrVisibilityOrderCheck: an independent, brute-force check of a back-to-front cell order
// along rays. For every ray, every tet is tested (bounding-box reject, then the exact
// interval of the ray inside the tet from its four face planes); the hits are sorted by the
// distance of their segment's midpoint along the ray, and each pair of consecutive hits in
// which the farther cell does not come earlier in the order is one violation. (Consecutive
// pairs all right means every pair along the ray is right.) Nothing here uses the face
// adjacency, the sort or the cell walk. Hits shorter than MinimumLength (rays that graze an
// edge or a vertex) are ignored: any order is right for them.
#ifndef uvrVisibilityOrderCheck_h
#define uvrVisibilityOrderCheck_h

#include "uvrSampleView.h"
#include "uvrTetMesh.h"

#include <cstdint>
#include <vector>

namespace uvr
{
struct RayOrderCheckResult
{
  std::int64_t Rays = 0;
  std::int64_t Hits = 0;       ///< ray-tet segments longer than the minimum
  std::int64_t Pairs = 0;      ///< consecutive hit pairs checked
  std::int64_t Violations = 0; ///< pairs the order has the wrong way round (or cells missing)
};

/// The interval [tIn, tOut] of `ray` inside tet `t` (clipped to t >= ray.TMin); false when
/// the ray misses it or the tet is flat or has an id out of range.
bool RayTetInterval(
  const TetMeshView& mesh, std::int64_t t, const Ray& ray, double& tIn, double& tOut);

/// Checks `orderBackToFront` (cell ids) along each ray. minimumLength <= 0 picks
/// 1e-9 times the diagonal of the mesh's bounding box. Serial: tets outer, rays inner, so the
/// mesh is read once for all rays.
RayOrderCheckResult CheckRayOrder(const TetMeshView& mesh, const std::vector<Ray>& rays,
  const std::vector<std::int64_t>& orderBackToFront, double minimumLength = 0.0);

/// The rays through the centres of a columns x rows grid of pixels spread evenly over the
/// sample grid of `view` (pixel i of a row: floor((c + 0.5) * Width / columns)), so that they
/// are rays the image-space exact sort samples.
std::vector<Ray> SampleRays(const SampleView& view, int columns, int rows);
}

#endif
