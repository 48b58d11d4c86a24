/**
 * @class   vtkTetMeshVerifier
 * @brief   Checks that a tetrahedral vtkUnstructuredGrid is a conforming, positively oriented mesh.
 *
 * Wraps uvr::TetMeshVerifier: every triangle is shared by at most two tets lying on opposite
 * sides, no tet is inverted or flat, and, when the original (unsplit) dataset is given, the tets'
 * boundary is exactly the original's boundary triangulated by vtkCrackFreeTetrahedralize's rule
 * (faces used once by one 3D cell, each fanned from its smallest point id): a triangle used once
 * that is not on that boundary is a crack. Triangles are compared by point ids, so the tets must
 * number the original's points as the original does (the filter keeps them).
 *
 * Independently of the original, boundary triangles of the tets that lie exactly on another
 * boundary triangle with different point ids (a duplicated, unmerged seam) are counted as
 * CoincidentBoundaryTriangles: such a seam is consistent with an unmerged input, yet a crack.
 *
 * MergeCoincidentPoints compares through exactly coincident points (each mapped to the smallest id
 * at its position), for checking a MergePoints output against the unmerged original.
 */
#ifndef vtkTetMeshVerifier_h
#define vtkTetMeshVerifier_h

#include "uvrFiltersModule.h"
#include "vtkObject.h"

#include <string>

class vtkDataSet;
class vtkUnstructuredGrid;

class UVRFILTERS_EXPORT vtkTetMeshVerifier : public vtkObject
{
public:
  static vtkTetMeshVerifier* New();
  vtkTypeMacro(vtkTetMeshVerifier, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Map exactly coincident points to one id before comparing. Default off.
  vtkSetMacro(MergeCoincidentPoints, bool);
  vtkGetMacro(MergeCoincidentPoints, bool);
  vtkBooleanMacro(MergeCoincidentPoints, bool);
  ///@}

  /// Runs the checks; `original` is optional. Returns GetClean().
  bool Verify(vtkUnstructuredGrid* tets, vtkDataSet* original = nullptr);

  ///@{
  /// Figures of the last Verify().
  vtkGetMacro(NumberOfTets, vtkIdType);
  /// Cells that are not VTK_TETRA (ignored by the checks, but not clean).
  vtkGetMacro(NumberOfOtherCells, vtkIdType);
  /// Tets with a repeated or out-of-range point id.
  vtkGetMacro(InvalidTets, vtkIdType);
  vtkGetMacro(InteriorTriangles, vtkIdType);
  vtkGetMacro(BoundaryTriangles, vtkIdType);
  vtkGetMacro(NonManifoldTriangles, vtkIdType);
  /// Triangles used twice by tets on the same side (overlap).
  vtkGetMacro(SameSideTriangles, vtkIdType);
  /// Whether an original was given (the next three need one).
  vtkGetMacro(BoundaryGiven, bool);
  vtkGetMacro(OriginalBoundaryTriangles, vtkIdType);
  /// Triangles used once that are not on the original's boundary.
  vtkGetMacro(Cracks, vtkIdType);
  /// Original boundary triangles not used exactly once.
  vtkGetMacro(UncoveredBoundary, vtkIdType);
  /// Cracks + UncoveredBoundary.
  vtkGetMacro(BoundaryMismatch, vtkIdType);
  vtkGetMacro(InvertedTets, vtkIdType);
  vtkGetMacro(ZeroVolumeTets, vtkIdType);
  vtkGetMacro(CoincidentBoundaryTriangles, vtkIdType);
  vtkGetMacro(TotalVolume, double);
  vtkGetMacro(AbsoluteVolume, double);
  vtkGetMacro(Clean, bool);
  ///@}

  /// One line naming the counts and every non-zero problem.
  std::string GetSummary() { return this->Summary; }

protected:
  vtkTetMeshVerifier() = default;
  ~vtkTetMeshVerifier() override = default;

  bool MergeCoincidentPoints = false;

  vtkIdType NumberOfTets = 0;
  vtkIdType NumberOfOtherCells = 0;
  vtkIdType InvalidTets = 0;
  vtkIdType InteriorTriangles = 0;
  vtkIdType BoundaryTriangles = 0;
  vtkIdType NonManifoldTriangles = 0;
  vtkIdType SameSideTriangles = 0;
  bool BoundaryGiven = false;
  vtkIdType OriginalBoundaryTriangles = 0;
  vtkIdType Cracks = 0;
  vtkIdType UncoveredBoundary = 0;
  vtkIdType BoundaryMismatch = 0;
  vtkIdType InvertedTets = 0;
  vtkIdType ZeroVolumeTets = 0;
  vtkIdType CoincidentBoundaryTriangles = 0;
  double TotalVolume = 0.0;
  double AbsoluteVolume = 0.0;
  bool Clean = false;
  std::string Summary;

private:
  vtkTetMeshVerifier(const vtkTetMeshVerifier&) = delete;
  void operator=(const vtkTetMeshVerifier&) = delete;
};

#endif
