/**
 * @class   vtkMPVOVolumeRepresentation
 * @brief   ParaView's unstructured-grid volume representation, drawn by UVR's MPVO mapper.
 *
 * The "MPVO Volume" representation type of ParaView's UnstructuredGridRepresentation. It is
 * vtkUnstructuredGridVolumeRepresentation (it redistributes the data for ordered compositing under
 * MPI and shares the colour map, opacity map and ScalarOpacityUnitDistance with the "Volume" type)
 * with two more volume mappers. With the "MPVO" mapper the cells of a single data set go to it as
 * they are: the superclass would first split them with vtkDataSetTriangleFilter (not crack-free on
 * mixed meshes, and slower than UVR's split); the mapper splits them itself with
 * vtkCrackFreeTetrahedralize, once per mesh (cached by MTime). Composite inputs, a separate
 * opacity array and the other mappers keep the superclass's path. The mappers:
 *  - "MPVO" (the default): vtkMPVOProjectedTetrahedraMapper, projected tetrahedra in Williams'
 *    MPVO order with exact ray integration per tet, composited in floating point;
 *  - "MPVO sort + VTK PT": VTK's own vtkProjectedTetrahedraMapper with vtkMPVOVisibilitySort in
 *    place of its cell-centre sort (exact order, VTK's per-vertex approximate integration).
 * SetActiveVolumeMapper picks one by name (the superclass's mappers, "Projected tetra",
 * "Bunyk ray cast", ..., stay available too; an unknown name gives VTK's PT mapper).
 *
 * SortMode, IntegrationMode, BlendMode, AverageIPScalarRange, Backend and ProjectionMethod are
 * forwarded to the mappers; they change the next frame only (no pipeline update).
 */
#ifndef vtkMPVOVolumeRepresentation_h
#define vtkMPVOVolumeRepresentation_h

#include "uvrParaViewRepresentationModule.h"
#include "vtkNew.h"
#include "vtkUnstructuredGridVolumeRepresentation.h"

class vtkMPVOProjectedTetrahedraMapper;
class vtkMPVOVisibilitySort;
class vtkPassThrough;
class vtkProjectedTetrahedraMapper;

class UVRPARAVIEWREPRESENTATION_EXPORT vtkMPVOVolumeRepresentation
  : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static vtkMPVOVolumeRepresentation* New();
  vtkTypeMacro(vtkMPVOVolumeRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The names the two mappers are registered under (AddVolumeMapper).
  static const char* GetMPVOMapperName() { return "MPVO"; }
  static const char* GetSortedPTMapperName() { return "MPVO sort + VTK PT"; }

  ///@{
  /**
   * The visibility sort's handling of non-convex meshes, on both mappers:
   * vtkMPVOVisibilitySort::MPVO (0), MPVONC (1, default), MPVONC_DEFER_BOUNDARY (2).
   */
  void SetSortMode(int mode);
  int GetSortMode();
  ///@}

  ///@{
  /**
   * How the UVR mapper integrates each ray segment: vtkMPVOProjectedTetrahedraMapper::EXACT (0,
   * default) or AVERAGED (1). VTK's PT mapper has only its own approximation.
   */
  void SetIntegrationMode(int mode);
  int GetIntegrationMode();

  ///@{
  /// The UVR mapper's blend mode (vtkMPVOProjectedTetrahedraMapper::SetBlendMode: composite,
  /// maximum, minimum and average intensity, additive, absorption) and the scalar range the
  /// average counts; ParaView's own unstructured "Volume" has neither.
  void SetBlendMode(int mode);
  int GetBlendMode();
  void SetAverageIPScalarRange(double lo, double hi);
  ///@}
  ///@}

  ///@{
  /**
   * The UVR mapper's backend: vtkMPVOProjectedTetrahedraMapper::AUTO (0, default: the CPU cell
   * walk under a software OpenGL such as Mesa's llvmpipe on cluster nodes, OpenGL otherwise),
   * OPENGL (1) or CPU (2).
   */
  void SetBackend(int backend);
  int GetBackend();
  ///@}

  ///@{
  /**
   * How the UVR mapper's OpenGL backend projects each tet: BACK_FACES (0, default) or
   * SHIRLEY_TUCHMAN (1); see vtkMPVOProjectedTetrahedraMapper::SetProjectionMethod.
   */
  void SetProjectionMethod(int method);
  int GetProjectionMethod();
  ///@}

  ///@{
  /**
   * Whether the UVR mapper's CPU backend splits hexahedra, wedges and pyramids into tetrahedra
   * (on) rather than walking them as they are with their own interpolation (off, default); see
   * vtkMPVOProjectedTetrahedraMapper::SetSplitCells.
   */
  void SetSplitCells(int split);
  int GetSplitCells();
  ///@}

  /// Of the last frame of the UVR mapper: cycles broken by the sort, and tets drawn.
  vtkIdType GetNumberOfCycleBreaks();
  vtkIdType GetNumberOfTetsDrawn();

  vtkMPVOProjectedTetrahedraMapper* GetMPVOMapper();
  vtkProjectedTetrahedraMapper* GetSortedPTMapper();

  /// Whether the last update handed the mapper the cells as they are (see above).
  vtkGetMacro(PassesCellsThrough, bool);

  /**
   * As the superclass, but interactive renders (a moving camera) keep UVR's mapper instead of
   * ParaView's LOD (an outline or surface): the mapper casts fewer rays while the camera moves
   * (its AutoAdjustSampleDistances, driven by the view's interactive update rate) and the still
   * render after it is the full, exact image. Where this process holds no cells of the piece
   * (a client without data), the LOD stays.
   */
  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  /// Whether the last render request drew UVR's mapper during interaction (instead of the LOD).
  vtkGetMacro(InteractiveWithMapper, bool);

protected:
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// The cells go through as they are: UVR's mapper is active and the input one unstructured grid.
  bool PassCellsThrough();

  vtkMPVOVolumeRepresentation();
  ~vtkMPVOVolumeRepresentation() override;

  vtkNew<vtkMPVOProjectedTetrahedraMapper> MPVOMapper;
  vtkNew<vtkProjectedTetrahedraMapper> SortedPTMapper;
  vtkNew<vtkMPVOVisibilitySort> Sort;
  vtkNew<vtkPassThrough> Cells; ///< the input as it is, for the MPVO mapper
  bool PassesCellsThrough = false;
  bool InteractiveWithMapper = false;

private:
  vtkMPVOVolumeRepresentation(const vtkMPVOVolumeRepresentation&) = delete;
  void operator=(const vtkMPVOVolumeRepresentation&) = delete;
};

#endif
