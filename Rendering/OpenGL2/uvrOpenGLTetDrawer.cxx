#include "uvrOpenGLTetDrawer.h"

#include "uvrOpenGLVolumeFrame.h"
#include "uvrRayIntegration.h"
#include "uvrSampleView.h"
#include "uvrTetFS.h"
#include "uvrTetGS.h"
#include "uvrTetVS.h"
#include "uvrTransferFunction.h"
#include "uvrVTKSampleView.h"
#include "uvrVTKVisibilityOrder.h"
#include "uvrVTKVolumeInput.h"

#include "vtkCamera.h"
#include "vtkMatrix4x4.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkSMPTools.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkTimerLog.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace uvr
{
namespace
{
constexpr int kPsiTableSize = 512;
constexpr int kMaxUniformNodes = 64;

// The OpenGL backend keeps the mesh on the GPU (buffer textures: points relative to the mesh's
// centre with the point scalar in w, 4 point ids per tet, per-tet scalars) and uploads only the
// visibility order each frame. One GL_POINTS vertex per tet; the geometry shader fetches the tet,
// drops it if its screen bounding box holds no pixel centre, and emits the faces that may face
// away from the eye (one triangle, a 4-vertex strip for two, or the 6-vertex strip of all four),
// wound so that the tet's back faces are the GL front faces: face culling keeps exactly those.
// Per fragment, the view ray is intersected with the tet's 4 planes (exact entry and exit,
// starting at the near plane).
//
// Two projection methods share this program (UVR_SHIRLEY_TUCHMAN selects the second).
// BACK_FACES: no class decision has to be made (the rasterizer's own front/back decision, made
// on its snapped coordinates, keeps the pixels of each tet's projection covered exactly once); a
// tet cut by the near plane is clipped there by the rasterizer and its segments start at the
// near plane; a tet is 2 triangles on average through setup; each fragment pays 4 plane tests.
// SHIRLEY_TUCHMAN: the classification runs here, decided exactly on positions snapped to the
// rasterizer's usual 1/256-pixel grid (so it cannot contradict itself or the neighbours'
// shared edges); 3 or 4 triangles a tet, and each fragment only divides its interpolated ends.
// It needs the whole tet beyond the near plane (the thick vertex's ends are interpolated in
// screen space), so tets that reach it are drawn as BACK_FACES.
//
// The order comes as a buffer texture indexed by gl_VertexID rather than as an integer vertex
// attribute: vtkOpenGLVertexArrayObject binds attributes with glVertexAttribPointer, which
// converts integers to float.
// The programs' sources are Shaders/uvrTetVS.glsl, uvrTetGS.glsl and uvrTetFS.glsl.

// The order's drawn tets as int32, in order: counts per block, then each block writes at its
// offset (two passes, so the blocks can run in parallel).
constexpr vtkIdType kFilterBlock = 65536;
struct FilterOrder
{
  const std::int64_t* Order;
  const unsigned char* Visible;
  vtkIdType Size;
  std::vector<vtkIdType>* Offsets; // per block: count (first pass), then exclusive prefix sum
  std::int32_t* Out;               // nullptr in the counting pass
  void operator()(vtkIdType beginBlock, vtkIdType endBlock)
  {
    for (vtkIdType b = beginBlock; b < endBlock; ++b)
    {
      const vtkIdType begin = b * kFilterBlock;
      const vtkIdType end = std::min(begin + kFilterBlock, this->Size);
      if (!this->Out)
      {
        vtkIdType n = 0;
        for (vtkIdType i = begin; i < end; ++i)
        {
          n += this->Visible[this->Order[i]];
        }
        (*this->Offsets)[b] = n;
        continue;
      }
      std::int32_t* out = this->Out + (*this->Offsets)[b];
      for (vtkIdType i = begin; i < end; ++i)
      {
        const std::int64_t t = this->Order[i];
        if (this->Visible[t])
        {
          *out++ = static_cast<std::int32_t>(t);
        }
      }
    }
  }
};

// Column-major float copy of a VTK (row-major) matrix, for glUniformMatrix4fv.
void ColumnMajor(vtkMatrix4x4* m, float out[16])
{
  for (int c = 0; c < 4; ++c)
  {
    for (int r = 0; r < 4; ++r)
    {
      out[4 * c + r] = static_cast<float>(m->GetElement(r, c));
    }
  }
}

void ConfigureTexture(vtkTextureObject* texture)
{
  texture->SetMinificationFilter(vtkTextureObject::Nearest);
  texture->SetMagnificationFilter(vtkTextureObject::Nearest);
  texture->SetWrapS(vtkTextureObject::ClampToEdge);
  texture->SetWrapT(vtkTextureObject::ClampToEdge);
}
}

OpenGLTetDrawer::OpenGLTetDrawer() = default;
OpenGLTetDrawer::~OpenGLTetDrawer() = default;

bool OpenGLTetDrawer::FitsTextureBuffers(const TetMeshView& mesh)
{
  if (this->MaxTextureBufferSize < 0)
  {
    GLint size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &size);
    this->MaxTextureBufferSize = size;
  }
  return mesh.NumberOfPoints <= this->MaxTextureBufferSize &&
    mesh.NumberOfTets <= this->MaxTextureBufferSize;
}

vtkIdType OpenGLTetDrawer::FilterDrawOrder(const std::vector<unsigned char>& visible)
{
  const vtkIdType n = static_cast<vtkIdType>(this->Order.size());
  const vtkIdType blocks = (n + kFilterBlock - 1) / kFilterBlock;
  this->BlockOffsets.assign(static_cast<std::size_t>(blocks) + 1, 0);
  FilterOrder filter{ this->Order.data(), visible.data(), n, &this->BlockOffsets, nullptr };
  vtkSMPTools::For(0, blocks, 1, filter);
  vtkIdType total = 0;
  for (vtkIdType b = 0; b < blocks; ++b)
  {
    const vtkIdType count = this->BlockOffsets[b];
    this->BlockOffsets[b] = total;
    total += count;
  }
  this->DrawOrder.resize(static_cast<std::size_t>(std::max<vtkIdType>(total, 1)));
  filter.Out = this->DrawOrder.data();
  vtkSMPTools::For(0, blocks, 1, filter);
  return total;
}

bool OpenGLTetDrawer::UploadMesh(
  vtkWindow* window, const VTKVolumeInput& input, std::string& error, vtkIdType& bytesUploaded)
{
  const TetMeshView mesh = input.GetMesh().View();
  const bool cellScalars = input.GetCellScalars();
  const std::vector<double>& scalars = input.GetScalars();
  const bool meshCurrent = this->GPUMeshVersion == input.GetMeshVersion();
  const bool scalarsCurrent = this->GPUScalarsVersion == input.GetScalarsVersion();
  if (!this->FitsTextureBuffers(mesh))
  {
    error = "The mesh (" + std::to_string(mesh.NumberOfPoints) + " points, " +
      std::to_string(mesh.NumberOfTets) + " tets) exceeds this OpenGL's texture buffer size (" +
      std::to_string(this->MaxTextureBufferSize) + "); use the CPU backend.";
    return false;
  }
  auto upload = [window, &bytesUploaded](vtkSmartPointer<vtkOpenGLBufferObject>& buffer,
                  vtkSmartPointer<vtkTextureObject>& texture, const void* data, std::size_t bytes,
                  unsigned int values, int components, int vtkType, unsigned int internalFormat)
  {
    if (!buffer)
    {
      buffer = vtkSmartPointer<vtkOpenGLBufferObject>::New();
      buffer->SetType(vtkOpenGLBufferObject::TextureBuffer);
    }
    if (!buffer->Upload(
          static_cast<const unsigned char*>(data), bytes, vtkOpenGLBufferObject::TextureBuffer))
    {
      return false;
    }
    bytesUploaded += static_cast<vtkIdType>(bytes);
    if (!texture)
    {
      texture = vtkSmartPointer<vtkTextureObject>::New();
      texture->SetContext(vtkOpenGLRenderWindow::SafeDownCast(window));
    }
    texture->SetInternalFormat(internalFormat);
    return texture->CreateTextureBuffer(values, components, vtkType, buffer);
  };
  if (!meshCurrent || !scalarsCurrent)
  {
    if (!meshCurrent)
    {
      // Floats relative to the bounding box's centre keep the precision of meshes far from the
      // origin.
      double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
      double hi[3] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MIN, VTK_DOUBLE_MIN };
      for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
      {
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = std::min(lo[a], mesh.Points[3 * p + a]);
          hi[a] = std::max(hi[a], mesh.Points[3 * p + a]);
        }
      }
      for (int a = 0; a < 3; ++a)
      {
        this->Centre[a] = mesh.NumberOfPoints > 0 ? 0.5 * (lo[a] + hi[a]) : 0.0;
      }
    }
    std::vector<float> texels(4 * static_cast<std::size_t>(mesh.NumberOfPoints));
    for (std::int64_t p = 0; p < mesh.NumberOfPoints; ++p)
    {
      for (int a = 0; a < 3; ++a)
      {
        texels[4 * p + a] = static_cast<float>(mesh.Points[3 * p + a] - this->Centre[a]);
      }
      texels[4 * p + 3] = cellScalars ? 0.0f : static_cast<float>(scalars[p]);
    }
    if (!upload(this->PointBuffer, this->PointTexture, texels.data(), texels.size() * sizeof(float),
          static_cast<unsigned int>(mesh.NumberOfPoints), 4, VTK_FLOAT, GL_RGBA32F))
    {
      error = "Cannot upload the points.";
      return false;
    }
  }
  if (!meshCurrent)
  {
    std::vector<std::int32_t> ids(4 * static_cast<std::size_t>(mesh.NumberOfTets));
    std::transform(mesh.Tets, mesh.Tets + ids.size(), ids.begin(),
      [](std::int64_t id) { return static_cast<std::int32_t>(id); });
    if (!upload(this->TetBuffer, this->TetTexture, ids.data(), ids.size() * sizeof(std::int32_t),
          static_cast<unsigned int>(mesh.NumberOfTets), 4, VTK_INT, GL_RGBA32I))
    {
      error = "Cannot upload the tetrahedra.";
      return false;
    }
  }
  if (!scalarsCurrent || !this->CellScalarTexture)
  {
    // A one-texel placeholder when the scalars are per point: the sampler must have a texture.
    std::vector<float> values(cellScalars ? scalars.size() : 1, 0.0f);
    if (cellScalars)
    {
      std::transform(scalars.begin(), scalars.end(), values.begin(),
        [](double v) { return static_cast<float>(v); });
    }
    if (!upload(this->CellScalarBuffer, this->CellScalarTexture, values.data(),
          values.size() * sizeof(float), static_cast<unsigned int>(values.size()), 1, VTK_FLOAT,
          GL_R32F))
    {
      error = "Cannot upload the cell scalars.";
      return false;
    }
  }
  this->GPUMeshVersion = input.GetMeshVersion();
  this->GPUScalarsVersion = input.GetScalarsVersion();
  return true;
}

bool OpenGLTetDrawer::BuildProgram(vtkWindow* window, bool withShirleyTuchman, bool tfInTexture)
{
  auto* renWin = vtkOpenGLRenderWindow::SafeDownCast(window);
  const std::string dec = "//VTK::System::Dec\n";
  const std::string method = withShirleyTuchman ? "#define UVR_SHIRLEY_TUCHMAN\n" : "";
  std::string fs = uvrTetFS;
  fs.replace(0, dec.size(),
    dec + method + "#define UVR_MAX_LIGHTS " + std::to_string(MaxLights) +
      "\n#define UVR_MAX_GRADIENT_NODES " + std::to_string(MaxGradientOpacityNodes) + "\n" +
      (tfInTexture ? std::string("#define UVR_TF_IN_TEXTURE\n")
                   : "#define UVR_TF_UNIFORM_NODES " + std::to_string(kMaxUniformNodes) + "\n"));
  // The classification's exact orientation tests need doubles (core since OpenGL 4.0).
  std::string gs = uvrTetGS;
  gs.replace(0, dec.size(),
    dec +
      (withShirleyTuchman ? "#extension GL_ARB_gpu_shader_fp64 : require\n" + method
                          : std::string()));
  this->Program = renWin->GetShaderCache()->ReadyShaderProgram(uvrTetVS, fs.c_str(), gs.c_str());
  this->ProgramUsesTexture = tfInTexture;
  this->ProgramShirleyTuchman = withShirleyTuchman;
  if (!this->VAO)
  {
    this->VAO = vtkSmartPointer<vtkOpenGLVertexArrayObject>::New();
  }
  this->VAO->ShaderProgramChanged();
  return this->Program && this->Program->GetCompiled();
}

