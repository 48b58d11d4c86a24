"""vtkMPVOProjectedTetrahedraMapper (MPVO order, exact per-fragment segment integration)
against the marched reference, beside VTK's projected tetrahedra and ray caster.

1. Fidelity: SPX, Blunt Fin, Combustor and a 20^3 wavelet; two views (the standard one and
   a second, azimuth -65, elevation 40), each in perspective and parallel projection; two-point
   and five-point opacity. PSNR over the covered pixels at 128x128, for UVR's mapper and, in
   the same run, VTK's PT and ray caster. UVR's mapper must reach 50 dB everywhere (the
   asserted bar; the figures say how far above it is) and beat VTK's PT on every case.
2. Robustness: empty input draws nothing; voxel input is split by the mapper and drawn;
   a NaN scalar makes its tets transparent; a window resize between frames; averaged
   integration renders (and is less faithful than exact with five-point opacity).
Speed is measured by uvr-bench, not here.
"""

import functools

import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.vtkCommonCore import vtkObject
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid

vtkObject.GlobalWarningDisplayOff()
BAR = 50.0  # measured worst case 55.8 dB (8-bit output: ~56 dB is the quantization floor)


def mpvo():
    # The OpenGL projected-tetrahedra backend, whatever AUTO would pick under this OpenGL
    # (the CPU backend is tested by TestMapperBackends and TestCellWalkRayCaster).
    mapper = uvr.vtkMPVOProjectedTetrahedraMapper()
    mapper.SetBackendToOpenGL()
    return mapper


@functools.lru_cache(maxsize=None)
def robustness_scene():
    """The 10^3 wavelet, camera, five-point ramp property and marched reference of the robustness cases."""
    wavelet = scene.wavelet(10)
    camera = scene.standard_camera(wavelet.GetBounds())
    prop = scene.make_property(scene.scalar_range(wavelet), "five-point", "ramp", 1.0)
    reference = scene.reference(wavelet, prop, camera)
    return wavelet, camera, prop, reference


