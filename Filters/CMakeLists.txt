set(classes
  vtkCrackFreeTetrahedralize
  vtkTetMeshVerifier
  vtkTornadoSource)

vtk_module_add_module(UVR::Filters
  CLASSES ${classes}
  SOURCES uvrSMPScope.cxx
  HEADERS uvrSMPScope.h)
vtk_module_link(UVR::Filters PRIVATE uvrFilterKernels)
