// uvrVTKSampleView: a vtkCamera's view as the kernels take it (uvr::SampleView): the composite
// projection matrix VTK draws with, so off-axis frusta, window centres and view shears carry
// over. The one camera conversion of UVR's modules: the visibility sort, the OpenGL drawer and
// the cell walk. Private to UVR's modules.
#ifndef uvrVTKSampleView_h
#define uvrVTKSampleView_h

#include "uvrRenderingModule.h"

#include "uvrSampleView.h"

#include <string>

class vtkCamera;
class vtkMatrix4x4;

namespace uvr
{
/// The camera's view of a mesh placed by modelToWorld (nullptr: the identity), in model
/// coordinates: the eye (perspective) or the direction of projection (parallel) in
/// view.ViewPoint and view.Parallel, and model to NDC for a width x height grid with the
/// camera's projection at `aspect` (0: width / height) in view.ModelToNDC. False, with `error`
/// set, for a singular matrix or one that sends the eye to infinity.
UVRRENDERING_EXPORT bool ComputeSampleView(vtkCamera* camera, vtkMatrix4x4* modelToWorld,
  double aspect, int width, int height, SampleView& view, std::string& error);
}

#endif
