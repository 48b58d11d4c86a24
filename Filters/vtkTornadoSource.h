/**
 * @class   vtkTornadoSource
 * @brief   The bundled default dataset: Crawfis's analytic tornado on a tetrahedral mesh.
 *
 * Samples the magnitude of Roger Crawfis's analytic tornado velocity field (a
 * vortex whose core meanders with height) on a regular grid of the unit cube
 * and splits every grid cube into six tetrahedra sharing its main diagonal, so
 * the mesh is conforming and needs no file. The point scalar array is named
 * "VelocityMagnitude"; "Velocity" holds the vector.
 *
 * Resolution is the number of cubes along each axis: the default 6 gives
 * 1,296 tetrahedra; 60 gives 1.3M. Time moves the core as in the original.
 */
#ifndef vtkTornadoSource_h
#define vtkTornadoSource_h

#include "uvrFiltersModule.h"
#include "vtkUnstructuredGridAlgorithm.h"

class UVRFILTERS_EXPORT vtkTornadoSource : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTornadoSource* New();
  vtkTypeMacro(vtkTornadoSource, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Cubes along each axis; each cube becomes six tetrahedra. Default 6.
  vtkSetClampMacro(Resolution, int, 1, 512);
  vtkGetMacro(Resolution, int);
  ///@}

  ///@{
  /// The tornado's time parameter, which moves its core. Default 0.
  vtkSetMacro(Time, double);
  vtkGetMacro(Time, double);
  ///@}

  /// The tornado velocity at a point of the unit cube, for tests and callers.
  static void EvaluateVelocity(const double x[3], double time, double velocity[3]);

protected:
  vtkTornadoSource();
  ~vtkTornadoSource() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Resolution = 6;
  double Time = 0.0;

private:
  vtkTornadoSource(const vtkTornadoSource&) = delete;
  void operator=(const vtkTornadoSource&) = delete;
};

#endif
