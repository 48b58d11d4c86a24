// uvrVTKCellWalk: the one set-up of the cell-walk ray casters from VTK's objects, shared by
// vtkCellWalkRayCaster and the CPU backend of vtkMPVOProjectedTetrahedraMapper: the tetrahedral
// walk (uvr::CellWalkRayCaster) over the mesh and scalars of a uvr::VTKVolumeInput, or the native
// walk (uvr::NativeCellWalk) over an unstructured grid's own cells (each packed again only when it
// changes); a vtkCamera, per-pixel far limits, and the image rendered in tiles over vtkSMPTools.
// Private to UVR's modules.
#ifndef uvrVTKCellWalk_h
#define uvrVTKCellWalk_h

#include "uvrRenderingModule.h"

#include "uvrCellWalkRayCaster.h"
#include "uvrNativeCellWalk.h"

#include "vtkType.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

class vtkCamera;
class vtkDataArray;
class vtkDataSet;
class vtkUnstructuredGrid;

namespace uvr
{
class VTKVolumeInput;

/// Whether the native walk takes the data set as it is: an unstructured grid of tetrahedra,
/// voxels, hexahedra, wedges and pyramids with at least one cell that is not a tetrahedron (a
/// mesh of tetrahedra only goes to the tetrahedral walk).
UVRRENDERING_EXPORT bool NativeWalkApplies(vtkDataSet* input);

class UVRRENDERING_EXPORT VTKCellWalk
{
public:
  /// Hands the kernel the input's mesh and scalars. modelToWorld (a row-major 4x4; nullptr for the
  /// identity) places the points in world coordinates, so that lengths, and with them
  /// ScalarOpacityUnitDistance, are world lengths under any affine volume matrix. Only what changed
  /// since the last call is packed again. Cell scalars are read in place from `input`.
  void SetInput(const VTKVolumeInput& input, const double* modelToWorld = nullptr);

  /// Hands the native walk the grid's own cells (NativeWalkApplies) and its scalars (per point, or
  /// per cell; component by uvr::ScalarAt's rule); later frames use the native walk until
  /// SetInput. Only what changed is packed again. False with `error` set for a mesh the walk
  /// refuses or a short array.
  bool SetNativeInput(vtkUnstructuredGrid* grid, vtkDataArray* scalars, bool cellScalars,
    int component, const double* modelToWorld, std::string& error);
  bool IsNative() const { return this->Native; }
  /// The per-frame settings both kernels take.
  struct FrameSettings
  {
    const TransferFunction* TF = nullptr; ///< required
    BlendSettings Blend;
    IntegrationMode Integration = IntegrationMode::Exact;
    double Background[3] = { 0.0, 0.0, 0.0 };
    double TerminationAlpha = 0.995;
    double NativeTolerance = 1e-3;            ///< the native walk's
    const ShadingSettings* Shading = nullptr; ///< the tetrahedral walk's (nullptr: unlit)
  };
  /// Hands the settings to the kernel in use (after SetInput or SetNativeInput).
  void SetFrameSettings(const FrameSettings& settings);
  /// Bytes of the walk's state in the kernel in use (the tetrahedral walk's own packing only;
  /// add uvr::VTKVolumeInput::GetMemorySize for its mesh and adjacency).
  std::size_t GetKernelMemorySize() const
  {
    return this->Native ? this->NativeCaster.GetMemoryBytes() : this->Caster.GetMemoryBytes();
  }

  /// The tetrahedral kernel, for what only it takes (SetTetVisibility).
  CellWalkRayCaster& GetCaster() { return this->Caster; }

  /// The camera's view for a width x height grid of rays, at `aspect` (width over height of the
  /// view; 0: width / height), through its composite projection matrix: off-axis frusta, window
  /// centres and view shears are followed. A coarser grid than the window's with the window's
  /// aspect samples the same view with fewer rays. False, with `error` set, for a degenerate
  /// camera or size.
  bool SetCamera(vtkCamera* camera, int width, int height, std::string& error, double aspect = 0.0);

  ///@{
  /// Per-pixel far limits (one value a pixel, row 0 at the bottom, of the grid given to
  /// SetCamera; kept here until the next call): view depths of an opaque surface (a depth buffer
  /// read back and converted by the camera's projection; +inf where none), or distances along each
  /// ray from the near plane (vtkVolumeRayCaster's OpaqueDistance; +inf and NaN where none).
  /// nullptr clears them. The view depths may be of a finer grid (depthWidth x depthHeight; 0: the
  /// camera's): each ray then takes the depth of the pixel its centre falls in.
  void SetFarLimitsFromViewDepths(const float* depths, int depthWidth = 0, int depthHeight = 0);
  void SetFarLimitsFromNearPlaneDistances(vtkDataArray* distances);
  ///@}

  /// Runs body(begin, end) over [0, count): a driver that reports progress between parts, say.
  using RangeRunner =
    std::function<void(vtkIdType count, const std::function<void(vtkIdType, vtkIdType)>& body)>;

  /// Renders the image (4 floats a pixel, see uvr::CellWalkRayCaster::RenderRows) in 16x16 tiles,
  /// over vtkSMPTools or through `runner`, and returns the summed counts.
  RayCastStats Render(float* image, const RangeRunner& runner = nullptr) const;

private:
  /// FarLimits[p] = limitOfPixel(i, j, p) for every pixel, handed to the kernel.
  void SetFarLimits(const std::function<float(int, int, std::size_t)>& limitOfPixel);

  CellWalkRayCaster Caster;
  NativeCellWalk NativeCaster;
  bool Native = false;
  // What the native kernel holds: the grid (identity only) and the times of its parts.
  const vtkUnstructuredGrid* NativeGrid = nullptr;
  vtkMTimeType NativeGeometryTime = 0;
  double NativeMatrix[16] = {};
  const vtkDataArray* NativeScalars = nullptr;
  vtkMTimeType NativeScalarsTime = 0;
  int NativeComponent = 0;
  bool NativeCellScalars = false;
  std::uint64_t MeshVersion = 0; ///< of the input the kernel holds; 0: none
  std::uint64_t ScalarsVersion = 0;
  double Matrix[16] = {};
  std::vector<double> WorldPoints;
  std::vector<float> FarLimits;
  /// Rows 2 and 3 of the camera's projection: view depth to NDC depth.
  double DepthRows[8] = {};
};
}

#endif
