set(classes
  vtkCellWalkRayCaster
  vtkMarchedVolumeReference
  vtkMPVOProjectedTetrahedraMapper
  vtkMPVOVisibilitySort
  vtkVolumeImageComparison
  vtkVolumeImageRenderer)

vtk_module_add_module(UVR::Rendering
  CLASSES ${classes}
  SOURCES uvrVTKScalars.cxx uvrVTKTetMesh.cxx uvrVTKTransferFunction.cxx
  PRIVATE_HEADERS uvrVTKScalars.h uvrVTKTetMesh.h uvrVTKTransferFunction.h)
vtk_module_link(UVR::Rendering PRIVATE uvrRenderingKernels)
