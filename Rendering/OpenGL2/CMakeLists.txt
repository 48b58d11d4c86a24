# The programs' sources live as .glsl files, turned into C strings at build time.
set(shaders
  uvrTetFS
  uvrTetGS
  uvrTetVS)
set(shader_sources)
set(shader_headers)
foreach (shader IN LISTS shaders)
  vtk_encode_string(
    INPUT         "Shaders/${shader}.glsl"
    HEADER_OUTPUT header
    SOURCE_OUTPUT source)
  list(APPEND shader_sources "${source}")
  list(APPEND shader_headers "${header}")
endforeach ()

vtk_module_add_module(UVR::RenderingOpenGL2
  CLASSES vtkMPVOProjectedTetrahedraMapper
  SOURCES uvrOpenGLTetDrawer.cxx uvrOpenGLVolumeCompositor.cxx ${shader_sources}
  PRIVATE_HEADERS uvrOpenGLTetDrawer.h uvrOpenGLVolumeCompositor.h uvrOpenGLVolumeFrame.h ${shader_headers})
# The kernels' headers only: their code is linked into UVR::Rendering, which exports it.
vtk_module_link(UVR::RenderingOpenGL2 PRIVATE uvrRenderingKernelHeaders)
