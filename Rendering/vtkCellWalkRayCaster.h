/**
 * @class   vtkCellWalkRayCaster
 * @brief   Exact CPU ray casting of a tetrahedral mesh by walking cell to cell (Garrity 1990).
 *
 * Every pixel's ray enters the mesh through its boundary faces, all of them in
 * depth order, so rays that leave and re-enter a non-convex mesh are exact; it
 * then walks through shared faces (robust sidedness tests with a consistent
 * tie rule: rays exactly through vertices and edges neither stop nor skip
 * cells) and integrates each segment exactly for a scalar linear in the tet
 * and VTK's piecewise-linear transfer functions (split at the control points,
 * Moreland and Angel's Psi in closed form). Same optical model as VTK's ray
 * caster: attenuation = opacity / ScalarOpacityUnitDistance. Rays start at the
 * near plane, so a camera inside the volume works; rays end at OpaqueDistance
 * (see vtkVolumeRayCaster) where opaque geometry stops them. Threads:
 * vtkSMPTools over 16x16 tiles. No OpenGL and no display.
 *
 * Input: a vtkUnstructuredGrid with point scalars or cell scalars (constant in each cell).
 * Tetrahedra are walked as above (the scalar is linear in each). Voxels, hexahedra, wedges and
 * pyramids, mixed with tetrahedra or not, are walked as they are (uvrNativeCellWalk.h), with
 * their own interpolation (VTK's isoparametric functions, trilinear in a hexahedron): quadrilateral
 * faces are bilinear patches, and the scalar along each cell segment is followed piecewise
 * linearly to within NativeTolerance of the scalar range before the exact integration. Other
 * cells (polyhedra, higher-order cells), SplitCells, and shading or gradient opacity on such a
 * mesh (the native walk does not shade) use the crack-free split into tetrahedra
 * (vtkCrackFreeTetrahedralize), kept until the cells change. The face adjacency is built once per
 * mesh and kept until the input changes.
 */
#ifndef vtkCellWalkRayCaster_h
#define vtkCellWalkRayCaster_h

#include "uvrRenderingModule.h"
#include "vtkVolumeRayCaster.h"

#include <memory>

class UVRRENDERING_EXPORT vtkCellWalkRayCaster : public vtkVolumeRayCaster
{
public:
  static vtkCellWalkRayCaster* New();
  vtkTypeMacro(vtkCellWalkRayCaster, vtkVolumeRayCaster);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum IntegrationModes
  {
    EXACT = 0,   ///< split at the transfer function's nodes, exact per piece
    AVERAGED = 1 ///< the classic model: mean colour and attenuation of the segment's ends
  };

  ///@{
  /// How each segment is integrated. Default EXACT.
  vtkSetClampMacro(IntegrationMode, int, EXACT, AVERAGED);
  vtkGetMacro(IntegrationMode, int);
  ///@}

  ///@{
  /// A ray stops once its opacity reaches this. Default 0.995.
  vtkSetClampMacro(TerminationOpacity, double, 0.0, 1.0);
  vtkGetMacro(TerminationOpacity, double);
  ///@}

  ///@{
  /// Counts of the last Render(): rays cast, tets walked, walks that found no exit (0 on a valid
  /// mesh) and walks cut by the step limit (0 on a valid mesh).
  vtkGetMacro(NumberOfRays, vtkIdType);
  vtkGetMacro(NumberOfSteps, vtkIdType);
  vtkGetMacro(NumberOfDeadEnds, vtkIdType);
  vtkGetMacro(NumberOfGuardHits, vtkIdType);
  ///@}

  /// Seconds the last Render() spent building the face adjacency (0 when it was cached).
  vtkGetMacro(AdjacencyBuildTime, double);

  ///@{
  /// Split every cell that is not a tetrahedron into tetrahedra (the crack-free split) instead of
  /// walking voxels, hexahedra, wedges and pyramids as they are: the piecewise-linear
  /// approximation of the field, for comparison. Default off.
  vtkSetMacro(SplitCells, bool);
  vtkGetMacro(SplitCells, bool);
  vtkBooleanMacro(SplitCells, bool);
  ///@}

  ///@{
  /// The native walk's tolerance, a fraction of the scalar range: each cell segment is cut into
  /// the fewest equal chords that stay this close to the cell's interpolant along the ray (a bound
  /// in affine cells and pyramids on a parallelogram; see uvrNativeCellWalk.h). Default 1e-3.
  vtkSetClampMacro(NativeTolerance, double, 1e-9, 1.0);
  vtkGetMacro(NativeTolerance, double);
  ///@}

  /// Whether the last Render() walked the input's own cells (true) or tetrahedra.
  vtkGetMacro(LastRenderNative, bool);
  /// Bytes of the last Render()'s walk state: the native walk's packed cells, points, neighbours
  /// and bins; or the tetrahedral walk's packed tets and points, its mesh, face adjacency and
  /// bins, and the split when the input was split.
  vtkGetMacro(WalkMemorySize, vtkIdType);

protected:
  vtkCellWalkRayCaster();
  ~vtkCellWalkRayCaster() override;

  bool RenderImage(vtkDataArray* scalars, bool cellScalars, float* rgb, float* alpha) override;

  int IntegrationMode = EXACT;
  double TerminationOpacity = 0.995;
  vtkIdType NumberOfRays = 0;
  vtkIdType NumberOfSteps = 0;
  vtkIdType NumberOfDeadEnds = 0;
  vtkIdType NumberOfGuardHits = 0;
  double AdjacencyBuildTime = 0.0;
  bool SplitCells = false;
  double NativeTolerance = 1e-3;
  bool LastRenderNative = false;
  vtkIdType WalkMemorySize = 0;

private:
  vtkCellWalkRayCaster(const vtkCellWalkRayCaster&) = delete;
  void operator=(const vtkCellWalkRayCaster&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif
