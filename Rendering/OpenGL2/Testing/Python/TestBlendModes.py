"""Blend modes (vtkVolumeMapper's MAXIMUM_INTENSITY, MINIMUM_INTENSITY, AVERAGE_INTENSITY, ADDITIVE, and
UVR's ABSORPTION) against the marched reference computing the same model by sampling.

1. vtkCellWalkRayCaster on SPX, Blunt Fin, Combustor and a 20^3 wavelet, perspective and parallel
   views, five-point opacity (MinIP: a ramp opaque at the low end): every mode (AVERAGE_INTENSITY over the whole range and over its middle
   60% with AverageIPScalarRange) reaches 50 dB over the reference's covered pixels.
   The order-independent modes give a ray its whole value as soon as it meets the mesh (MIP, MinIP:
   the colour and opacity of one scalar; AVERAGE_INTENSITY and ADDITIVE: opaque grey), so a ray
   that grazes the mesh's silhouette (or, for a range, the range's boundary) is all or nothing,
   where compositing gives it next to nothing: pixels where exactly one of the two shows the ray
   (opacity above 1e-6) are left out of the PSNR, and must be under 1% of the covered pixels.
2. The mapper on SPX and the wavelet, perspective and parallel, 50 dB in every mode against vtkCellWalkRayCaster's float
   image (case 1 checks the caster against the reference on the same scenes; the mapper's 8-bit
   picture carries no alpha to leave out the all-or-nothing pixels with), on both backends, each
   drawing the mode itself (GetLastBackend says which): the OpenGL backend's order-independent
   modes accumulate per pixel by blending, unsorted.
3. The modes differ from COMPOSITE and from each other (each picture under 30 dB against the
   composite one), MIP's picture lies above MinIP's in the scalar's colour map (checked as MIP's
   mean opacity >= MinIP's on a field whose opacity ramps up), and a mode UVR does not draw
   (ISOSURFACE_BLEND, 5) is refused with a message and no image.
"""
import numpy as np
import uvrtesting as T
import uvr
from uvr import scene
from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkObject

vtkObject.GlobalWarningDisplayOff()
BAR = 50.0
MODES = ("maximum", "minimum", "average", "average range", "additive", "absorption")
M = uvr.vtkMPVOProjectedTetrahedraMapper


def datasets():
    return T.standard_datasets()


def mode_property(grid, name, mode):
    """Five-point opacity; for MinIP the two-point ramp reversed (opaque at the low end), so that the
    smallest scalar on a ray is seen."""
    if mode != "minimum":
        return scene.standard_property(grid, "five-point", name=name)
    prop = scene.standard_property(grid, "two-point", name=name)
    opacity = prop.GetScalarOpacity()
    lo, hi = opacity.GetRange()
    opacity.RemoveAllPoints()
    opacity.AddPoint(lo, 0.6)
    opacity.AddPoint(hi, 0.0)
    return prop


def blend_args(mode, grid, name):
    if mode != "average range":
        return mode, None
    lo, hi = grid.GetPointData().GetArray(name).GetRange()
    return "average", (lo + 0.2 * (hi - lo), lo + 0.8 * (hi - lo))


def compare(label, mode, reference, image):
    """PSNR over the covered pixels, without the pixels where only one of the two counts the ray
    (for the order-independent modes)."""
    covered = vtk_to_numpy(scene.coverage(reference)) > 0
    mask = covered.copy()
    disagree = 0
    if mode != "absorption":
        ref_counts = vtk_to_numpy(reference.GetPointData().GetArray("Alpha")) > 1e-6
        alpha = image.GetPointData().GetArray("Alpha")
        if alpha is not None:
            counts = vtk_to_numpy(alpha) > 1e-6
            disagree = int(np.count_nonzero(covered & (ref_counts != counts)))
            mask &= ref_counts == counts
    T.check(covered.sum() > 500, "%s, %s: the volume covers %d pixels" % (label, mode, covered.sum()))
    T.check(disagree <= 0.01 * covered.sum(), "%s, %s: %d pixels where only one counts the ray (<= 1%% of %d)"
            % (label, mode, disagree, covered.sum()))
    value = uvr.vtkVolumeImageComparison.ComputePSNR(reference, image, numpy_to_vtk(mask.astype(np.float32)))
    T.figure("%s, %s: PSNR (dB)" % (label, mode), value)
    T.check(value >= BAR, "%s, %s: %.1f dB >= %.0f" % (label, mode, value, BAR))
    return value


