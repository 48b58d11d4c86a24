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
 * Input: a vtkUnstructuredGrid of tetrahedra (split other cells first) with
 * point scalars (linear in each tet) or cell scalars (constant in each tet). The face adjacency
 * is built once per mesh and kept until the input changes.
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

private:
  vtkCellWalkRayCaster(const vtkCellWalkRayCaster&) = delete;
  void operator=(const vtkCellWalkRayCaster&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Impl;
};

#endif