vtkTextureObject* OpenGLTetDrawer::Draw(OpenGLVolumeFrame& frame, VTKVolumeInput& input,
  const Settings& settings, Stats& stats, std::string& error, std::string& warning)
{
  vtkOpenGLRenderWindow* renWin = frame.Window;
  const int width = frame.Width, height = frame.Height;
  const uvr::TransferFunction& tf = frame.TF;
  vtkNew<vtkTimerLog> timer;
  timer->StartTimer();

  // 1. Visibility order, with the eye (or the direction of projection) in model coordinates.
  vtkCamera* camera = frame.Camera;
  vtkMatrix4x4* modelToWorld = frame.ModelToWorld;
  // The sample grid of IMAGE_SPACE_EXACT is the frame's: the pixels drawn.
  SampleView view;
  if (!ComputeSampleView(
        camera, modelToWorld, frame.Aspect, frame.Width, frame.Height, view, error))
  {
    return nullptr;
  }
  const bool compositing = IsCompositing(settings.Blend.Mode);
  this->Accumulated = false;
  if (compositing)
  {
    this->Sort.SetMode(settings.SortMode);
    SortBackToFront(input.GetMesh(), this->Sort, view, this->Order);
    stats.CycleBreaks = this->Sort.GetNumberOfCycleBreaks();
  }
  else
  {
    // The order-independent modes need no order.
    this->Order.resize(static_cast<std::size_t>(input.GetMesh().View().NumberOfTets));
    std::iota(this->Order.begin(), this->Order.end(), std::int64_t(0));
  }
  timer->StopTimer();
  stats.SortTime = timer->GetElapsedTime();
  timer->StartTimer();

  // 2. The tets drawn, in order: transparent ones (and NaN scalars) filtered out. Opacity does not
  // select what the order-independent modes see: only NaN scalars are left out for them.
  TransferFunction opaque;
  opaque.AddNode(0.0, 0.0, 0.0, 0.0, 1.0);
  const vtkIdType drawn = this->FilterDrawOrder(input.GetVisibility(compositing ? tf : opaque));
  stats.TetsDrawn = drawn;
  if (drawn == 0)
  {
    return nullptr; // nothing to composite
  }

  // 3. GL resources: the mesh (when it changed), the float framebuffer (rebuilt on resize), the
  // Psi table, the transfer function.
  if (!this->UploadMesh(renWin, input, error, stats.UploadBytes))
  {
    return nullptr;
  }
  vtkOpenGLState* state = frame.State;
  if (!this->Framebuffer)
  {
    this->Framebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    this->Framebuffer->SetContext(renWin);
    this->FramebufferSize[0] = this->FramebufferSize[1] = 0;
  }
  if (this->FramebufferSize[0] != width || this->FramebufferSize[1] != height)
  {
    state->PushFramebufferBindings();
    if (this->FramebufferSize[0] == 0)
    {
      this->Framebuffer->PopulateFramebuffer(width, height, true, 1, VTK_FLOAT, false, 0, 0);
    }
    else
    {
      this->Framebuffer->Bind();
      this->Framebuffer->Resize(width, height);
    }
    const char* description = nullptr;
    const bool complete = this->Framebuffer->GetFrameBufferStatus(
                            vtkOpenGLFramebufferObject::GetDrawMode(), description) != 0;
    state->PopFramebufferBindings();
    if (!complete)
    {
      error = std::string("Cannot create a floating-point framebuffer: ") +
        (description ? description : "unknown");
      this->Framebuffer = nullptr;
      return nullptr;
    }
    this->FramebufferSize[0] = width;
    this->FramebufferSize[1] = height;
  }
  if (!this->PsiTexture)
  {
    const PsiTable table(kPsiTableSize);
    this->PsiTexture = vtkSmartPointer<vtkTextureObject>::New();
    this->PsiTexture->SetContext(renWin);
    this->PsiTexture->SetInternalFormat(GL_R32F);
    this->PsiTexture->SetFormat(GL_RED);
    this->PsiTexture->SetDataType(GL_FLOAT);
    this->PsiTexture->Create2DFromRaw(
      kPsiTableSize, kPsiTableSize, 1, VTK_FLOAT, const_cast<float*>(table.GetTexels().data()));
    this->PsiTexture->SetMinificationFilter(vtkTextureObject::Linear);
    this->PsiTexture->SetMagnificationFilter(vtkTextureObject::Linear);
    this->PsiTexture->SetWrapS(vtkTextureObject::ClampToEdge);
    this->PsiTexture->SetWrapT(vtkTextureObject::ClampToEdge);
  }
  const int nodes = static_cast<int>(tf.GetNumberOfNodes());
  std::vector<float> texels(8 * static_cast<std::size_t>(nodes), 0.0f);
  for (int i = 0; i < nodes; ++i)
  {
    const TFValue& v = tf.GetNodeValue(i);
    texels[4 * i] = static_cast<float>(tf.GetNodeScalar(i));
    float* row1 = texels.data() + 4 * (nodes + i);
    row1[0] = static_cast<float>(v.R);
    row1[1] = static_cast<float>(v.G);
    row1[2] = static_cast<float>(v.B);
    row1[3] = static_cast<float>(v.Tau);
  }
  if (nodes > kMaxUniformNodes && (!this->TFTexture || texels != this->TFTexels))
  {
    if (!this->TFTexture)
    {
      this->TFTexture = vtkSmartPointer<vtkTextureObject>::New();
      this->TFTexture->SetContext(renWin);
    }
    this->TFTexture->SetInternalFormat(GL_RGBA32F);
    this->TFTexture->SetFormat(GL_RGBA);
    this->TFTexture->SetDataType(GL_FLOAT);
    this->TFTexture->Create2DFromRaw(nodes, 2, 4, VTK_FLOAT, texels.data());
    this->TFTexture->SetMinificationFilter(vtkTextureObject::Nearest);
    this->TFTexture->SetMagnificationFilter(vtkTextureObject::Nearest);
    this->TFTexels = texels;
  }

  // 4. The per-frame upload: the order, one int32 per drawn tet.
  if (!this->OrderBuffer)
  {
    this->OrderBuffer = vtkSmartPointer<vtkOpenGLBufferObject>::New();
    this->OrderBuffer->SetType(vtkOpenGLBufferObject::TextureBuffer);
    this->OrderTexture = vtkSmartPointer<vtkTextureObject>::New();
    this->OrderTexture->SetContext(renWin);
    this->OrderTexture->SetInternalFormat(GL_R32I);
  }
  if (!this->OrderBuffer->Upload(this->DrawOrder.data(), static_cast<std::size_t>(drawn),
        vtkOpenGLBufferObject::TextureBuffer) ||
    !this->OrderTexture->CreateTextureBuffer(
      static_cast<unsigned int>(drawn), 1, VTK_INT, this->OrderBuffer))
  {
    error = "Cannot upload the visibility order.";
    return nullptr;
  }
  stats.UploadBytes += static_cast<vtkIdType>(drawn * sizeof(std::int32_t));

  // 5. The tet program.
  const bool tfInTexture = nodes > kMaxUniformNodes;
  const bool shirleyTuchman = settings.ShirleyTuchman && !this->NoShaderDoubles;
  if (!this->Program || this->ProgramUsesTexture != tfInTexture ||
    this->ProgramShirleyTuchman != shirleyTuchman)
  {
    // A context without doubles in shaders still draws, by back faces. The extension is asked
    // first, so that the usual case makes no failed compile; a compile that fails anyway
    // falls back the same way.
    const bool built =
      shirleyTuchman && GLEW_ARB_gpu_shader_fp64 && this->BuildProgram(renWin, true, tfInTexture);
    if (shirleyTuchman && !built)
    {
      warning = "ProjectionMethod SHIRLEY_TUCHMAN needs GL_ARB_gpu_shader_fp64 (doubles in "
                "shaders, OpenGL 4.0), "
                "which this context lacks; drawing with BACK_FACES instead.";
      this->NoShaderDoubles = true;
    }
    if (!built)
    {
      this->BuildProgram(renWin, false, tfInTexture);
    }
  }
  else
  {
    renWin->GetShaderCache()->ReadyShaderProgram(this->Program);
  }
  if (!this->Program || !this->Program->GetCompiled())
  {
    error = "Cannot compile the projected-tetrahedra shaders.";
    this->Program = nullptr;
    return nullptr;
  }
  stats.ShirleyTuchman = this->ProgramShirleyTuchman;
  vtkShaderProgram* program = this->Program;
  vtkMatrix4x4* projection = frame.Projection;
  vtkNew<vtkMatrix4x4> centredToEye;
  {
    vtkNew<vtkMatrix4x4> centre;
    for (int a = 0; a < 3; ++a)
    {
      centre->SetElement(a, 3, this->Centre[a]);
    }
    vtkNew<vtkMatrix4x4> modelView;
    vtkMatrix4x4::Multiply4x4(camera->GetModelViewTransformMatrix(), modelToWorld, modelView);
    vtkMatrix4x4::Multiply4x4(modelView, centre, centredToEye);
  }
  float matrix[16];
  ColumnMajor(centredToEye, matrix);
  program->SetUniformMatrix4x4("centredToEye", matrix);
  vtkNew<vtkMatrix4x4> centredToClip;
  vtkMatrix4x4::Multiply4x4(projection, centredToEye, centredToClip);
  ColumnMajor(centredToClip, matrix);
  program->SetUniformMatrix4x4("centredToClip", matrix);
  vtkNew<vtkMatrix4x4> inverseProjection;
  vtkMatrix4x4::Invert(projection, inverseProjection);
  const char* columnNames[4] = { "inverseColumn0", "inverseColumn1", "inverseColumn2",
    "inverseColumn3" };
  for (int c = 0; c < 4; ++c)
  {
    float column[4];
    for (int r = 0; r < 4; ++r)
    {
      column[r] = static_cast<float>(inverseProjection->GetElement(r, c));
    }
    program->SetUniform4f(columnNames[c], column);
  }
  const float viewportSize[2] = { static_cast<float>(width), static_cast<float>(height) };
  program->SetUniform2f("viewportSize", viewportSize);
  // The centre of projection, P^-1 (0, 0, -1, 0): the eye (w > 0), or for a parallel projection
  // the point at infinity toward the viewer; scaled to w = 1 or a unit direction for the
  // shader's margins. Taken from the matrix, so view shears and off-axis frusta are right.
  double eye[4];
  for (int r = 0; r < 4; ++r)
  {
    eye[r] = -inverseProjection->GetElement(r, 2);
  }
  const double direction = std::sqrt(eye[0] * eye[0] + eye[1] * eye[1] + eye[2] * eye[2]);
  const double scale = std::abs(eye[3]) > 1e-12 * direction ? eye[3] : direction;
  const float eyePoint[4] = { static_cast<float>(eye[0] / scale),
    static_cast<float>(eye[1] / scale), static_cast<float>(eye[2] / scale),
    static_cast<float>(eye[3] / scale) };
  program->SetUniform4f("eyePoint", eyePoint);
  program->SetUniformi("cellScalars", input.GetCellScalars() ? 1 : 0);
  program->SetUniformi("tfCount", nodes);
  if (!tfInTexture)
  {
    std::vector<float> xs(nodes);
    for (int i = 0; i < nodes; ++i)
    {
      xs[i] = texels[4 * i];
    }
    program->SetUniform1fv("tfX", nodes, xs.data());
    program->SetUniform4fv("tfV", nodes, texels.data() + 4 * nodes);
  }
  program->SetUniformi("averaged", settings.Averaged ? 1 : 0);
  this->SetShadingUniforms(frame, settings);
  const bool opaqueDepth = !frame.OpaqueDepth.empty();
  program->SetUniformi("useOpaqueDepth", opaqueDepth ? 1 : 0);
  if (opaqueDepth)
  {
    if (!this->OpaqueDepthTexture)
    {
      this->OpaqueDepthTexture = vtkSmartPointer<vtkTextureObject>::New();
      this->OpaqueDepthTexture->SetContext(renWin);
    }
    // A large finite value stands for "no surface" (+inf in a texture is not guaranteed).
    for (float& d : frame.OpaqueDepth)
    {
      d = std::min(d, 3.0e38f);
    }
    this->OpaqueDepthTexture->SetInternalFormat(GL_R32F);
    this->OpaqueDepthTexture->SetFormat(GL_RED);
    this->OpaqueDepthTexture->SetDataType(GL_FLOAT);
    this->OpaqueDepthTexture->Create2DFromRaw(
      width, height, 1, VTK_FLOAT, frame.OpaqueDepth.data());
    ConfigureTexture(this->OpaqueDepthTexture);
    stats.UploadBytes += static_cast<vtkIdType>(frame.OpaqueDepth.size() * sizeof(float));
  }

  // 6. Draw the tets back to front into the float framebuffer: one point per tet; the geometry
  // shader emits its faces, culling keeps the back ones.
  {
    state->PushFramebufferBindings();
    this->Framebuffer->Bind();
    this->Framebuffer->ActivateDrawBuffer(0);
    state->vtkglViewport(0, 0, width, height);
    state->vtkglDisable(GL_SCISSOR_TEST);
    const BlendMode mode = settings.Blend.Mode;
    const bool extreme = mode == BlendMode::MaximumIntensity || mode == BlendMode::MinimumIntensity;
    // The maximum's start: a float framebuffer's clear value is not clamped.
    state->vtkglClearColor(extreme ? -3.0e38f : 0.0f, 0.0f, 0.0f, 0.0f);
    state->vtkglClear(GL_COLOR_BUFFER_BIT);
    state->vtkglDisable(GL_DEPTH_TEST);
    state->vtkglDepthMask(GL_FALSE);
    state->vtkglEnable(GL_CULL_FACE);
    state->vtkglCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    state->vtkglEnable(GL_BLEND);
    if (compositing)
    {
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    }
    else if (extreme)
    {
      state->vtkglBlendEquation(GL_MAX);
    }
    else
    {
      state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE, GL_ONE, GL_ONE);
    }

    vtkTextureObject* textures[] = { this->PsiTexture, this->OrderTexture, this->TetTexture,
      this->PointTexture, this->CellScalarTexture,
      opaqueDepth ? this->OpaqueDepthTexture.Get() : nullptr,
      tfInTexture ? this->TFTexture.Get() : nullptr };
    const char* samplers[] = { "psiTexture", "orderTexture", "tetTexture", "pointTexture",
      "cellScalarTexture", "opaqueDepth", "tfTexture" };
    for (int k = 0; k < 7; ++k)
    {
      if (textures[k])
      {
        textures[k]->Activate();
        program->SetUniformi(samplers[k], textures[k]->GetTextureUnit());
      }
    }
    this->VAO->Bind();
    vtkNew<vtkTimerLog> submit;
    submit->StartTimer();
    const vtkIdType batch = settings.BatchSize;
    for (vtkIdType first = 0; first < drawn; first += batch)
    {
      const vtkIdType count = std::min(batch, drawn - first);
      glDrawArrays(GL_POINTS, static_cast<GLint>(first), static_cast<GLsizei>(count));
    }
    submit->StopTimer();
    stats.SubmitTime = submit->GetElapsedTime();
    this->VAO->Release();
    for (int k = 6; k >= 0; --k)
    {
      if (textures[k])
      {
        textures[k]->Deactivate();
      }
    }
    state->vtkglDisable(GL_CULL_FACE);
    state->vtkglBlendEquation(GL_FUNC_ADD);
    if (!compositing)
    {
      this->Accumulation.resize(4 * static_cast<std::size_t>(width) * height);
      glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, this->Accumulation.data());
      this->Accumulated = true;
    }
    state->PopFramebufferBindings();
  }
  if (!compositing)
  {
    return nullptr; // ResolveBlend makes the image
  }
  vtkTextureObject* image = this->Framebuffer->GetColorAttachmentAsTextureObject(0);
  if (!image)
  {
    error = "The framebuffer has no colour texture.";
  }
  return image;
}