class TestMPVOProjectedTetrahedraMapper(T.TestCase):
    # 1. Fidelity: one case, its two checks are over every dataset, view and opacity.
    def test_fidelity(self):
        cases = [("wavelet 20^3", scene.wavelet(20), None, "point")]
        for label, filename in (("SPX", "SPX.vtu"), ("Blunt Fin", "bluntfinxyz.bin"), ("Combustor", "combxyz.bin")):
            grid, name, association = data.load(T.data(filename))
            cases.append((label, grid, name, association))

        views = (("view 1", 30.0, 20.0), ("view 2", -65.0, 40.0))
        worst = {"mpvo": 1e9, "pt": 1e9, "raycast": 1e9}
        beats_pt = True
        for label, grid, name, association in cases:
            for view, azimuth, elevation in views:
                for parallel in (False, True):
                    camera = scene.standard_camera(grid.GetBounds(), azimuth, elevation, parallel=parallel)
                    for opacity in ("two-point", "five-point"):
                        prop = scene.standard_property(grid, opacity, name=name)
                        reference = scene.reference(grid, prop, camera, array=name)
                        tag = "%s %s %s %s" % (label, view, "parallel" if parallel else "perspective", opacity)
                        values = {}
                        for mapper in ("mpvo", "pt", "raycast"):
                            m = mpvo() if mapper == "mpvo" else scene.make_vtk_mapper(mapper)
                            values[mapper] = scene.psnr(reference,
                                                        scene.render_image(grid, m, prop, camera, name, association))
                            worst[mapper] = min(worst[mapper], values[mapper])
                            T.figure("%s, %s: PSNR (dB)" % (tag, mapper), values[mapper])
                        beats_pt = beats_pt and values["mpvo"] > values["pt"]
        for mapper, value in worst.items():
            T.figure("worst case, %s: PSNR (dB)" % mapper, value)
        T.check(worst["mpvo"] >= BAR,
                "UVR MPVO PT reaches %.0f dB on every case (worst %.1f dB)" % (BAR, worst["mpvo"]))
        T.vtk_defect(beats_pt, "UVR MPVO PT beats VTK PT on every case", "VTK PT is less exact than UVR on every case")

    # 2. Robustness.
    def test_empty_input(self):
        _, camera, prop, _ = robustness_scene()
        empty = vtkUnstructuredGrid()
        image = scene.render_image(empty, mpvo(), prop, camera)
        white = all(image.GetPointData().GetScalars().GetValue(i) == 255
                    for i in range(image.GetPointData().GetScalars().GetNumberOfValues()))
        T.check(white, "empty input: nothing drawn, no crash")

    def test_voxel_input(self):
        # Voxel input is split by the mapper itself (vtkCrackFreeTetrahedralize), 6 tets a voxel.
        _, camera, prop, _ = robustness_scene()
        hexes = scene.wavelet(4, tetrahedralize=False)
        mapper = mpvo()
        errors = T.Messages(mapper)
        vtkObject.GlobalWarningDisplayOn()
        scene.render_image(hexes, mapper, prop, camera)
        vtkObject.GlobalWarningDisplayOff()
        T.check(not errors.errors and mapper.GetNumberOfTetsDrawn() == 6 * hexes.GetNumberOfCells(),
                "voxel input split and drawn: %d tets for %d voxels, no error (%s)"
                % (mapper.GetNumberOfTetsDrawn(), hexes.GetNumberOfCells(), errors.errors[:1]))

    def test_nan_scalar(self):
        wavelet, camera, prop, _ = robustness_scene()
        nan_grid = vtkUnstructuredGrid()
        nan_grid.DeepCopy(wavelet)
        scalars = nan_grid.GetPointData().GetScalars()
        centre = nan_grid.FindPoint(0.0, 0.0, 0.0)
        scalars.SetValue(centre, float("nan"))
        scalars.Modified()
        mapper = mpvo()
        scene.render_image(nan_grid, mapper, prop, camera)
        with_nan = mapper.GetNumberOfTetsDrawn()
        mapper = mpvo()
        scene.render_image(wavelet, mapper, prop, camera)
        without_nan = mapper.GetNumberOfTetsDrawn()
        using = sum(1 for c in range(wavelet.GetNumberOfCells())
                    if centre in [wavelet.GetCell(c).GetPointId(k) for k in range(4)])
        T.check(without_nan - with_nan == using,
                "NaN scalar: its %d tets are not drawn (%d fewer)" % (using, without_nan - with_nan))

    def test_window_resize(self):
        wavelet, camera, prop, reference = robustness_scene()
        mapper = mpvo()
        window = scene.Window(wavelet, mapper, prop)
        window.render(camera)
        first = scene.psnr(reference, window.image())
        window.window.SetSize(96, 80)
        window.render(camera)
        small_reference = scene.reference(wavelet, prop, camera, size=(96, 80))
        resized = scene.psnr(small_reference, window.image())
        window.window.SetSize(128, 128)
        window.render(camera)
        back = scene.psnr(reference, window.image())
        window.close()
        T.figure("resize: PSNR at 128x128, 96x80, 128x128 again (dB)", min(first, resized, back))
        T.check(min(first, resized, back) >= BAR,
                "window resize between frames (%.1f, %.1f, %.1f dB)" % (first, resized, back))

    def test_averaged_integration(self):
        wavelet, camera, prop, reference = robustness_scene()
        mapper = mpvo()
        mapper.SetIntegrationModeToAveraged()
        averaged = scene.psnr(reference, scene.render_image(wavelet, mapper, prop, camera))
        exact = scene.psnr(reference, scene.render_image(wavelet, mpvo(), prop, camera))
        T.figure("wavelet 10^3 five-point, exact integration: PSNR (dB)", exact)
        T.figure("wavelet 10^3 five-point, averaged integration: PSNR (dB)", averaged)
        T.check(exact > averaged, "exact integration beats averaged (%.1f > %.1f dB)" % (exact, averaged))


if __name__ == "__main__":
    T.main()
