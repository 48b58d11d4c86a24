set(classes
  vtkCellWalkRayCaster
  vtkMarchedVolumeReference
  vtkMPVOVisibilitySort
  vtkVolumeImageComparison
  vtkVolumeRayCaster)

# uvrVTK*: one adapter per idea between VTK's objects and the kernels (the volume input, the cell
# walk's set-up, scalars, transfer functions, the mesh cache), shared with UVR::RenderingOpenGL2
# in the build tree; not installed (they include the kernels' headers).
set(adapters
  uvrVTKBlend
  uvrVTKCellWalk
  uvrVTKScalars
  uvrVTKShading
  uvrVTKTetMesh
  uvrVTKSampleView
  uvrVTKTransferFunction
  uvrVTKVisibilityOrder
  uvrVTKVolumeInput)
set(adapter_sources ${adapters})
list(TRANSFORM adapter_sources APPEND ".cxx")
set(adapter_headers ${adapters})
list(TRANSFORM adapter_headers APPEND ".h")

vtk_module_add_module(UVR::Rendering
  CLASSES ${classes}
  SOURCES ${adapter_sources}
  PRIVATE_HEADERS ${adapter_headers})
vtk_module_link(UVR::Rendering PRIVATE uvrRenderingKernels)
