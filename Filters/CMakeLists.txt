set(classes
  vtkCrackFreeTetrahedralize
  vtkTetMeshVerifier
  vtkTornadoSource)

vtk_module_add_module(UVR::Filters
  CLASSES ${classes})
vtk_module_link(UVR::Filters PRIVATE uvrKernels)
