"""Shading (vtkVolumeProperty ShadeOn with Ambient, Diffuse, Specular, SpecularPower) and gradient
opacity, exact on linear tets (the gradient, and so every lighting factor, is constant in a tet),
against the marched reference computing the same model by sampling with the cells' own derivatives.

1. vtkCellWalkRayCaster (lit by a headlight) on SPX, Blunt Fin, Combustor and a 20^3 wavelet,
   perspective and parallel views, five-point opacity: shading, gradient opacity and both, 50 dB
   over the covered pixels; each differs from the unshaded picture (under 40 dB against it).
2. The mapper (its renderer's automatic headlight) on SPX and the wavelet, perspective and parallel,
   shading, gradient opacity and both: each backend draws the volume itself (GetLastBackend) and
   gives vtkCellWalkRayCaster's picture (50 dB); a light from another side changes the picture (the
   renderer's lights are used). A renderer with more lights than the OpenGL program takes (9) has
   its volume drawn by the CPU backend, with a warning, and still gives the caster's picture.
3. Lights given to the casters (SetLights, a light from the side): the cell walk against the
   reference lit the same way (50 dB), unlike the headlight's picture (under 40 dB); the mapper in a
   renderer holding that light gives the caster's picture (50 dB) on both backends.
"""
import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.vtkCommonCore import vtkObject
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkLight

vtkObject.GlobalWarningDisplayOff()
BAR = 50.0
M = uvr.vtkMPVOProjectedTetrahedraMapper


def datasets():
    return T.standard_datasets()


def lit_property(grid, name, case):
    prop = scene.standard_property(grid, "five-point", name=name)
    if case in ("shade", "both"):
        prop.ShadeOn()
        prop.SetAmbient(0.3)
        prop.SetDiffuse(0.7)
        prop.SetSpecular(0.4)
        prop.SetSpecularPower(20.0)
    if case in ("gradient opacity", "both"):
        lo, hi = grid.GetPointData().GetArray(name).GetRange()
        ramp = vtkPiecewiseFunction()
        ramp.AddPoint(0.0, 0.1)
        ramp.AddPoint(10.0 * (hi - lo) / scene.diagonal(grid.GetBounds()), 1.0)
        prop.SetGradientOpacity(ramp)
    return prop


def side_light(grid):
    light = vtkLight()
    light.SetLightTypeToSceneLight()
    bounds = grid.GetBounds()
    centre = [0.5 * (bounds[2 * a] + bounds[2 * a + 1]) for a in range(3)]
    light.SetFocalPoint(centre)
    light.SetPosition(centre[0] + 10.0, centre[1] - 10.0, centre[2])
    light.SetIntensity(0.9)
    return light


