// uvrVTKTransferFunction: a vtkVolumeProperty's colour and opacity functions as the kernels'
// piecewise-linear uvr::TransferFunction. Private to UVR::Rendering (it knows VTK and the kernels).
#ifndef uvrVTKTransferFunction_h
#define uvrVTKTransferFunction_h

#include "uvrTransferFunction.h"

class vtkVolumeProperty;

namespace uvr
{
/// Nodes at the union of both functions' nodes, tau = opacity / ScalarOpacityUnitDistance.
/// The result is exact where VTK's functions are piecewise linear (RGB colour space, midpoint 0.5,
/// sharpness 0 everywhere, ParaView's and VTK's defaults); otherwise each interval is sampled at
/// kNonLinearSamples points, which is an approximation. Returns false for a property without
/// colour or opacity functions.
bool ConvertTransferFunction(
  vtkVolumeProperty* property, TransferFunction& out, bool* approximated = nullptr);

constexpr int kNonLinearSamples = 64;
}

#endif