void OpenGLTetDrawer::SetShadingUniforms(OpenGLVolumeFrame& frame, const Settings& settings)
{
  vtkShaderProgram* program = this->Program;
  const BlendSettings& blend = settings.Blend;
  const bool compositing = IsCompositing(blend.Mode);
  program->SetUniformi("blendMode", compositing ? 0 : static_cast<int>(blend.Mode));
  const double width = blend.ScalarRange[1] - blend.ScalarRange[0];
  const float normalisation[2] = { static_cast<float>(blend.ScalarRange[0]),
    width > 0.0 ? static_cast<float>(1.0 / width) : 0.0f };
  program->SetUniform2f("normalisation", normalisation);
  const float big = 3.0e38f;
  auto clampToFloat = [big](double v)
  { return static_cast<float>(std::max<double>(-big, std::min<double>(big, v))); };
  const float averageRange[2] = { clampToFloat(
                                    std::min(blend.AverageRange[0], blend.AverageRange[1])),
    clampToFloat(std::max(blend.AverageRange[0], blend.AverageRange[1])) };
  program->SetUniform2f("averageRange", averageRange);
  program->SetUniformf("unitDistance", static_cast<float>(blend.OpacityUnitDistance));

  const ShadingSettings& shading = settings.Shading;
  const bool shade = compositing && shading.Shade;
  program->SetUniformi("shade", shade ? 1 : 0);
  const float factors[3] = { static_cast<float>(shading.Ambient),
    static_cast<float>(shading.Diffuse), static_cast<float>(shading.Specular) };
  program->SetUniform3f("shadeFactors", factors);
  program->SetUniformf("specularPower", static_cast<float>(shading.SpecularPower));
  // The lights' directions turned into eye coordinates, where the program has the gradient (the
  // view transform is a rotation and a translation: lengths and angles are the world's).
  std::vector<float> directions(3 * MaxLights, 0.0f), colors(3 * MaxLights, 0.0f);
  const int lights = shade ? std::min<int>(MaxLights, static_cast<int>(shading.Lights.size())) : 0;
  vtkMatrix4x4* view = frame.Camera->GetViewTransformMatrix();
  for (int k = 0; k < lights; ++k)
  {
    const Light& light = shading.Lights[static_cast<std::size_t>(k)];
    double eye[3], norm = 0.0;
    for (int r = 0; r < 3; ++r)
    {
      eye[r] = 0.0;
      for (int c = 0; c < 3; ++c)
      {
        eye[r] += view->GetElement(r, c) * light.Direction[c];
      }
      norm += eye[r] * eye[r];
    }
    norm = norm > 0.0 ? std::sqrt(norm) : 1.0;
    for (int r = 0; r < 3; ++r)
    {
      directions[3 * k + r] = static_cast<float>(eye[r] / norm);
      colors[3 * k + r] = static_cast<float>(light.Color[r]);
    }
  }
  program->SetUniformi("lightCount", lights);
  program->SetUniform3fv(
    "lightDirection", MaxLights, reinterpret_cast<const float(*)[3]>(directions.data()));
  program->SetUniform3fv(
    "lightColor", MaxLights, reinterpret_cast<const float(*)[3]>(colors.data()));
  const PiecewiseLinear& f = shading.GradientOpacityFunction;
  const int nodes = compositing && shading.GradientOpacity
    ? std::min<int>(MaxGradientOpacityNodes, static_cast<int>(f.X.size()))
    : 0;
  std::vector<float> xs(MaxGradientOpacityNodes, 0.0f), ys(MaxGradientOpacityNodes, 1.0f);
  for (int i = 0; i < nodes; ++i)
  {
    xs[i] = static_cast<float>(f.X[static_cast<std::size_t>(i)]);
    ys[i] = static_cast<float>(f.Y[static_cast<std::size_t>(i)]);
  }
  program->SetUniformi("gradientOpacityCount", nodes);
  program->SetUniform1fv("gradientOpacityX", MaxGradientOpacityNodes, xs.data());
  program->SetUniform1fv("gradientOpacityY", MaxGradientOpacityNodes, ys.data());
}

