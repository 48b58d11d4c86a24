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
 * projection, transformed as a direction), the face tests in parallel
 * (vtkSMPTools over face ranges), then the serial topological sort.
 * FRONT_TO_BACK returns the same order reversed.
 *
 * Input: tetrahedra only (split other cells first, vtkDataSetTriangleFilter).
 * Any other cell is an error that names the cell, and no cells are returned.
 * Faces shared by more than two tets, and boundary faces that coincide with
 * another (unmerged duplicate points), are warned about once per mesh and
 * treated as boundary. Degenerate tets are accepted and ordered by depth.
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
    MPVO = 0,                 ///< plain MPVO: relations across interior faces only
    MPVONC = 1,               ///< boundary sources released farthest first (Williams' MPVONC)
    MPVONC_DEFER_BOUNDARY = 2 ///< every boundary cell that becomes ready, by depth (slower)
  };

  ///@{
  /**
   * How cells that no interior face orders are seeded. Non-convex or
   * disconnected meshes need more than MPVO: MPVONC (the default) separates
   * disconnected parts, MPVONC_DEFER_BOUNDARY also helps connected non-convex
   * meshes (a U seen across its gap) at about twice the sort time. None of the
   * three is exact for non-convex meshes.
   */
  vtkSetClampMacro(SortMode, int, MPVO, MPVONC_DEFER_BOUNDARY);
  vtkGetMacro(SortMode, int);
  void SetSortModeToMPVO() { this->SetSortMode(MPVO); }
  void SetSortModeToMPVONC() { this->SetSortMode(MPVONC); }
  void SetSortModeToMPVONCDeferBoundary() { this->SetSortMode(MPVONC_DEFER_BOUNDARY); }
  const char* GetSortModeAsString();
  ///@}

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
   * 32 per tet) and the per-frame scratch (about 12 bytes per tet); distinct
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

protected:
  vtkMPVOVisibilitySort();
  ~vtkMPVOVisibilitySort() override;

  bool UpdateMesh();
  bool ComputeViewPoint(double viewPoint[3], bool& parallel);

  int SortMode = MPVONC;
  vtkIdType NumberOfCycleBreaks = 0;
  vtkIdType NumberOfEdgeOnFaces = 0;
  double SortSeconds = 0.0;
  double AdjacencyBuildTime = 0.0;
  vtkIdType AdjacencyMemorySize = 0;
  vtkIdType NumberOfNonManifoldFaces = 0;
  vtkIdType NumberOfDuplicateBoundaryFaces = 0;

private:
  vtkMPVOVisibilitySort(const vtkMPVOVisibilitySort&) = delete;
  void operator=(const vtkMPVOVisibilitySort&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
