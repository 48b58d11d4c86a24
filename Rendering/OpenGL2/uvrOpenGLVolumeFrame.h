// uvrOpenGLVolumeFrame: what one Render() of vtkMPVOProjectedTetrahedraMapper knows of the
// renderer, shared by its backends and its compositor. Private to UVR::RenderingOpenGL2.
#ifndef uvrOpenGLVolumeFrame_h
#define uvrOpenGLVolumeFrame_h

#include "uvrTransferFunction.h"

#include "vtkMatrix4x4.h"
#include "vtkNew.h"

#include <vector>

class vtkCamera;
class vtkOpenGLRenderWindow;
class vtkOpenGLState;
class vtkTextureObject;

namespace uvr
{
struct OpenGLVolumeFrame
{
  vtkOpenGLRenderWindow* Window = nullptr;
  vtkOpenGLState* State = nullptr;
  vtkCamera* Camera = nullptr;
  int Width = 0;
  int Height = 0;
  int Viewport[4] = { 0, 0, 0, 0 }; ///< the renderer's GL viewport
  TransferFunction TF;
  vtkNew<vtkMatrix4x4> ModelToWorld;
  double Aspect = 1.0;                ///< the tile's, as vtkOpenGLCamera computes it
  vtkMatrix4x4* Projection = nullptr; ///< the camera's, for that aspect
  /// View depth of the opaque surface per viewport pixel (+inf where none); empty when the
  /// frame has no opaque geometry.
  std::vector<float> OpaqueDepth;
};
}

#endif
