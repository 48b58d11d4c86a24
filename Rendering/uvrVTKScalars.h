// uvrVTKScalars: the one place a VTK array becomes the scalar UVR renders, for every backend (the
// mapper's OpenGL and CPU paths, vtkCellWalkRayCaster, vtkMarchedVolumeReference). Private to
// UVR::Rendering.
#ifndef uvrVTKScalars_h
#define uvrVTKScalars_h

#include "vtkType.h"

#include <vector>

class vtkDataArray;
class vtkVolumeProperty;

namespace uvr
{
/// Tuple `id`'s scalar: component `component` (>= 0), or for -1 the magnitude of a tuple of more
/// than one component. A one-component array gives its (signed) value for -1 too, as VTK's colour
/// mapping treats a one-component array in magnitude mode.
double ScalarAt(vtkDataArray* scalars, vtkIdType id, int component);

/// The component value that follows the volume property's colour transfer function, as VTK's
/// projected-tetrahedra mapper and ParaView's "Color By" choose it.
constexpr int kComponentFromTransferFunction = -2;

/// The component to render: `requested` when it is one (>= 0, or -1 for the magnitude); for
/// kComponentFromTransferFunction the colour transfer function's choice (vtkScalarsToColors
/// VectorMode MAGNITUDE: -1, else its VectorComponent; 0 without one).
int EffectiveComponent(int requested, vtkVolumeProperty* property);

/// The finite range of ScalarAt over the array's tuples (VTK's GetFiniteRange of that component,
/// or of the magnitude); [0, 1] when no value is finite.
void FiniteScalarRange(vtkDataArray* scalars, int component, double range[2]);

/// ScalarAt for tuples [0, count), into `out` (resized).
void ConvertScalars(
  vtkDataArray* scalars, vtkIdType count, int component, std::vector<double>& out);
}

#endif
