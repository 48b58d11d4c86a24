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
  // A multisampled framebuffer cannot be read: its depth is resolved first, by a blit into a
  // single-sample depth buffer of the same format (pyvista's windows are multisampled by default).
  GLint samples = 0;
  glGetIntegerv(GL_SAMPLES, &samples);
  bool ok = false;
  if (samples > 0)
  {
    ok = this->ResolveDepth(frame, drawBinding, raw);
  }
  else
  {
    glReadPixels(frame.Viewport[0], frame.Viewport[1], width, height, GL_DEPTH_COMPONENT, GL_FLOAT,
      raw.data());
    ok = glGetError() == GL_NO_ERROR;
  }
  frame.State->PopReadFramebufferBinding();
  if (!ok)
  {
    error = "Cannot read the depth buffer: opaque geometry is ignored.";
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

bool OpenGLVolumeCompositor::ResolveDepth(
  OpenGLVolumeFrame& frame, unsigned int source, std::vector<float>& raw)
{
  const int width = frame.Width, height = frame.Height;
  // The source's depth format, which a depth blit must match.
  GLint depthBits = 24, stencilBits = 0, componentType = GL_UNSIGNED_NORMALIZED;
  const GLenum attachment = source == 0 ? GL_DEPTH : GL_DEPTH_ATTACHMENT;
  glGetFramebufferAttachmentParameteriv(
    GL_READ_FRAMEBUFFER, attachment, GL_FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE, &depthBits);
  glGetFramebufferAttachmentParameteriv(
    GL_READ_FRAMEBUFFER, attachment, GL_FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE, &componentType);
  glGetFramebufferAttachmentParameteriv(GL_READ_FRAMEBUFFER,
    source == 0 ? GL_STENCIL : GL_STENCIL_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE,
    &stencilBits);
  for (int guard = 0; guard < 16 && glGetError() != GL_NO_ERROR; ++guard)
  {
  }
  GLenum format = GL_DEPTH_COMPONENT24;
  if (componentType == GL_FLOAT)
  {
    format = stencilBits > 0 ? GL_DEPTH32F_STENCIL8 : GL_DEPTH_COMPONENT32F;
  }
  else if (depthBits == 16)
  {
    format = GL_DEPTH_COMPONENT16;
  }
  else if (depthBits == 32)
  {
    format = GL_DEPTH_COMPONENT32;
  }
  else if (stencilBits > 0)
  {
    format = GL_DEPTH24_STENCIL8;
  }
  const bool stencil = format == GL_DEPTH24_STENCIL8 || format == GL_DEPTH32F_STENCIL8;
  if (!this->ResolveFramebuffer || this->ResolveWidth != width || this->ResolveHeight != height ||
    this->ResolveFormat != format)
  {
    this->ReleaseResolve();
    glGenFramebuffers(1, &this->ResolveFramebuffer);
    glGenRenderbuffers(1, &this->ResolveRenderbuffer);
    glBindRenderbuffer(GL_RENDERBUFFER, this->ResolveRenderbuffer);
    glRenderbufferStorage(GL_RENDERBUFFER, format, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, 0);
    this->ResolveWidth = width;
    this->ResolveHeight = height;
    this->ResolveFormat = format;
  }
  frame.State->PushDrawFramebufferBinding();
  frame.State->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, this->ResolveFramebuffer);
  glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER,
    stencil ? GL_DEPTH_STENCIL_ATTACHMENT : GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
    this->ResolveRenderbuffer);
  const int x = frame.Viewport[0], y = frame.Viewport[1];
  glBlitFramebuffer(
    x, y, x + width, y + height, 0, 0, width, height, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  bool ok = glGetError() == GL_NO_ERROR;
  frame.State->PopDrawFramebufferBinding();
  if (ok)
  {
    frame.State->vtkglBindFramebuffer(GL_READ_FRAMEBUFFER, this->ResolveFramebuffer);
    glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, raw.data());
    ok = glGetError() == GL_NO_ERROR;
  }
  return ok;
}

void OpenGLVolumeCompositor::ReleaseResolve()
{
  if (this->ResolveFramebuffer)
  {
    glDeleteFramebuffers(1, &this->ResolveFramebuffer);
    glDeleteRenderbuffers(1, &this->ResolveRenderbuffer);
  }
  this->ResolveFramebuffer = this->ResolveRenderbuffer = 0;
  this->ResolveWidth = this->ResolveHeight = 0;
  this->ResolveFormat = 0;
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
  // The context is current while VTK releases a window's resources.
  if (window)
  {
    this->ReleaseResolve();
  }
}
}
