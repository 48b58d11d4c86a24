"""VTK's own unstructured mappers against the marched reference, and the two defects that
keep VTK's ray caster from being an oracle.

1. Opacity functions with interior control points: on a 10^3 wavelet with the
   five-point opacity function, VTK's ray caster and ZSweep render far too
   opaque (PSNR under 20 dB, mean error below -30/255), while VTK's projected
   tetrahedra stay above 30 dB. With uniform opacity, VTK PT agrees with the
   reference to 45 dB or better: the reference and a simple mapper agree where
   the optical model is trivial.
2. Rays through vertices and edges: an axis-aligned parallel view of the same
   grid-derived mesh, uniform opacity 0.3 per unit, depth 10: the reference
   gives optical depth 3.0 on every covered pixel; VTK's ray caster loses it on
   lines of pixels (more than 100 pixels off by more than 10/255).
3. For the record, real data (SPX, Blunt Fin, Combustor), two-point and
   five-point opacity, standard view: every mapper's PSNR over the covered
   pixels is stated. With five-point opacity no VTK mapper reaches 45 dB.
"""
import math

import uvrtesting as T
from uvr import data, scene
from vtkmodules.vtkCommonCore import vtkObject

vtkObject.GlobalWarningDisplayOff()
MAPPERS = ("pt", "raycast", "zsweep")


def render_all(grid, prop, camera, name=None, association="point"):
    images = {}
    for mapper in MAPPERS:
        images[mapper] = scene.render_image(grid, scene.make_vtk_mapper(mapper), prop, camera, name, association)
    return images


def check_real_data(label, filename):
    grid, name, association = data.load(T.data(filename))
    view = scene.standard_camera(grid.GetBounds())
    for opacity in ("two-point", "five-point"):
        prop = scene.standard_property(grid, opacity, name=name)
        reference = scene.reference(grid, prop, view, array=name)
        for mapper, image in render_all(grid, prop, view, name, association).items():
            psnr = scene.psnr(reference, image)
            T.figure("%s %s, %s: PSNR (dB)" % (label, opacity, mapper), psnr)
            if opacity == "five-point":
                T.vtk_defect(psnr < 45, "%s five-point: VTK %s below UVR's 45 dB bar (%.1f dB)" % (label, mapper, psnr),
                             "no VTK mapper reaches 45 dB with five-point opacity")


class TestVTKMappersFidelity(T.TestCase):
    @classmethod
    def setUpClass(cls):
        # The 10^3 wavelet of defects 1 and 2.
        cls.wavelet = scene.wavelet(10)
        cls.value_range = scene.scalar_range(cls.wavelet)

    def test_interior_opacity_nodes(self):
        wavelet, value_range = self.wavelet, self.value_range
        camera = scene.standard_camera(wavelet.GetBounds())
        results = {}
        for opacity in ("uniform", "two-point", "five-point"):
            prop = scene.make_property(value_range, opacity, "red", 1.0)
            reference = scene.reference(wavelet, prop, camera)
            for mapper, image in render_all(wavelet, prop, camera).items():
                results[(opacity, mapper)] = (scene.psnr(reference, image), 255 * scene.mean_error(reference, image))
                T.figure("wavelet 10^3 %s red, %s: PSNR (dB)" % (opacity, mapper), results[(opacity, mapper)][0])
                T.figure("wavelet 10^3 %s red, %s: mean error (/255)" % (opacity, mapper),
                         results[(opacity, mapper)][1])

        T.check(results[("uniform", "pt")][0] >= 45, "uniform opacity: VTK PT agrees with the reference (%.1f dB >= 45)"
                % results[("uniform", "pt")][0])
        for mapper in ("raycast", "zsweep"):
            psnr, mean = results[("five-point", mapper)]
            T.vtk_defect(psnr < 20 and mean < -30,
                         "five-point opacity: VTK %s too opaque (%.1f dB < 20, mean error %.1f/255 < -30)"
                         % (mapper, psnr, mean), "VTK's %s renders interior opacity nodes too opaque" % mapper)
        T.check(results[("five-point", "pt")][0] > 30, "five-point opacity: VTK PT %.1f dB > 30"
                % results[("five-point", "pt")][0])

    def test_rays_through_vertices_and_edges(self):
        # Defect 2: an axis-aligned view, rays through the mesh's vertices and edges.
        wavelet, value_range = self.wavelet, self.value_range
        prop = scene.make_property(value_range, "uniform", "red", 1.0)
        axis_camera = scene.standard_camera(wavelet.GetBounds(), 0.0, 0.0, parallel=True)
        reference = scene.reference(wavelet, prop, axis_camera)
        window = scene.Window(wavelet, scene.make_vtk_mapper("raycast"), prop)
        window.render(axis_camera)
        image = window.image()
        cover = scene.coverage(reference)
        ref_rgb, ray_rgb = reference.GetPointData().GetScalars(), image.GetPointData().GetScalars()
        depths, bad = [], 0
        for p in range(cover.GetNumberOfTuples()):
            if cover.GetValue(p) > 0.5:
                # Red over white: green = 1 - alpha = exp(-optical depth).
                depths.append(-math.log(max(ref_rgb.GetComponent(p, 1), 1e-9)))
                if abs(ray_rgb.GetComponent(p, 1) / 255.0 - ref_rgb.GetComponent(p, 1)) > 10 / 255.0:
                    bad += 1
        T.figure("axis view: reference optical depth, min", min(depths))
        T.figure("axis view: reference optical depth, max", max(depths))
        T.figure("axis view: VTK ray caster pixels off by > 10/255", bad)
        T.figure("axis view: VTK ray caster PSNR (dB)", scene.psnr(reference, image))
        T.check(abs(min(depths) - 3.0) < 1e-3 and abs(max(depths) - 3.0) < 1e-3,
                "axis view: reference optical depth 3.0 on every covered pixel")
        T.vtk_defect(bad > 100, "axis view: VTK ray caster loses opacity on %d pixels (> 100)" % bad,
                     "VTK's ray caster loses rays through vertices and edges")

    # Real data, for the record.
    def test_spx(self):
        check_real_data("SPX", "SPX.vtu")

    def test_blunt_fin(self):
        check_real_data("Blunt Fin", "bluntfinxyz.bin")

    def test_combustor(self):
        check_real_data("Combustor", "combxyz.bin")


if __name__ == "__main__":
    T.main()
