"""vtkMPVOProjectedTetrahedraMapper's backends: OPENGL (projected tetrahedra), CPU (the cell-walk ray
caster, composited as a texture) and AUTO.

1. AUTO takes CPU on a software OpenGL (llvmpipe, softpipe, swrast) and OPENGL otherwise, judged
   from the context's GL_RENDERER (checked against the render window's own capability report);
   a backend set explicitly is used as it is; GetLastBackend says which drew.
2. SPX in the standard scene (two-point and five-point opacity, 128x128): both backends reach
   50 dB against the marched reference, over the covered pixels.
3. A volume matrix (rotation, translation, non-uniform scale) on SPX: both backends against the
   reference of the mesh transformed by the same matrix, 50 dB.
4. Hexahedra given to the mapper as they are (hexa.vtk, not split): the mapper splits them with
   vtkCrackFreeTetrahedralize itself; both backends against the reference of the split, 50 dB.
"""
import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.vtkCommonTransforms import vtkTransform
from vtkmodules.vtkFiltersGeneral import vtkTransformFilter
from vtkmodules.vtkCommonCore import vtkObject

vtkObject.GlobalWarningDisplayOff()
BAR = 50.0
M = uvr.vtkMPVOProjectedTetrahedraMapper
NAMES = {M.AUTO: "AUTO", M.OPENGL: "OPENGL", M.CPU: "CPU"}

grid, name, association = data.load(T.data("SPX.vtu"))
camera = scene.standard_camera(grid.GetBounds())
prop = scene.standard_property(grid, "two-point", name=name)


def render(mapper, grid=grid, prop=prop, camera=camera, transform=None):
    window = scene.Window(grid, mapper, prop, array=name, association=association)
    if transform is not None:
        window.volume.SetUserTransform(transform)
    window.render(camera)
    image = window.image()
    capabilities = window.window.ReportCapabilities() or ""
    window.close()
    return image, capabilities


# 1. The choice.
mapper = M()
T.check(mapper.GetBackend() == M.AUTO and mapper.GetLastBackend() == M.AUTO,
        "default Backend AUTO, no frame drawn yet")
image, capabilities = render(mapper)
renderer = mapper.GetOpenGLRenderer()
line = [l for l in capabilities.splitlines() if "renderer string" in l.lower()]
T.check(bool(renderer) and bool(line) and renderer in line[0],
        "the mapper read GL_RENDERER '%s' (window reports: %s)" % (renderer, line[0].strip() if line else "?"))
software = any(k in renderer.lower() for k in ("llvmpipe", "softpipe", "swrast"))
expected = M.CPU if software else M.OPENGL
T.check(mapper.GetLastBackend() == expected, "AUTO on '%s' drew with %s (expected %s)"
        % (renderer, NAMES[mapper.GetLastBackend()], NAMES[expected]))
if "llvmpipe" in capabilities:
    T.check(mapper.GetLastBackend() == M.CPU, "AUTO picks CPU under llvmpipe")
for backend in (M.OPENGL, M.CPU):
    mapper = M()
    mapper.SetBackend(backend)
    render(mapper)
    T.check(mapper.GetLastBackend() == backend, "Backend %s set explicitly draws with %s"
            % (NAMES[backend], NAMES[mapper.GetLastBackend()]))

# 2. SPX, standard scene.
for opacity in ("two-point", "five-point"):
    p = scene.standard_property(grid, opacity, name=name)
    reference = scene.reference(grid, p, camera, array=name)
    for backend in (M.CPU, M.OPENGL):
        mapper = M()
        mapper.SetBackend(backend)
        image, _ = render(mapper, prop=p)
        value = scene.psnr(reference, image)
        T.figure("SPX %s, %s backend: PSNR (dB)" % (opacity, NAMES[backend]), value)
        T.figure("SPX %s, %s backend: draw time (s)" % (opacity, NAMES[backend]), mapper.GetDrawTime(), "s")
        T.check(value >= BAR, "SPX %s, %s backend: %.1f dB >= %.0f" % (opacity, NAMES[backend], value, BAR))

# 3. A volume matrix.
transform = vtkTransform()
transform.Translate(0.4, -0.3, 0.2)
transform.RotateWXYZ(35.0, 0.3, 1.0, 0.2)
transform.Scale(1.3, 0.8, 1.1)
moved = vtkTransformFilter()
moved.SetInputData(grid)
moved.SetTransform(transform)
moved.Update()
moved_grid = moved.GetOutput()
moved_camera = scene.standard_camera(moved_grid.GetBounds())
reference = scene.reference(moved_grid, prop, moved_camera, array=name)
for backend in (M.CPU, M.OPENGL):
    mapper = M()
    mapper.SetBackend(backend)
    image, _ = render(mapper, camera=moved_camera, transform=transform)
    value = scene.psnr(reference, image)
    T.figure("SPX with a volume matrix, %s backend: PSNR (dB)" % NAMES[backend], value)
    T.check(value >= BAR, "SPX with a volume matrix, %s backend: %.1f dB >= %.0f" % (NAMES[backend], value, BAR))

# 4. Non-tetrahedral input, split by the mapper.
hexahedra = data.read(T.data("hexa.vtk"))
T.check(hexahedra.GetCellType(0) == 12, "hexa.vtk's cells are hexahedra (type %d)" % hexahedra.GetCellType(0))
hex_name, hex_association = data.pick_array(hexahedra)
tets = data.tetrahedralize(hexahedra)
hex_prop = scene.standard_property(tets, "two-point", name=hex_name)
hex_camera = scene.standard_camera(tets.GetBounds())
reference = scene.reference(tets, hex_prop, hex_camera, array=hex_name)
for backend in (M.CPU, M.OPENGL):
    mapper = M()
    mapper.SetBackend(backend)
    window = scene.Window(hexahedra, mapper, hex_prop, array=hex_name, association=hex_association)
    window.render(hex_camera)
    image = window.image()
    window.close()
    value = scene.psnr(reference, image)
    T.figure("hexa.vtk as hexahedra, %s backend: PSNR (dB)" % NAMES[backend], value)
    T.check(value >= BAR, "hexa.vtk as hexahedra, %s backend: %.1f dB >= %.0f" % (NAMES[backend], value, BAR))
T.finish()
