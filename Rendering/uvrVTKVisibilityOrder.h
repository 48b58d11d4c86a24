// uvrVTKVisibilityOrder: one frame's MPVO order over a uvr::VTKTetMesh, the face tests and the
// two ends of the sort spread over vtkSMPTools, and the camera's view of the mesh that the order
// is taken for. Private to UVR's modules: vtkMPVOVisibilitySort and the mapper's OpenGL backend.
#ifndef uvrVTKVisibilityOrder_h
#define uvrVTKVisibilityOrder_h

#include "uvrRenderingModule.h"

#include "uvrMPVOSort.h"
#include "uvrSampleView.h"

#include "vtkType.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkCamera;
class vtkMatrix4x4;

namespace uvr
{
class VTKTetMesh;

/// One frame's order, back to front, for every mode: the face tests and the per-tet states over
/// vtkSMPTools, for ImageSpaceExact also the boundary faces ray-tested at view's pixel grid by
/// bands of rows; then, without extra relations, the sort from both ends in rounds over vtkSMPTools
/// (two tasks a round), else the kernel's serial sort. Returns the number of faces seen edge-on;
/// throws what OrderCellStates throws.
UVRRENDERING_EXPORT vtkIdType SortBackToFront(
  const VTKTetMesh& mesh, MPVOSort& sort, const SampleView& view, std::vector<std::int64_t>& order);

/// The camera's view of a mesh placed by modelToWorld, in model coordinates: the eye (perspective)
/// or the direction of projection (parallel) in view.ViewPoint and view.Parallel, and model to NDC
/// for a width x height grid with the camera's projection at `aspect` in view.ModelToNDC. False,
/// with `error` set, for a singular matrix or one that sends the eye to infinity.
UVRRENDERING_EXPORT bool ComputeSampleView(vtkCamera* camera, vtkMatrix4x4* modelToWorld,
  double aspect, int width, int height, SampleView& view, std::string& error);
}

#endif
