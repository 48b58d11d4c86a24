/**
 * @class   vtkMPVOVisibilitySort
 * @brief   Back-to-front order of the tetrahedra of a mesh by Williams' MPVO (1992).
 *
 * A vtkVisibilitySort, so it plugs into VTK's own vtkProjectedTetrahedraMapper
 * (SetVisibilitySort) in place of vtkCellCenterDepthSort. For every interior
 * face the side of its plane the eye lies on says which of its two cells is
 * nearer; a topological sort of these relations gives an order that is exact
 * for convex, connected, acyclic meshes (Delaunay meshes from every viewpoint),
 * where sorting by cell centres is not. Non-convex meshes: see SortMode.
 *
 * Per mesh (only when the input, its points or its cells changed, by MTime):
 * the face adjacency and face planes are built (uvr::FaceAdjacency). Per frame
 * (InitTraversal): the eye in model coordinates (the camera position through
 * the inverse of ModelTransform; for a parallel camera the direction of
 * projection, transformed as a direction), the face tests and the per-tet
 * states in parallel (vtkSMPTools over tet ranges), in IMAGE_SPACE_EXACT the
 * boundary faces ray-tested by bands of pixel rows in parallel too, then the
 * topological sort: from both ends at once (two vtkSMPTools tasks per round)
 * in every mode but IMAGE_SPACE_EXACT, whose extra relations keep it serial.
 * FRONT_TO_BACK returns the same order reversed.
 *
 * Input: tetrahedra only (split other cells first, vtkDataSetTriangleFilter).
 * Any other cell is an error that names the cell, and no cells are returned.
 * Faces shared by more than two tets, and boundary faces that coincide with
 * another (unmerged duplicate points), are warned about once per mesh and
 * treated as boundary. Degenerate tets are accepted and ordered by depth.
 *
 * SortMode IMAGE_SPACE_EXACT (image-space exact ordering in the spirit of
 * Cook, Max, Silva and Williams' SXMPVO, 2004) is exact for acyclic
 * non-convex and disconnected meshes along every ray through a pixel centre of
 * a SampleResolution grid over the camera's view: the boundary faces are
 * ray-tested at those pixels and every exit of the mesh followed by a farther
 * entry adds a relation. Set SampleResolution to the viewport's size in pixels
 * (the camera's aspect is taken from it) for an order exact at the frame's
 * pixels. CountRayOrderViolations checks an order by brute force along those
 * rays, independently of the sort.
 */
#ifndef vtkMPVOVisibilitySort_h
#define vtkMPVOVisibilitySort_h

#include "uvrRenderingModule.h"
#include "vtkVisibilitySort.h"

#include <memory>

class vtkIdTypeArray;
class vtkUnstructuredGrid;

class UVRRENDERING_EXPORT vtkMPVOVisibilitySort : public vtkVisibilitySort
{
public:
  static vtkMPVOVisibilitySort* New();
  vtkTypeMacro(vtkMPVOVisibilitySort, vtkVisibilitySort);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SortModes
  {
    MPVO = 0,                  ///< plain MPVO: relations across interior faces only
    MPVONC = 1,                ///< boundary sources released farthest first (Williams' MPVONC)
    MPVONC_DEFER_BOUNDARY = 2, ///< every boundary cell that becomes ready, by depth (slower)
    IMAGE_SPACE_EXACT = 3      ///< MPVONC plus boundary relations at the sample rays (exact there)
  };

  ///@{
  /**
   * How cells that no interior face orders are seeded. Non-convex or
   * disconnected meshes need more than MPVO: MPVONC (the default) separates
   * disconnected parts, MPVONC_DEFER_BOUNDARY also helps connected non-convex
   * meshes (a U seen across its gap) at about twice the sort time. None of the
   * three is exact for non-convex meshes; IMAGE_SPACE_EXACT is, at the rays of
   * the SampleResolution grid, for the cost of ray-testing the boundary faces.
   * All but IMAGE_SPACE_EXACT sort from the back and from the front at once,
   * on two vtkSMPTools threads, in rounds that make the order the same whatever
   * the threads' timing and number.
   */
  vtkSetClampMacro(SortMode, int, MPVO, IMAGE_SPACE_EXACT);
  vtkGetMacro(SortMode, int);
  void SetSortModeToMPVO() { this->SetSortMode(MPVO); }
  void SetSortModeToMPVONC() { this->SetSortMode(MPVONC); }
  void SetSortModeToMPVONCDeferBoundary() { this->SetSortMode(MPVONC_DEFER_BOUNDARY); }
  void SetSortModeToImageSpaceExact() { this->SetSortMode(IMAGE_SPACE_EXACT); }
  const char* GetSortModeAsString()
  {
    return vtkMPVOVisibilitySort::GetSortModeName(this->SortMode);
  }
  /// The name of a sort mode value (MPVO, MPVONC, MPVONC_DEFER_BOUNDARY, IMAGE_SPACE_EXACT), the
  /// one spelling vtkMPVOProjectedTetrahedraMapper's PrintSelf uses too; "unknown" for another
  /// value.
  static const char* GetSortModeName(int mode);
  ///@}