class TestBlendModes(T.TestCase):
    def test_cell_walk(self):
        for label, grid, name in datasets():
            for parallel in (False, True):
                camera = scene.standard_camera(grid.GetBounds(), parallel=parallel)
                view = "%s %s" % (label, "parallel" if parallel else "perspective")
                for mode in MODES:
                    prop = mode_property(grid, name, mode)
                    blend, average_range = blend_args(mode, grid, name)
                    reference = scene.reference(grid, prop, camera, array=name, blend=blend,
                                                average_range=average_range)
                    image, _, caster = scene.cellwalk(grid, prop, camera, array=name, blend=blend,
                                                      average_range=average_range)
                    compare(view, mode, reference, image)
                    T.check(caster.GetNumberOfDeadEnds() == 0, "%s, %s: no dead ends" % (view, mode))

    def test_mapper(self):
        for label, grid, name in datasets():
            if label not in ("SPX", "wavelet"):
                continue
            for parallel in (False, True):
                camera = scene.standard_camera(grid.GetBounds(), parallel=parallel)
                view = "%s %s" % (label, "parallel" if parallel else "perspective")
                # The pixels whose rays meet the mesh (the reference's coverage, the same in every mode).
                covered = scene.coverage(scene.reference(grid, scene.standard_property(grid, name=name), camera,
                                                         array=name, steps=200))
                for mode in MODES:
                    prop = mode_property(grid, name, mode)
                    blend, average_range = blend_args(mode, grid, name)
                    walk = scene.cellwalk(grid, prop, camera, array=name, blend=blend,
                                          average_range=average_range)[0]
                    for backend, backend_name in ((M.CPU, "CPU"), (M.OPENGL, "OPENGL")):
                        mapper = M()
                        mapper.SetBackend(backend)
                        mapper.SetBlendMode(scene.BLEND_MODES[blend])
                        if average_range:
                            mapper.SetAverageIPScalarRange(*average_range)
                        image = scene.render_image(grid, mapper, prop, camera, array=name)
                        drew = "OPENGL" if mapper.GetLastBackend() == M.OPENGL else "CPU"
                        T.check(drew == backend_name, "mapper %s, %s asked for %s: drew with %s"
                                % (view, mode, backend_name, drew))
                        value = uvr.vtkVolumeImageComparison.ComputePSNR(walk, image, covered)
                        T.figure("mapper %s, %s, %s against the cell walk: PSNR (dB)" % (view, backend_name, mode),
                                 value)
                        T.check(value >= BAR, "mapper %s, %s, %s against the cell walk: %.1f dB >= %.0f"
                                % (view, backend_name, mode, value, BAR))

    def test_modes_differ_and_refusal(self):
        grid = scene.wavelet(12)
        prop = scene.standard_property(grid, "two-point", name="RTData")
        camera = scene.standard_camera(grid.GetBounds())
        composite = scene.cellwalk(grid, prop, camera)[0]
        pictures = {}
        for mode in ("maximum", "minimum", "average", "additive", "absorption"):
            pictures[mode] = scene.cellwalk(grid, prop, camera, blend=mode)[0]
            value = scene.psnr(composite, pictures[mode], covered=False)
            T.check(value < 30.0, "%s differs from composite: %.1f dB < 30" % (mode, value))
        for a, b in (("maximum", "minimum"), ("average", "additive"), ("maximum", "additive")):
            value = scene.psnr(pictures[a], pictures[b], covered=False)
            T.check(value < 30.0, "%s differs from %s: %.1f dB < 30" % (a, b, value))
        mean_alpha = {m: vtk_to_numpy(pictures[m].GetPointData().GetArray("Alpha")).mean()
                      for m in ("maximum", "minimum")}
        T.check(mean_alpha["maximum"] >= mean_alpha["minimum"],
                "MIP's opacity (%.3f) >= MinIP's (%.3f) on a rising opacity ramp"
                % (mean_alpha["maximum"], mean_alpha["minimum"]))
        caster = uvr.vtkCellWalkRayCaster()
        caster.SetInputData(grid)
        caster.SetVolumeProperty(prop)
        caster.SetCamera(camera)
        caster.SetBlendMode(5)
        messages = T.Messages(caster)
        vtkObject.GlobalWarningDisplayOn()  # messages are only sent while display is on
        ok = caster.Render()
        vtkObject.GlobalWarningDisplayOff()
        T.check(not ok and caster.GetOutput().GetNumberOfPoints() == 0,
                "ISOSURFACE_BLEND is refused, no image")
        T.check(any("BlendMode 5 is not drawn" in m for m in messages.errors),
                "the refusal says which mode and which are drawn (%s)" % messages.errors)


if __name__ == "__main__":
    T.main()