class TestShading(T.TestCase):
    def test_cell_walk(self):
        for label, grid, name in datasets():
            plain_prop = scene.standard_property(grid, "five-point", name=name)
            for parallel in (False, True):
                camera = scene.standard_camera(grid.GetBounds(), parallel=parallel)
                view = "%s %s" % (label, "parallel" if parallel else "perspective")
                plain = scene.cellwalk(grid, plain_prop, camera, array=name)[0]
                for case in ("shade", "gradient opacity", "both"):
                    prop = lit_property(grid, name, case)
                    reference = scene.reference(grid, prop, camera, array=name)
                    image = scene.cellwalk(grid, prop, camera, array=name)[0]
                    value = scene.psnr(reference, image)
                    T.figure("%s, %s: PSNR (dB)" % (view, case), value)
                    T.check(value >= BAR, "%s, %s: %.1f dB >= %.0f" % (view, case, value, BAR))
                    unshaded = scene.psnr(reference, plain)
                    T.check(unshaded < 40.0, "%s, %s: differs from the unshaded picture (%.1f dB < 40)"
                            % (view, case, unshaded))

    def test_mapper(self):
        for label, grid, name in datasets():
            if label not in ("SPX", "wavelet"):
                continue
            for parallel in (False, True):
                camera = scene.standard_camera(grid.GetBounds(), parallel=parallel)
                view = "%s %s" % (label, "parallel" if parallel else "perspective")
                covered = scene.coverage(scene.reference(grid, scene.standard_property(grid, name=name), camera,
                                                         array=name, steps=200))
                for case in ("shade", "gradient opacity", "both"):
                    prop = lit_property(grid, name, case)
                    walk = scene.cellwalk(grid, prop, camera, array=name)[0]
                    for backend, backend_name in ((M.CPU, "CPU"), (M.OPENGL, "OPENGL")):
                        mapper = M()
                        mapper.SetBackend(backend)
                        image = scene.render_image(grid, mapper, prop, camera, array=name)
                        T.check(mapper.GetLastBackend() == backend, "mapper %s, %s asked for %s: drawn by it (%d)"
                                % (view, case, backend_name, mapper.GetLastBackend()))
                        value = uvr.vtkVolumeImageComparison.ComputePSNR(walk, image, covered)
                        T.figure("mapper %s, %s, %s against the cell walk: PSNR (dB)" % (view, backend_name, case),
                                 value)
                        T.check(value >= BAR, "mapper %s, %s, %s against the cell walk: %.1f dB >= %.0f"
                                % (view, backend_name, case, value, BAR))

    def test_mapper_lights(self):
        grid, name, _ = data.load(T.data("SPX.vtu"))
        camera = scene.standard_camera(grid.GetBounds())
        prop = lit_property(grid, name, "both")
        walk = scene.cellwalk(grid, prop, camera, array=name)[0]
        covered = scene.coverage(scene.reference(grid, prop, camera, array=name, steps=200))
        # A scene light from the side instead of the headlight.
        mapper = M()
        window = scene.Window(grid, mapper, prop, array=name)
        window.renderer.AddLight(side_light(grid))
        window.render(camera)
        side = window.image()
        window.close()
        value = uvr.vtkVolumeImageComparison.ComputePSNR(walk, side, covered)
        T.check(value < 40.0, "a light from the side changes the picture (%.1f dB < 40 against the headlight's)"
                % value)
        # Nine headlights of a ninth of the intensity each light as one does.
        mapper = M()
        mapper.SetBackendToOpenGL()
        window = scene.Window(grid, mapper, prop, array=name)
        for _ in range(9):
            light = vtkLight()
            light.SetLightTypeToHeadlight()
            light.SetIntensity(1.0 / 9.0)
            window.renderer.AddLight(light)
        messages = T.Messages(mapper)
        vtkObject.GlobalWarningDisplayOn()  # messages are only sent while display is on
        window.render(camera)
        vtkObject.GlobalWarningDisplayOff()
        image = window.image()
        window.close()
        T.check(mapper.GetLastBackend() == M.CPU, "nine lights: drawn by the CPU backend (%d)"
                % mapper.GetLastBackend())
        T.check(any("at most 8 lights" in m for m in messages.warnings),
                "nine lights: a warning says why (%s)" % messages.warnings)
        value = uvr.vtkVolumeImageComparison.ComputePSNR(walk, image, covered)
        T.check(value >= BAR, "nine lights of a ninth: the headlight's picture, %.1f dB >= %.0f" % (value, BAR))

    def test_lights_given_to_the_casters(self):
        from vtkmodules.vtkRenderingCore import vtkLightCollection
        grid, name, _ = data.load(T.data("SPX.vtu"))
        camera = scene.standard_camera(grid.GetBounds())
        prop = lit_property(grid, name, "shade")
        lights = vtkLightCollection()
        lights.AddItem(side_light(grid))
        marcher = uvr.vtkMarchedVolumeReference()
        caster = uvr.vtkCellWalkRayCaster()
        for renderer in (marcher, caster):
            renderer.SetInputData(grid)
            renderer.SetVolumeProperty(prop)
            renderer.SetCamera(camera)
            renderer.SetArrayName(name)
            renderer.SetLights(lights)
            T.check(renderer.Render(), "%s renders with its lights" % renderer.GetClassName())
        reference, walk = marcher.GetOutput(), caster.GetOutput()
        value = scene.psnr(reference, walk)
        T.check(value >= BAR, "lights given to the casters: the walk against the reference, %.1f dB >= %.0f"
                % (value, BAR))
        headlit = scene.cellwalk(grid, prop, camera, array=name)[0]
        value = scene.psnr(reference, headlit)
        T.check(value < 40.0, "the side light's picture is not the headlight's (%.1f dB < 40)" % value)
        for backend, backend_name in ((M.CPU, "CPU"), (M.OPENGL, "OPENGL")):
            mapper = M()
            mapper.SetBackend(backend)
            window = scene.Window(grid, mapper, prop, array=name)
            window.renderer.AddLight(side_light(grid))
            window.render(camera)
            image = window.image()
            window.close()
            value = uvr.vtkVolumeImageComparison.ComputePSNR(walk, image, scene.coverage(reference))
            T.check(value >= BAR, "the mapper (%s) lit by its renderer's side light gives the caster's picture "
                    "(%.1f dB >= %.0f)" % (backend_name, value, BAR))


if __name__ == "__main__":
    T.main()