namespace
{
struct ResolvePixels
{
  const float* Accumulation;
  const TransferFunction* TF;
  const BlendSettings* Blend;
  float* Out;
  void operator()(vtkIdType begin, vtkIdType end) const
  {
    const bool minimum = this->Blend->Mode == BlendMode::MinimumIntensity;
    for (vtkIdType p = begin; p < end; ++p)
    {
      const float* a = this->Accumulation + 4 * p;
      BlendAccumulation acc;
      acc.Hit = a[3] > 0.0f;
      acc.Extreme = minimum ? -a[0] : a[0];
      acc.Integral = a[0];
      acc.Length = a[1];
      const RGBA rgba = uvr::ResolveBlend(*this->TF, *this->Blend, acc);
      float* o = this->Out + 4 * p;
      o[0] = static_cast<float>(rgba.R);
      o[1] = static_cast<float>(rgba.G);
      o[2] = static_cast<float>(rgba.B);
      o[3] = static_cast<float>(rgba.A);
    }
  }
};
}

bool OpenGLTetDrawer::ResolveBlend(const OpenGLVolumeFrame& frame, const TransferFunction& tf,
  const BlendSettings& blend, std::vector<float>& rgba)
{
  const std::size_t pixels = static_cast<std::size_t>(frame.Width) * frame.Height;
  if (!this->Accumulated || this->Accumulation.size() != 4 * pixels)
  {
    return false;
  }
  rgba.resize(4 * pixels);
  ResolvePixels resolve{ this->Accumulation.data(), &tf, &blend, rgba.data() };
  vtkSMPTools::For(0, static_cast<vtkIdType>(pixels), 16384, resolve);
  return true;
}

