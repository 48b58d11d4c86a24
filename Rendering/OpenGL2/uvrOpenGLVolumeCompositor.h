// uvrOpenGLVolumeCompositor: the mapper's exchange with the renderer's framebuffer, the same for
// both backends: the opaque props' depth read back as view depths, and a premultiplied float
// RGBA image of the volume composited "over" it. Private to UVR::RenderingOpenGL2.
#ifndef uvrOpenGLVolumeCompositor_h
#define uvrOpenGLVolumeCompositor_h

#include "vtkSmartPointer.h"

#include <memory>
#include <string>
#include <vector>

class vtkOpenGLQuadHelper;
class vtkTextureObject;
class vtkWindow;

namespace uvr
{
struct OpenGLVolumeFrame;

class OpenGLVolumeCompositor
{
public:
  OpenGLVolumeCompositor();
  ~OpenGLVolumeCompositor();

  /// Fills frame.OpaqueDepth from the framebuffer the volume is drawn onto (the opaque props are
  /// drawn before the volumetric pass); leaves it empty when no pixel holds a surface. False, with
  /// `error` set, when the depth buffer cannot be read (a multisampled framebuffer).
  bool ReadOpaqueDepth(OpenGLVolumeFrame& frame, std::string& error);

  /// Uploads a CPU image (4 floats a pixel, width x height, premultiplied) as the texture to
  /// composite; nullptr on failure. An image coarser than the viewport is filtered bilinearly.
  vtkTextureObject* UploadImage(
    const OpenGLVolumeFrame& frame, const float* rgba, int width, int height);

  /// Premultiplied "over" of `image` onto the renderer's framebuffer, no depth test (opaque
  /// geometry has already stopped the rays). False, with `error` set, when the shader fails.
  bool Composite(const OpenGLVolumeFrame& frame, vtkTextureObject* image, std::string& error);

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  OpenGLVolumeCompositor(const OpenGLVolumeCompositor&) = delete;
  void operator=(const OpenGLVolumeCompositor&) = delete;

  /// Blits the multisampled depth of framebuffer `source` (bound for reading) into a single-sample
  /// one and reads it into raw; false when the blit or the read fails.
  bool ResolveDepth(OpenGLVolumeFrame& frame, unsigned int source, std::vector<float>& raw);
  void ReleaseResolve();

  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
  vtkSmartPointer<vtkTextureObject> CPUTexture;
  unsigned int ResolveFramebuffer = 0; ///< single-sample depth, for multisampled windows
  unsigned int ResolveRenderbuffer = 0;
  int ResolveWidth = 0;
  int ResolveHeight = 0;
  unsigned int ResolveFormat = 0;
};
}

#endif
