/**
 * @class   vtkMPVOProjectedTetrahedraMapper
 * @brief   Projected tetrahedra in an exact visibility order, with exact ray integration (OpenGL).
 *
 * Each frame it orders the tets back to front with Williams' MPVO (uvr::MPVOSort over a face
 * adjacency built once per mesh) and draws them with the mesh resident on the GPU: the points
 * (floats relative to the mesh's centre), the scalars and the tets live in buffer textures,
 * uploaded only when they change; per frame only the order goes up, one int32 per drawn tet.
 * Each tet is one GL_POINTS vertex; a geometry shader fetches it and turns it into triangles
 * covering its projection once (ProjectionMethod): its back faces, whose fragments intersect the
 * pixel's view ray with the tet's four planes (BACK_FACES, the default), or Shirley and
 * Tuchman's 3 or 4 triangles about a thick vertex, whose entry and exit points and scalars are
 * interpolated perspective-correctly (SHIRLEY_TUCHMAN). Either way each fragment has the exact
 * entry and exit (a tet cut by the near plane starts its segments there, so a camera inside the
 * volume sees it clipped, not culled), the
 * scalar is linear along the segment; the segment is split at the transfer function's nodes
 * and each piece is integrated in closed form (Moreland and Angel's Psi, from a table).
 * The segments are blended back to front into a 32-bit floating-point buffer, which is then
 * composited (premultiplied "over") onto the renderer's framebuffer. Optical model as VTK's
 * ray caster: attenuation = opacity / ScalarOpacityUnitDistance, colour times attenuation is
 * the emission. Tets whose scalar range has zero attenuation under the current transfer
 * function are not drawn (the filter is rebuilt when the function or the scalars change); the
 * CPU backend's rays cross them without integrating them.
 *
 * Input: a vtkUnstructuredGrid with point or cell scalars, selected by the usual ScalarMode /
 * SelectScalarArray; component ScalarComponent of them, or their magnitude (by default as the
 * colour transfer function's VectorMode says). The CPU backend walks voxels, hexahedra, wedges and
 * pyramids as they are, with their own interpolation (see vtkCellWalkRayCaster; SplitCells turns
 * this off). Otherwise cells other than tetrahedra (hexahedra, wedges, pyramids, prisms,
 * polyhedra, quadratic cells) are split crack-free by vtkCrackFreeTetrahedralize first, once, and
 * again only when the input changes: the OpenGL backend projects tetrahedra, and shading needs
 * the split too. A tet with a NaN or infinite scalar is not
 * drawn (transparent). Cell scalars are constant per tet.
 *
 * Backends (SetBackend): OPENGL is the projected-tetrahedra path above; CPU renders the same
 * image with UVR's exact cell-walk ray caster (uvr::CellWalkRayCaster, as vtkCellWalkRayCaster,
 * threads over vtkSMPTools) at the viewport's size, uploads it as a float RGBA texture and
 * composites it the same way; AUTO (the default) takes CPU on a software OpenGL (llvmpipe,
 * softpipe, swrast: the GL_RENDERER string, read once a context), where rasterizing millions of
 * fragments is slower than casting rays, and OPENGL otherwise (CPU also when the mesh exceeds the
 * OpenGL's GL_MAX_TEXTURE_BUFFER_SIZE, with a warning). GetLastBackend says which one drew
 * the last frame. The CPU backend handles a camera inside the volume (rays start at the near
 * plane), non-convex meshes exactly, and any affine volume matrix (it transforms the points).
 *
 * Opaque geometry: both backends read the renderer's depth buffer (drawn by the opaque props
 * before the volumes) and stop each ray exactly at the opaque surface: the CPU backend as a
 * per-pixel far limit of the ray caster, the OpenGL backend by cutting each fragment's segment at
 * the opaque depth (a texture of view depths), not by a depth test.
 *
 * Limits: the OpenGL order is exact for convex, acyclic meshes (MPVONC, the default, approximates
 * non-convex ones; see uvrMPVOSort.h); both backends take the camera's projection matrix, so
 * off-axis projections, window centres and view shears are drawn as VTK draws them;
 * blend modes (SetBlendMode): all of vtkVolumeRayCaster's on both backends (the OpenGL backend
 * draws the order-independent ones unsorted, accumulating each pixel's maximum or sums by
 * blending, and maps them to colour on the CPU as the ray caster does); shading
 * (vtkVolumeProperty ShadeOn, the renderer's lights, up to 8 on the OpenGL backend) and gradient
 * opacity (up to 16 nodes there) on both; beyond those limits the CPU backend draws. The depth
 * buffer is read back to the CPU every frame (a multisampled one, as pyvista's windows have,
 * through a blit into a single-sample depth buffer). The OpenGL backend needs geometry shaders and
 * buffer textures (OpenGL 3.2) and a mesh within GL_MAX_TEXTURE_BUFFER_SIZE points and tets;
 * it draws the order in batches of BatchSize tets. Transfer functions of up to 64 nodes go to
 * the shader as uniform arrays, larger ones as a texture. Optically thin pieces (depth < 0.02)
 * use a series for Psi, the others the 512x512 uvr::PsiTable texture.
 */
