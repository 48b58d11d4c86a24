#include "uvrOpenGLVolumeCompositor.h"

#include "uvrOpenGLVolumeFrame.h"

#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderUtilities.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <limits>

namespace uvr
{
OpenGLVolumeCompositor::OpenGLVolumeCompositor() = default;
OpenGLVolumeCompositor::~OpenGLVolumeCompositor() = default;

bool OpenGLVolumeCompositor::ReadOpaqueDepth(OpenGLVolumeFrame& frame, std::string& error)
{
  frame.OpaqueDepth.clear();
  const int width = frame.Width, height = frame.Height;
  const std::size_t pixels = static_cast<std::size_t>(width) * height;
  std::vector<float> raw(pixels, 1.0f);
  unsigned int drawBinding = 0, drawBuffer = 0;
  frame.State->GetCurrentDrawFramebufferState(drawBinding, drawBuffer);
  for (int guard = 0; guard < 16 && glGetError() != GL_NO_ERROR; ++guard)
  {
  }
  frame.State->PushReadFramebufferBinding();
  frame.State->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, drawBinding);
  glReadPixels(
    frame.Viewport[0], frame.Viewport[1], width, height, GL_DEPTH_COMPONENT, GL_FLOAT, raw.data());
  const bool ok = glGetError() == GL_NO_ERROR;
  frame.State->PopReadFramebufferBinding();
  if (!ok)
  {
    error =
      "Cannot read the depth buffer (a multisampled framebuffer?): opaque geometry is ignored.";
    return false;
  }
  // Window depth to view depth through the projection's rows 2 and 3 (depth range [0, 1]).
  const double* P = frame.Projection->GetData();
  std::vector<float> depth(pixels);
  bool any = false;
  for (std::size_t p = 0; p < pixels; ++p)
  {
    const double z = raw[p];
    if (!(z < 1.0))
    {
      depth[p] = std::numeric_limits<float>::infinity();
      continue;
    }
    const double ndc = 2.0 * z - 1.0;
    const double zEye = (ndc * P[15] - P[11]) / (P[10] - ndc * P[14]);
    depth[p] = static_cast<float>(-zEye);
    any = true;
  }
  if (any)
  {
    frame.OpaqueDepth.swap(depth);
  }
  return true;
}

vtkTextureObject* OpenGLVolumeCompositor::UploadImage(
  const OpenGLVolumeFrame& frame, const float* rgba, int width, int height)
{
  if (!this->CPUTexture)
  {
    this->CPUTexture = vtkSmartPointer<vtkTextureObject>::New();
    this->CPUTexture->SetContext(frame.Window);
  }
  this->CPUTexture->SetInternalFormat(GL_RGBA32F);
  this->CPUTexture->SetFormat(GL_RGBA);
  this->CPUTexture->SetDataType(GL_FLOAT);
  if (!this->CPUTexture->Create2DFromRaw(width, height, 4, VTK_FLOAT, const_cast<float*>(rgba)))
  {
    return nullptr;
  }
  this->CPUTexture->SetWrapS(vtkTextureObject::ClampToEdge);
  this->CPUTexture->SetWrapT(vtkTextureObject::ClampToEdge);
  return this->CPUTexture;
}

bool OpenGLVolumeCompositor::Composite(
  const OpenGLVolumeFrame& frame, vtkTextureObject* image, std::string& error)
{
  vtkOpenGLRenderWindow* window = frame.Window;
  if (!this->Quad)
  {
    std::string fs = vtkOpenGLRenderUtilities::GetFullScreenQuadFragmentShaderTemplate();
    vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Decl", "uniform sampler2D volumeImage;\n");
    vtkShaderProgram::Substitute(
      fs, "//VTK::FSQ::Impl", "  gl_FragData[0] = texture(volumeImage, texCoord);\n");
    this->Quad = std::make_unique<vtkOpenGLQuadHelper>(window, nullptr, fs.c_str(), "");
  }
  else
  {
    window->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
  }
  if (!this->Quad->Program || !this->Quad->Program->GetCompiled())
  {
    error = "Cannot compile the compositing shader.";
    return false;
  }
  // A coarser image (fewer rays while the camera moves) is reconstructed bilinearly; the texel
  // centres lie at its rays' pixel centres.
  const bool coarser = image->GetWidth() != static_cast<unsigned int>(frame.Width) ||
    image->GetHeight() != static_cast<unsigned int>(frame.Height);
  const int filter = coarser ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
  image->SetMinificationFilter(filter);
  image->SetMagnificationFilter(filter);
  image->Activate();
  this->Quad->Program->SetUniformi("volumeImage", image->GetTextureUnit());
  frame.State->vtkglDisable(GL_DEPTH_TEST);
  frame.State->vtkglDepthMask(GL_FALSE);
  frame.State->vtkglEnable(GL_BLEND);
  frame.State->vtkglBlendFuncSeparate(
    GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  this->Quad->Render();
  image->Deactivate();
  return true;
}

void OpenGLVolumeCompositor::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->CPUTexture)
  {
    this->CPUTexture->ReleaseGraphicsResources(window);
  }
  this->CPUTexture = nullptr;
  this->Quad.reset();
}
}
