set(classes
  vtkCellWalkRayCaster
  vtkMarchedVolumeReference
  vtkMPVOVisibilitySort
  vtkVolumeImageComparison
  vtkVolumeImageRenderer)

vtk_module_add_module(UVR::Rendering
  CLASSES ${classes}
  SOURCES uvrVTKTransferFunction.cxx
  PRIVATE_HEADERS uvrVTKTransferFunction.h)
vtk_module_link(UVR::Rendering PRIVATE uvrKernels)
