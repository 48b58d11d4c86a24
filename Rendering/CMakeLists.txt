set(classes
  vtkMarchedVolumeReference
  vtkVolumeImageComparison)

vtk_module_add_module(UVR::Rendering
  CLASSES ${classes})
vtk_module_link(UVR::Rendering PRIVATE uvrKernels)
