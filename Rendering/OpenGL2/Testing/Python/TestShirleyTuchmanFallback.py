"""vtkMPVOProjectedTetrahedraMapper's SHIRLEY_TUCHMAN projection on a context whose shaders have no
doubles: the mapper warns once and draws with BACK_FACES, the same picture.

Mesa is told to hide GL_ARB_gpu_shader_fp64 (MESA_EXTENSION_OVERRIDE, read when the context is
made; the tests run on Mesa's llvmpipe). SPX in the standard scene, OPENGL backend, 128x128:
- SHIRLEY_TUCHMAN asked for: exactly one warning naming the missing extension, no error,
  GetLastProjectionMethod() is BACK_FACES, and the picture reaches 50 dB against the marched
  reference, over two frames (the warning is not repeated).
"""
import os

os.environ["MESA_EXTENSION_OVERRIDE"] = "-GL_ARB_gpu_shader_fp64"

import uvrtesting as T
import uvr
from uvr import data, scene

BAR = 50.0
M = uvr.vtkMPVOProjectedTetrahedraMapper


class TestShirleyTuchmanFallback(T.TestCase):
    def test_shirley_tuchman_without_doubles(self):
        grid, name, association = data.load(T.data("SPX.vtu"))
        camera = scene.standard_camera(grid.GetBounds())
        prop = scene.standard_property(grid, "two-point", name=name)
        reference = scene.reference(grid, prop, camera, array=name)

        mapper = M()
        mapper.SetBackendToOpenGL()
        mapper.SetProjectionMethodToShirleyTuchman()
        messages = T.Messages(mapper)
        window = scene.Window(grid, mapper, prop, array=name, association=association)
        window.render(camera)
        first = window.image()
        window.render(scene.standard_camera(grid.GetBounds(), 100.0, -10.0))
        window.close()
        renderer = mapper.GetOpenGLRenderer()
        T.check("llvmpipe" in renderer or "Mesa" in renderer or "softpipe" in renderer,
                "the context is Mesa's (%s), which honours MESA_EXTENSION_OVERRIDE" % renderer)
        value = scene.psnr(reference, first)
        T.figure("SPX, SHIRLEY_TUCHMAN without doubles (drawn by BACK_FACES): PSNR (dB)", value)
        T.check(len(messages.warnings) == 1 and "GL_ARB_gpu_shader_fp64" in messages.warnings[0],
                "one warning naming the missing extension (%d: %s)" % (len(messages.warnings), messages.warnings[:1]))
        T.check(not messages.errors, "no error (%s)" % messages.errors[:1])
        T.check(mapper.GetLastProjectionMethod() == M.BACK_FACES and mapper.GetProjectionMethod() == M.SHIRLEY_TUCHMAN,
                "drew with BACK_FACES (last %d), SHIRLEY_TUCHMAN still asked for (%d)"
                % (mapper.GetLastProjectionMethod(), mapper.GetProjectionMethod()))
        T.check(value >= BAR, "the fallback's picture: %.1f dB >= %.0f" % (value, BAR))


if __name__ == "__main__":
    T.main()
