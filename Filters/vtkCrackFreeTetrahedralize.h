/**
 * @class   vtkCrackFreeTetrahedralize
 * @brief   Splits every 3D cell of any vtkDataSet into positively oriented tetrahedra,
 * conformingly.
 *
 * Two neighbours always split their shared face identically: every polygon face is triangulated
 * as a fan from its smallest global point id (Dompierre et al. 1999), and each cell's interior is
 * then split by uvr::CellSplitter's tables, so the output has no cracks and no T-junctions.
 *
 * Cells:
 *  - tetrahedra pass through, reoriented to positive volume;
 *  - voxels, hexahedra, wedges, pyramids, pentagonal and hexagonal prisms: uvr::CellSplitter
 *    (a Steiner point at the centroid where no split without one exists); cells whose split would
 *    overlap (self-intersecting, non-convex) fall back to TetGen on their triangulated faces
 *    (uvr::PolyhedronTetrahedralizer); when that fails too, the least bad table split is kept,
 *    counted and reported in one warning with the first cell ids;
 *  - VTK_POLYHEDRON (vtkUnstructuredGrid face streams): up to 12 nodes and 24 face triangles the
 *    table's cone split is tried first, otherwise TetGen; when TetGen fails, a cone from the
 *    centroid (counted as failed);
 *  - VTK_QUADRATIC_TETRA (and 10-node Lagrange tets): 8 linear tets through all 10 nodes; the
 *    inner octahedron is cut along the diagonal holding the smallest global id (the next one when
 *    that gives inverted tets), so the result depends only on the ids;
 *  - other quadratic, Lagrange and Bezier 3D cells: their corner nodes only, as the linear cell of
 *    that shape (curvature is lost; conforming with neighbours of the same kind);
 *  - 0D, 1D and 2D cells are dropped and counted; unsupported 3D cells are counted as failed.
 * Structured inputs (vtkImageData, vtkRectilinearGrid, vtkStructuredGrid) take a fast path: every
 * grid cube becomes the 6 tets around its diagonal from point (i,j,k), which is exactly what the
 * smallest-id rule gives for lexicographic point ids (so it conforms with the general path); cubes
 * that are distorted or degenerate go through uvr::CellSplitter like any hexahedron.
 *
 * Output: the input's points (same ids) followed by the Steiner points; point data passed, and
 * interpolated at Steiner points; cell data copied to every tet of a cell; "vtkOriginalCellIds"
 * gives each tet's input cell. Mirrored cells (all tets negative) are reoriented and counted;
 * zero-volume tets are dropped and counted. Threads: vtkSMPTools over blocks of cells whose results
 * are concatenated in block order, so the output is the same for any number of threads.
 *
 * MergePoints first maps coincident points (within MergeTolerance) to the smallest such id, so a
 * duplicated seam (O-grids, blocks glued without merging) becomes interior; duplicates stay in the
 * output as unused points, so point ids and point data are unchanged. Without it, exactly
 * coincident points are still identified where two of them belong to one cell (collapsed edges and
 * faces, e.g. the singular line of a structured grid): the collapsed cell then splits into tets
 * without zero-volume slivers, whose removal would leave two coincident faces unconnected. Without
 * merging, the number of boundary faces that coincide with another boundary face through duplicated
 * points (cracks at seams) is reported: NumberOfCoincidentBoundaryFaces.
 *
 * Verify() (and vtkTetMeshVerifier) checks a result with uvr::TetMeshVerifier.
 */
#ifndef vtkCrackFreeTetrahedralize_h
#define vtkCrackFreeTetrahedralize_h

#include "uvrFiltersModule.h"
#include "vtkUnstructuredGridAlgorithm.h"

#include <string>

class vtkDataSet;
class vtkUnstructuredGrid;