  ///@{
  /**
   * The sample grid of IMAGE_SPACE_EXACT and of CountRayOrderViolations, in
   * pixels over the camera's view (default 512 x 512; a mapper should set its
   * viewport size). Its aspect ratio is the one the camera projection is
   * computed with. Each component at least 1.
   */
  vtkSetVector2Macro(SampleResolution, int);
  vtkGetVector2Macro(SampleResolution, int);
  ///@}

  /**
   * Of the last InitTraversal in IMAGE_SPACE_EXACT: the distinct relations
   * between cells seen across empty space at the sample rays (0 for a convex
   * mesh, and in the other modes).
   */
  vtkGetMacro(NumberOfExtraRelations, vtkIdType);

  void InitTraversal() override;
  vtkIdTypeArray* GetNextCells() override;

  ///@{
  /**
   * Of the last InitTraversal: cells placed although they still waited on
   * another (cycles; 0 on an acyclic mesh), and interior faces seen edge-on
   * (no relation across them).
   */
  vtkGetMacro(NumberOfCycleBreaks, vtkIdType);
  vtkGetMacro(NumberOfEdgeOnFaces, vtkIdType);
  ///@}

  /**
   * Seconds the last InitTraversal spent sorting (eye, face tests, topological
   * sort), not counting an adjacency build. Named after the property although
   * the superclass has a time stamp of that name.
   */
  double GetLastSortTime() { return this->SortSeconds; }

  /// Seconds the last InitTraversal spent building the face adjacency (0 when it was cached).
  vtkGetMacro(AdjacencyBuildTime, double);

  ///@{
  /**
   * Of the current mesh (after an InitTraversal): bytes held by the face
   * adjacency, not counting the copy of points and tets (24 bytes per point,
   * 32 per tet) and the per-frame scratch (about 16 bytes per tet); distinct
   * faces used by more than two tets; boundary faces that coincide with
   * another boundary face.
   */
  vtkGetMacro(AdjacencyMemorySize, vtkIdType);
  vtkGetMacro(NumberOfNonManifoldFaces, vtkIdType);
  vtkGetMacro(NumberOfDuplicateBoundaryFaces, vtkIdType);
  ///@}

  /**
   * Interior faces whose two cells the last computed order has the wrong way
   * round for the last eye (0 for an exact sort of an acyclic mesh; at most
   * about the number of cycle breaks otherwise). -1 without a valid sort.
   */
  vtkIdType CountOrderViolations();

  /**
   * The same count for any back-to-front order of the cells of a tetrahedral
   * grid (for example one drained from vtkCellCenterDepthSort), with `eye` the
   * eye position in the grid's coordinates, or for parallel true the direction
   * of projection. Faces with a cell missing from `order` count too. Builds the
   * adjacency on every call. -1 for bad input.
   */
  static vtkIdType CountOrderViolationsOf(
    vtkUnstructuredGrid* grid, vtkIdTypeArray* order, const double eye[3], bool parallel);

  /**
   * Brute-force ray check of the last computed order, independent of the sort
   * (uvrVisibilityOrderCheck.h): along the rays through a columns x rows grid
   * of pixel centres spread over the SampleResolution grid of the last view
   * (so rays the exact mode samples), every tet a ray meets is found by
   * testing them all; pairs of consecutive hits whose farther cell is not
   * drawn first count. Returns that count, -1 without a valid order; the rays'
   * pairs and hits go to GetRayCheckPairs and GetRayCheckHits.
   */
  vtkIdType CountRayOrderViolations(int columns, int rows);
  vtkGetMacro(RayCheckPairs, vtkIdType);
  vtkGetMacro(RayCheckHits, vtkIdType);

  /// Threads vtkSMPTools had for the last InitTraversal() (every core by default: see
  /// vtkVolumeRayCaster).
  vtkGetMacro(LastNumberOfThreads, int);

protected:
  vtkMPVOVisibilitySort();
  ~vtkMPVOVisibilitySort() override;

  bool UpdateMesh();
  bool ComputeSampleView();
  void SortOnCores();

  int SortMode = MPVONC;
  vtkIdType NumberOfCycleBreaks = 0;
  vtkIdType NumberOfEdgeOnFaces = 0;
  double SortSeconds = 0.0;
  double AdjacencyBuildTime = 0.0;
  vtkIdType AdjacencyMemorySize = 0;
  vtkIdType NumberOfNonManifoldFaces = 0;
  vtkIdType NumberOfDuplicateBoundaryFaces = 0;
  int SampleResolution[2] = { 512, 512 };
  vtkIdType NumberOfExtraRelations = 0;
  vtkIdType RayCheckPairs = 0;
  vtkIdType RayCheckHits = 0;
  int LastNumberOfThreads = 1;

private:
  vtkMPVOVisibilitySort(const vtkMPVOVisibilitySort&) = delete;
  void operator=(const vtkMPVOVisibilitySort&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
