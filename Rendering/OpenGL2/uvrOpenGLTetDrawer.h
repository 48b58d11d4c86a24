// uvrOpenGLTetDrawer: the OpenGL backend of vtkMPVOProjectedTetrahedraMapper. It keeps the mesh on
// the GPU (buffer textures, uploaded when the mesh or the scalars change), orders the tets back to
// front each frame (uvr::MPVOSort), uploads the order of the visible ones and draws them with the
// programs of Shaders/uvrTet*.glsl into a float framebuffer, whose colour texture the mapper then
// composites. Private to UVR::RenderingOpenGL2.
#ifndef uvrOpenGLTetDrawer_h
#define uvrOpenGLTetDrawer_h

#include "uvrMPVOSort.h"
#include "uvrRayBlend.h"
#include "uvrShading.h"
#include "uvrTetMesh.h"

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkOpenGLBufferObject;
class vtkOpenGLFramebufferObject;
class vtkOpenGLVertexArrayObject;
class vtkShaderProgram;
class vtkTextureObject;
class vtkWindow;

namespace uvr
{
struct OpenGLVolumeFrame;
class VTKVolumeInput;

class OpenGLTetDrawer
{
public:
  struct Settings
  {
    MPVOSort::Mode SortMode = MPVOSort::MPVONC;
    bool ShirleyTuchman = false; ///< Shirley-Tuchman projection (else back faces)
    bool Averaged = false;       ///< averaged integration (else exact)
    vtkIdType BatchSize = 65536; ///< tets a draw call
    BlendSettings Blend;         ///< Composite and Absorption are drawn in order, the rest not
    ShadingSettings Shading;     ///< lights in world coordinates (compositing modes only)
  };
  /// The most lights and gradient-opacity nodes the program takes (CanShade).
  static constexpr int MaxLights = 8;
  static constexpr int MaxGradientOpacityNodes = 16;
  static bool CanShade(const ShadingSettings& shading)
  {
    return shading.Lights.size() <= static_cast<std::size_t>(MaxLights) &&
      shading.GradientOpacityFunction.X.size() <= static_cast<std::size_t>(MaxGradientOpacityNodes);
  }
  struct Stats
  {
    double SortTime = 0.0;
    double SubmitTime = 0.0; ///< seconds in the draw calls
    vtkIdType CycleBreaks = 0;
    vtkIdType TetsDrawn = 0;
    vtkIdType UploadBytes = 0;
    bool ShirleyTuchman = false; ///< the projection drawn with (false after a fallback)
  };

  OpenGLTetDrawer();
  ~OpenGLTetDrawer();

  /// Whether this context's buffer textures can hold the mesh (the limit is read once a context;
  /// needs a current context).
  bool FitsTextureBuffers(const TetMeshView& mesh);
  int GetMaxTextureBufferSize() const { return this->MaxTextureBufferSize; }

  /// Draws the frame's volume. Returns the premultiplied image to composite, or nullptr: with
  /// `error` empty when no tet is visible, else why. `warning` is set once a context when
  /// SHIRLEY_TUCHMAN falls back to back faces. For the order-independent blend modes the tets are
  /// drawn unsorted and each pixel accumulates a uvr::BlendAccumulation by blending (the maximum
  /// of the scalar, or the sums of the integral and the length): Draw then returns nullptr and
  /// ResolveBlend gives the image.
  vtkTextureObject* Draw(OpenGLVolumeFrame& frame, VTKVolumeInput& input, const Settings& settings,
    Stats& stats, std::string& error, std::string& warning);

  /// The premultiplied RGBA image (4 floats a pixel) of the accumulation the last Draw made, by
  /// uvr::ResolveBlend, the ray caster's own resolution; false when nothing was accumulated.
  bool ResolveBlend(const OpenGLVolumeFrame& frame, const TransferFunction& tf,
    const BlendSettings& blend, std::vector<float>& rgba);

  void ReleaseGraphicsResources(vtkWindow* window);

private:
  OpenGLTetDrawer(const OpenGLTetDrawer&) = delete;
  void operator=(const OpenGLTetDrawer&) = delete;

  bool UploadMesh(
    vtkWindow* window, const VTKVolumeInput& input, std::string& error, vtkIdType& bytesUploaded);
  /// The order's visible tets into DrawOrder; returns how many.
  vtkIdType FilterDrawOrder(const std::vector<unsigned char>& visible);
  bool BuildProgram(vtkWindow* window, bool shirleyTuchman, bool tfInTexture);
  void SetShadingUniforms(OpenGLVolumeFrame& frame, const Settings& settings);

  MPVOSort Sort;
  std::vector<std::int64_t> Order;
  std::vector<std::int32_t> DrawOrder; ///< the visible tets of Order
  std::vector<vtkIdType> BlockOffsets;
  std::vector<float> TFTexels;
  std::vector<float> Accumulation; ///< the read-back framebuffer of an order-independent mode
  bool Accumulated = false;

  vtkSmartPointer<vtkOpenGLFramebufferObject> Framebuffer;
  int FramebufferSize[2] = { 0, 0 };
  vtkSmartPointer<vtkTextureObject> PsiTexture;
  vtkSmartPointer<vtkTextureObject> TFTexture;
  vtkSmartPointer<vtkTextureObject> OpaqueDepthTexture;
  vtkSmartPointer<vtkOpenGLVertexArrayObject> VAO; ///< no attributes: the shaders fetch everything
  vtkShaderProgram* Program = nullptr;             ///< owned by the context's shader cache
  bool ProgramUsesTexture = false;
  bool ProgramShirleyTuchman = false;
  bool NoShaderDoubles =
    false; ///< the context lacks doubles in shaders: SHIRLEY_TUCHMAN draws back faces

  // The mesh on the GPU, as buffer textures.
  vtkSmartPointer<vtkOpenGLBufferObject> PointBuffer; ///< RGBA32F: xyz - Centre, point scalar
  vtkSmartPointer<vtkTextureObject> PointTexture;
  vtkSmartPointer<vtkOpenGLBufferObject> TetBuffer; ///< RGBA32I: the 4 point ids
  vtkSmartPointer<vtkTextureObject> TetTexture;
  vtkSmartPointer<vtkOpenGLBufferObject> CellScalarBuffer; ///< R32F per tet (cell scalars only)
  vtkSmartPointer<vtkTextureObject> CellScalarTexture;
  vtkSmartPointer<vtkOpenGLBufferObject> OrderBuffer; ///< R32I, the frame's DrawOrder
  vtkSmartPointer<vtkTextureObject> OrderTexture;
  std::uint64_t GPUMeshVersion = 0; ///< of the input on the GPU; 0: none
  std::uint64_t GPUScalarsVersion = 0;
  double Centre[3] = { 0.0, 0.0, 0.0 };
  int MaxTextureBufferSize = -1;
};
}

#endif