#ifndef vtkMPVOProjectedTetrahedraMapper_h
#define vtkMPVOProjectedTetrahedraMapper_h

#include "uvrRenderingOpenGL2Module.h"
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory>

class vtkDataSet;
class vtkTextureObject;
class vtkVolumeProperty;
class vtkUnstructuredGrid;
#ifndef __VTK_WRAP__
namespace uvr
{
struct OpenGLVolumeFrame;
}
#endif

class UVRRENDERINGOPENGL2_EXPORT vtkMPVOProjectedTetrahedraMapper
  : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkMPVOProjectedTetrahedraMapper* New();
  vtkTypeMacro(vtkMPVOProjectedTetrahedraMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum IntegrationModes
  {
    EXACT = 0,   ///< split at the transfer function's nodes, exact per piece
    AVERAGED = 1 ///< mean colour of the segment's ends, alpha = 1 - exp(-mean tau * length)
  };

  ///@{
  /// How each segment is integrated. Default EXACT.
  vtkSetClampMacro(IntegrationMode, int, EXACT, AVERAGED);
  vtkGetMacro(IntegrationMode, int);
  void SetIntegrationModeToExact() { this->SetIntegrationMode(EXACT); }
  void SetIntegrationModeToAveraged() { this->SetIntegrationMode(AVERAGED); }
  ///@}

  ///@{
  /// The component of the scalars rendered; -1 renders their magnitude (a one-component array its
  /// signed value, as VTK's colour mapping does); COMPONENT_FROM_TRANSFER_FUNCTION (-2, the
  /// default) follows the volume property's colour transfer function (VectorMode MAGNITUDE: the
  /// magnitude, else its VectorComponent), as VTK's projected tetrahedra and ParaView's "Color By"
  /// with a component do. The same rule on every backend and in vtkCellWalkRayCaster
  /// (uvrVTKScalars.h).
  static constexpr int COMPONENT_FROM_TRANSFER_FUNCTION = -2;
  vtkSetClampMacro(ScalarComponent, int, -2, VTK_INT_MAX);
  vtkGetMacro(ScalarComponent, int);
  /// The component the last frame rendered (-1: the magnitude), ScalarComponent resolved.
  vtkGetMacro(LastScalarComponent, int);
  ///@}

  enum SortModes
  {
    MPVO = 0,                  ///< plain MPVO (exact for convex meshes)
    MPVONC = 1,                ///< MPVONC: boundary sources released by depth (default)
    MPVONC_DEFER_BOUNDARY = 2, ///< also boundary cells that become ready later (slower)
    IMAGE_SPACE_EXACT = 3 ///< MPVONC plus the boundary relations at the frame's pixels: exact there
  };

  ///@{
  /// The visibility sort's seeding for non-convex meshes (see uvrMPVOSort.h). Default MPVONC.
  /// IMAGE_SPACE_EXACT ray-tests the boundary faces at the pixel centres of the frame, so the
  /// order is exact along every pixel's ray for an acyclic mesh, convex or not (it costs a
  /// boundary-face raster per frame). The CPU backend needs no order and ignores this.
  vtkSetClampMacro(SortMode, int, MPVO, IMAGE_SPACE_EXACT);
  vtkGetMacro(SortMode, int);
  ///@}

  /// Blend modes beyond the superclass's COMPOSITE_BLEND and MAXIMUM_INTENSITY_BLEND, with
  /// vtkVolumeMapper's values, and UVR's absorption-only model (see vtkVolumeRayCaster). Both
  /// backends draw every one; the OpenGL backend sorts only for COMPOSITE and ABSORPTION.
  enum MoreBlendModes
  {
    MINIMUM_INTENSITY_BLEND = 2,
    AVERAGE_INTENSITY_BLEND = 3,
    ADDITIVE_BLEND = 4,
    ABSORPTION_BLEND = 16
  };
  void SetBlendModeToMinimumIntensity() { this->SetBlendMode(MINIMUM_INTENSITY_BLEND); }
  void SetBlendModeToAverageIntensity() { this->SetBlendMode(AVERAGE_INTENSITY_BLEND); }
  void SetBlendModeToAdditive() { this->SetBlendMode(ADDITIVE_BLEND); }
  void SetBlendModeToAbsorption() { this->SetBlendMode(ABSORPTION_BLEND); }

  ///@{
  /// AVERAGE_INTENSITY_BLEND counts only the scalars in this range (inclusive), as
  /// vtkVolumeMapper's. Default: all of them.
  vtkSetVector2Macro(AverageIPScalarRange, double);
  vtkGetVectorMacro(AverageIPScalarRange, double, 2);
  ///@}

  enum Backends
  {
    AUTO = 0,   ///< CPU on a software OpenGL, OPENGL otherwise (default)
    OPENGL = 1, ///< projected tetrahedra, integrated per fragment
    CPU = 2     ///< the cell-walk ray caster, composited as a texture
  };

  ///@{
  /// Which backend renders. Default AUTO.
  vtkSetClampMacro(Backend, int, AUTO, CPU);
  vtkGetMacro(Backend, int);
  void SetBackendToAuto() { this->SetBackend(AUTO); }
  void SetBackendToOpenGL() { this->SetBackend(OPENGL); }
  void SetBackendToCPU() { this->SetBackend(CPU); }
  ///@}

  enum ProjectionMethods
  {
    BACK_FACES = 0, ///< each tet's back faces; the fragment intersects the ray with its 4 planes
    SHIRLEY_TUCHMAN = 1 ///< Shirley-Tuchman classes, thick vertex, ends interpolated per fragment
  };

  ///@{
  /// How the OpenGL backend turns a tet into fragments; both give every pixel of its projection
  /// once with the exact segment. BACK_FACES (the default) emits the 1 to 3 faces that face
  /// away from the eye, and each fragment clips its view ray against the tet's four planes.
  /// SHIRLEY_TUCHMAN classifies the projection in the geometry shader (class 1: a vertex inside
  /// the others' triangle, 3 triangles; class 2: two edges cross, 4 triangles; decided exactly
  /// on positions snapped to 1/256 pixel, degenerate projections giving fewer triangles) and
  /// emits triangles about a thick vertex whose front and back ends (eye point and scalar) are
  /// interpolated perspective-correctly, so a fragment does no plane tests; tets reaching the
  /// near plane are drawn as BACK_FACES. SHIRLEY_TUCHMAN needs OpenGL 4.0 (doubles in shaders);
  /// without them the mapper warns and draws BACK_FACES (GetLastProjectionMethod).
  vtkSetClampMacro(ProjectionMethod, int, BACK_FACES, SHIRLEY_TUCHMAN);
  vtkGetMacro(ProjectionMethod, int);
  void SetProjectionMethodToBackFaces() { this->SetProjectionMethod(BACK_FACES); }
  void SetProjectionMethodToShirleyTuchman() { this->SetProjectionMethod(SHIRLEY_TUCHMAN); }
  ///@}

  /// The projection method the last OpenGL frame drew with: SHIRLEY_TUCHMAN falls back to
  /// BACK_FACES, with a warning, on a context whose shaders have no doubles.
  vtkGetMacro(LastProjectionMethod, int);

  /// The backend (OPENGL or CPU) that drew the last frame; AUTO before the first.
  vtkGetMacro(LastBackend, int);

  /// The GL_RENDERER string of the last context rendered with (empty before the first frame).
  const char* GetOpenGLRenderer();

  /// Whether the last frame found opaque geometry in the depth buffer and stopped rays at it.
  vtkGetMacro(LastFrameUsedOpaqueDepth, bool);

  ///@{
  /// Interactive frames, with the names and meaning of vtkUnstructuredGridVolumeRayCastMapper's
  /// (CPU backend). ImageSampleDistance: pixels between the rays, per axis; 1 (the default) casts
  /// one ray per pixel, the exact image; 2 casts one ray per 2 x 2 pixels and reconstructs the
  /// viewport bilinearly. With AutoAdjustSampleDistances on (the default), each frame scales the
  /// distance by the square root of the last frame's time over the time VTK allots to the volume
  /// (the prop's AllocatedRenderTime, from the render window's DesiredUpdateRate), within
  /// [MinimumImageSampleDistance, MaximumImageSampleDistance] (defaults 1 and 10), as VTK's ray
  /// caster does; so a still render (a still update rate allots far more time than a frame
  /// takes) is the full, exact image, and a moving camera casts fewer rays. Distances below 1 are
  /// not supported (no supersampling): the range is [1, 100]. The OpenGL backend draws every
  /// pixel and ignores them.
  vtkSetClampMacro(ImageSampleDistance, float, 1.0f, 100.0f);
  vtkGetMacro(ImageSampleDistance, float);
  vtkSetClampMacro(MinimumImageSampleDistance, float, 1.0f, 100.0f);
  vtkGetMacro(MinimumImageSampleDistance, float);
  vtkSetClampMacro(MaximumImageSampleDistance, float, 1.0f, 100.0f);
  vtkGetMacro(MaximumImageSampleDistance, float);
  vtkSetClampMacro(AutoAdjustSampleDistances, vtkTypeBool, 0, 1);
  vtkGetMacro(AutoAdjustSampleDistances, vtkTypeBool);
  vtkBooleanMacro(AutoAdjustSampleDistances, vtkTypeBool);
  ///@}

  /// The distance between rays the last frame was cast with (1: every pixel, exact).
  vtkGetMacro(LastImageSampleDistance, float);

  /// Seconds the last frame took after its input was up to date (what AutoAdjustSampleDistances
  /// compares with the allotted time).
  vtkGetMacro(TimeToDraw, double);

  ///@{
  /// Tets drawn per draw call (OpenGL backend). Default 65536.
  vtkSetClampMacro(BatchSize, int, 1024, VTK_INT_MAX);
  vtkGetMacro(BatchSize, int);
  ///@}

  ///@{
  /// Figures of the last Render(): seconds spent building the face adjacency (0 when cached),
  /// sorting, and filtering, uploading and drawing (CPU side, the GPU may still be busy);
  /// cycles the sort had to break; tets drawn (finite scalars, some attenuation). With the CPU
  /// backend, SortTime is 0, DrawTime covers the ray casting and the upload, and the tets drawn
  /// are those with finite scalars (it culls nothing else).
  vtkGetMacro(AdjacencyBuildTime, double);
  vtkGetMacro(SortTime, double);
  vtkGetMacro(DrawTime, double);
  vtkGetMacro(NumberOfCycleBreaks, vtkIdType);
  vtkGetMacro(NumberOfTetsDrawn, vtkIdType);
  ///@}

  ///@{
  /// SplitCells and NativeTolerance of the CPU backend: see vtkCellWalkRayCaster.
  vtkSetMacro(SplitCells, bool);
  vtkGetMacro(SplitCells, bool);
  vtkBooleanMacro(SplitCells, bool);
  vtkSetClampMacro(NativeTolerance, double, 1e-9, 1.0);
  vtkGetMacro(NativeTolerance, double);
  ///@}
  /// Whether the last Render() walked the input's own cells (CPU backend, no split).
  vtkGetMacro(LastRenderNative, bool);

  /// Seconds the last Render() spent splitting cells other than tetrahedra (0 when the split was
  /// kept: it is redone only when the input's cells or points change, not for new point or cell
  /// data, a time step, which the kept split takes on).
  vtkGetMacro(SplitTime, double);

  /// Seconds of DrawTime (OpenGL backend) spent in the draw calls themselves. On a hardware GPU
  /// they only queue work; on a software OpenGL (llvmpipe) the geometry stage runs inside them, on
  /// the CPU. SortTime + DrawTime - SubmitTime is the mapper's own CPU work per frame.
  vtkGetMacro(SubmitTime, double);

  /// Bytes the last frame uploaded to the GPU (OpenGL backend): the order (4 bytes a drawn tet),
  /// the opaque depth image when there is opaque geometry, and the points, scalars and tets only
  /// in a frame where they changed (or the context did).
  vtkGetMacro(LastUploadBytes, vtkIdType);

  /// Threads vtkSMPTools had for the last Render() (see vtkVolumeRayCaster: every core by
  /// default, the user's backend when one is chosen).
  vtkGetMacro(LastNumberOfThreads, int);

  void Render(vtkRenderer* renderer, vtkVolume* volume) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkMPVOProjectedTetrahedraMapper();
  ~vtkMPVOProjectedTetrahedraMapper() override;

  /// The input's tetrahedra (split when needed) and the selected scalars; false, with an error
  /// message, on unusable input.
  bool UpdateInput(vtkVolumeProperty* property);
  /// The scalars to render of `data` (ScalarMode, array, component): nullptr, with the error
  /// reported, when there are none or the component does not exist.
  vtkDataArray* SelectScalars(
    vtkDataSet* data, vtkVolumeProperty* property, bool& cellScalars, int& component);
  /// UpdateInput for the native walk: the scalars of the input itself, no split.
  bool UpdateNativeInput(vtkUnstructuredGrid* grid, vtkVolumeProperty* property);
  /// OPENGL or CPU for this frame (needs the current context).
  int ResolveBackend();
  void RenderFrame(vtkRenderer* renderer, vtkVolume* volume);
  /// The distance between rays for this frame (AutoAdjustSampleDistances), at least 1.
  float AdjustImageSampleDistance(vtkVolume* volume);
#ifndef __VTK_WRAP__
  /// The backends: the premultiplied volume image of the frame, nullptr when there is none.
  vtkTextureObject* RenderOpenGL(uvr::OpenGLVolumeFrame& frame);
  vtkTextureObject* RenderCPU(uvr::OpenGLVolumeFrame& frame);
#endif

  int IntegrationMode = EXACT;
  int ScalarComponent = COMPONENT_FROM_TRANSFER_FUNCTION;
  int LastScalarComponent = 0;
  int SortMode = MPVONC;
  int BatchSize = 65536;
  int Backend = AUTO;
  double AverageIPScalarRange[2] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX };
  int ProjectionMethod = BACK_FACES;
  int LastProjectionMethod = BACK_FACES;
  int LastBackend = AUTO;
  bool LastFrameUsedOpaqueDepth = false;
  double AdjacencyBuildTime = 0.0;
  double SplitTime = 0.0;
  bool SplitCells = false;
  double NativeTolerance = 1e-3;
  bool LastRenderNative = false;
  double SortTime = 0.0;
  double DrawTime = 0.0;
  double SubmitTime = 0.0;
  vtkIdType LastUploadBytes = 0;
  vtkIdType NumberOfCycleBreaks = 0;
  vtkIdType NumberOfTetsDrawn = 0;
  int LastNumberOfThreads = 1;
  float ImageSampleDistance = 1.0f;
  float MinimumImageSampleDistance = 1.0f;
  float MaximumImageSampleDistance = 10.0f;
  vtkTypeBool AutoAdjustSampleDistances = 1;
  float LastImageSampleDistance = 1.0f;
  double TimeToDraw = 0.0;
  double LastRayCastTime = 0.0; ///< of TimeToDraw, the rays (CPU backend)

private:
  vtkMPVOProjectedTetrahedraMapper(const vtkMPVOProjectedTetrahedraMapper&) = delete;
  void operator=(const vtkMPVOProjectedTetrahedraMapper&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif
