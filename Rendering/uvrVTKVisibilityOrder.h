// uvrVTKVisibilityOrder: one frame's MPVO order over a uvr::VTKTetMesh, the face tests and the
// two ends of the sort spread over vtkSMPTools. Private to UVR's modules: vtkMPVOVisibilitySort and
// the mapper's OpenGL backend.
#ifndef uvrVTKVisibilityOrder_h
#define uvrVTKVisibilityOrder_h

#include "uvrRenderingModule.h"

#include "uvrMPVOSort.h"
#include "uvrSampleView.h"

#include "vtkType.h"

#include <cstdint>
#include <vector>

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
}

#endif