void OpenGLTetDrawer::ReleaseGraphicsResources(vtkWindow* window)
{
  for (vtkTextureObject* texture : { this->PsiTexture.Get(), this->TFTexture.Get(),
         this->OpaqueDepthTexture.Get(), this->PointTexture.Get(), this->TetTexture.Get(),
         this->CellScalarTexture.Get(), this->OrderTexture.Get() })
  {
    if (texture)
    {
      texture->ReleaseGraphicsResources(window);
    }
  }
  for (vtkOpenGLBufferObject* buffer : { this->PointBuffer.Get(), this->TetBuffer.Get(),
         this->CellScalarBuffer.Get(), this->OrderBuffer.Get() })
  {
    if (buffer)
    {
      buffer->ReleaseGraphicsResources();
    }
  }
  if (this->Framebuffer)
  {
    this->Framebuffer->ReleaseGraphicsResources(window);
  }
  if (this->VAO)
  {
    this->VAO->ReleaseGraphicsResources();
  }
  this->NoShaderDoubles = false; // the next context may have them
  this->Framebuffer = nullptr;
  this->PsiTexture = nullptr;
  this->TFTexture = nullptr;
  this->OpaqueDepthTexture = nullptr;
  this->VAO = nullptr;
  this->PointBuffer = nullptr;
  this->PointTexture = nullptr;
  this->TetBuffer = nullptr;
  this->TetTexture = nullptr;
  this->CellScalarBuffer = nullptr;
  this->CellScalarTexture = nullptr;
  this->OrderBuffer = nullptr;
  this->OrderTexture = nullptr;
  this->GPUMeshVersion = 0;
  this->GPUScalarsVersion = 0;
  this->MaxTextureBufferSize = -1;
  this->Program = nullptr;
  this->TFTexels.clear();
  this->FramebufferSize[0] = this->FramebufferSize[1] = 0;
}
}
