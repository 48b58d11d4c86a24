// uvrVTKScalars: the one place a VTK array becomes the scalar UVR renders, for every backend (the
// mapper's OpenGL and CPU paths, vtkCellWalkRayCaster, vtkMarchedVolumeReference). Private to
// UVR::Rendering.
#ifndef uvrVTKScalars_h
#define uvrVTKScalars_h

#include "vtkType.h"

#include <vector>

class vtkDataArray;

namespace uvr
{
/// Tuple `id`'s scalar: component `component` (>= 0), or for -1 the magnitude of a tuple of more
/// than one component. A one-component array gives its (signed) value for -1 too, as VTK's colour
/// mapping treats a one-component array in magnitude mode.
double ScalarAt(vtkDataArray* scalars, vtkIdType id, int component);

/// The finite range of ScalarAt over the array's tuples (VTK's GetFiniteRange of that component,
/// or of the magnitude); [0, 1] when no value is finite.
void FiniteScalarRange(vtkDataArray* scalars, int component, double range[2]);

/// ScalarAt for tuples [0, count), into `out` (resized).
void ConvertScalars(
  vtkDataArray* scalars, vtkIdType count, int component, std::vector<double>& out);
}

#endif