class UVRFILTERS_EXPORT vtkCrackFreeTetrahedralize : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkCrackFreeTetrahedralize* New();
  vtkTypeMacro(vtkCrackFreeTetrahedralize, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Merge coincident points before splitting. Default off.
  vtkSetMacro(MergePoints, bool);
  vtkGetMacro(MergePoints, bool);
  vtkBooleanMacro(MergePoints, bool);
  ///@}

  ///@{
  /// Absolute distance under which MergePoints merges; 0 (default) merges exactly equal points.
  vtkSetClampMacro(MergeTolerance, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MergeTolerance, double);
  ///@}

  ///@{
  /// Count coincident boundary faces when not merging (a face pass, only when duplicated points
  /// exist). Default on.
  vtkSetMacro(ReportCoincidentFaces, bool);
  vtkGetMacro(ReportCoincidentFaces, bool);
  vtkBooleanMacro(ReportCoincidentFaces, bool);
  ///@}

  ///@{
  /// Let TetGen retry the cells whose table split is self-intersecting. Default on.
  vtkSetMacro(UseTetGenFallback, bool);
  vtkGetMacro(UseTetGenFallback, bool);
  vtkBooleanMacro(UseTetGenFallback, bool);
  ///@}

  ///@{
  /// Figures of the last execution.
  vtkGetMacro(NumberOfInputCells, vtkIdType);
  vtkGetMacro(NumberOfOutputTets, vtkIdType);
  /// Tets whose vertex order was negative and got reoriented.
  vtkGetMacro(NumberOfInvertedTetsFixed, vtkIdType);
  /// Cells whose every tet was negative (mirrored node order), reoriented.
  vtkGetMacro(NumberOfMirroredCells, vtkIdType);
  vtkGetMacro(NumberOfZeroVolumeTetsDropped, vtkIdType);
  vtkGetMacro(NumberOfSteinerPoints, vtkIdType);
  /// Cells retried by TetGen (self-intersecting split, or polyhedra beyond the table's reach).
  vtkGetMacro(NumberOfFallbackCells, vtkIdType);
  /// Cells with no valid split: the best one was kept (may overlap), or the cell was unsupported.
  vtkGetMacro(NumberOfFailedCells, vtkIdType);
  /// 0D, 1D and 2D cells left out.
  vtkGetMacro(NumberOfDroppedCells, vtkIdType);
  /// Points mapped onto another one by MergePoints.
  vtkGetMacro(NumberOfMergedPoints, vtkIdType);
  /// Points with exactly the coordinates of another (counted when not merging).
  vtkGetMacro(NumberOfDuplicatePoints, vtkIdType);
  /// Duplicate points identified because two of them belong to one (collapsed) cell; done
  /// whether or not MergePoints is on, so degenerate cells split without slivers or cracks.
  vtkGetMacro(NumberOfCollapsedPoints, vtkIdType);
  /// Boundary faces lying exactly on another boundary face (a crack at a duplicated seam).
  vtkGetMacro(NumberOfCoincidentBoundaryFaces, vtkIdType);
  ///@}

  /// One-line summary of the figures above.
  std::string GetReport();

  /// Checks `tets` with vtkTetMeshVerifier against `original` (optional, the input of the split:
  /// same point ids) and returns its one-line summary.
  static std::string Verify(vtkUnstructuredGrid* tets, vtkDataSet* original = nullptr);

protected:
  vtkCrackFreeTetrahedralize();
  ~vtkCrackFreeTetrahedralize() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int Split(vtkInformationVector** inputVector, vtkInformationVector* outputVector);

  bool MergePoints = false;
  double MergeTolerance = 0.0;
  bool ReportCoincidentFaces = true;
  bool UseTetGenFallback = true;

  vtkIdType NumberOfInputCells = 0;
  vtkIdType NumberOfOutputTets = 0;
  vtkIdType NumberOfInvertedTetsFixed = 0;
  vtkIdType NumberOfMirroredCells = 0;
  vtkIdType NumberOfZeroVolumeTetsDropped = 0;
  vtkIdType NumberOfSteinerPoints = 0;
  vtkIdType NumberOfFallbackCells = 0;
  vtkIdType NumberOfFailedCells = 0;
  vtkIdType NumberOfDroppedCells = 0;
  vtkIdType NumberOfMergedPoints = 0;
  vtkIdType NumberOfDuplicatePoints = 0;
  vtkIdType NumberOfCollapsedPoints = 0;
  vtkIdType NumberOfCoincidentBoundaryFaces = 0;

private:
  vtkCrackFreeTetrahedralize(const vtkCrackFreeTetrahedralize&) = delete;
  void operator=(const vtkCrackFreeTetrahedralize&) = delete;
};

#endif
