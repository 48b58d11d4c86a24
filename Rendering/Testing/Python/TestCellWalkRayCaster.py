"""UVR's exact CPU ray caster (vtkCellWalkRayCaster) against the marched reference.

PSNR >= 50 dB over the covered pixels on SPX, Blunt Fin, Combustor and a 20^3
wavelet, two-point and five-point opacity, perspective and parallel views,
including axis-aligned views of the grid-derived meshes where rays pass exactly
through vertices and edges; the quadratic bracket (cell scalars, split into
linear tets); non-convex meshes (SPX, a block with holes, two separate
blocks); the camera inside the volume; cameras beyond a plain look-at (a window
centre, a view shear, a horizontal view angle on a wide image). Every walk must end at the boundary:
no dead ends, no walk cut by the step limit. One caster kept over several
renders follows changes to the scalars and to the points. Both CPU renderers
(the cell walk and the marched reference) report their work: StartEvent, then
ProgressEvent with fractions that rise from 0 through several steps to exactly 1,
then EndEvent, all from the calling thread (256x256, 2 threads: 16 bands).
"""
import threading
import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.vtkCommonCore import vtkCommand, vtkObject, vtkIdList
from vtkmodules.vtkFiltersCore import vtkExtractCells
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.util.vtkConstants import VTK_DOUBLE

vtkObject.GlobalWarningDisplayOff()
THRESHOLD = 50.0


def compare(label, grid, name, opacity, camera, size=(128, 128)):
    prop = scene.standard_property(grid, opacity, name=name)
    reference = scene.reference(grid, prop, camera, size=size, array=name)
    image, seconds, caster = scene.cellwalk(grid, prop, camera, size=size, array=name)
    psnr = scene.psnr(reference, image)
    covered = uvr.vtkVolumeImageComparison.CountMaskedPixels(reference, scene.coverage(reference))
    alpha = reference.GetPointData().GetArray("Alpha")
    mean_alpha = sum(alpha.GetValue(p) for p in range(alpha.GetNumberOfTuples())) / alpha.GetNumberOfTuples()
    T.check(covered > 500 and mean_alpha > 0.01, "%s: the volume covers %d pixels, mean opacity %.3f"
            % (label, covered, mean_alpha))
    T.figure("%s: PSNR (dB)" % label, psnr)
    T.check(psnr >= THRESHOLD, "%s: %.1f dB >= %.0f" % (label, psnr, THRESHOLD))
    T.check(caster.GetNumberOfDeadEnds() == 0 and caster.GetNumberOfGuardHits() == 0,
            "%s: no dead ends (%d), no guard hits (%d)" % (label, caster.GetNumberOfDeadEnds(),
                                                            caster.GetNumberOfGuardHits()))


def extracted(grid, keep):
    """The cells of `grid` listed in `keep` (a vtkIdList)."""
    extract = vtkExtractCells()
    extract.SetInputData(grid)
    extract.SetCellList(keep)
    extract.Update()
    return extract.GetOutput()


def holes(resolution=8):
    """The tornado mesh with cubes removed: cavities, tunnels and a notch make it non-convex."""
    source = uvr.vtkTornadoSource()
    source.SetResolution(resolution)
    source.Update()
    grid = source.GetOutput()
    keep = vtkIdList()
    for c in range(grid.GetNumberOfCells()):
        cube = c // 6
        i, j, k = cube % resolution, (cube // resolution) % resolution, cube // (resolution * resolution)
        tunnel = 2 <= i <= 4 and 2 <= j <= 4            # a vertical shaft through the block
        cavity = 5 <= i <= 6 and 1 <= j <= 2 and 3 <= k <= 5  # an enclosed void
        notch = i >= 6 and k >= 6                         # a step on the outside
        if not (tunnel or cavity or notch):
            keep.InsertNextId(c)
    return extracted(grid, keep)


def two_blocks():
    grid = holes(6)
    keep = vtkIdList()
    for c in range(grid.GetNumberOfCells()):
        center = [0.0, 0.0, 0.0]
        cell = grid.GetCell(c)
        for k in range(4):
            p = grid.GetPoint(cell.GetPointId(k))
            center = [center[a] + p[a] / 4 for a in range(3)]
        if abs(center[2] - 0.5) > 0.2:  # two slabs with a gap between them
            keep.InsertNextId(c)
    return extracted(grid, keep)


def compare_views(label, grid, name, axis_aligned=False):
    """Both opacities, perspective and parallel; with axis_aligned also the views along the axes."""
    for opacity in ("two-point", "five-point"):
        for parallel in (False, True):
            camera = scene.standard_camera(grid.GetBounds(), 30, 20, parallel)
            compare("%s %s %s" % (label, opacity, "parallel" if parallel else "perspective"),
                    grid, name, opacity, camera)
    if axis_aligned:
        for azimuth, elevation in ((0, 0), (90, 0), (0, 90)):
            camera = scene.standard_camera(grid.GetBounds(), azimuth, elevation, True)
            compare("%s axis-aligned parallel az %d el %d" % (label, azimuth, elevation),
                    grid, name, "two-point", camera)
        compare("%s axis-aligned perspective" % label, grid, name, "five-point",
                scene.standard_camera(grid.GetBounds(), 0, 0, False))


def compare_non_convex(label, grid):
    for azimuth, elevation in ((30, 20), (0, 0), (10, 80)):
        compare("%s az %d el %d" % (label, azimuth, elevation), grid, "VelocityMagnitude", "five-point",
                scene.standard_camera(grid.GetBounds(), azimuth, elevation, False))


class Events:
    def __init__(self, obj):
        self.names, self.fractions, self.threads = [], [], set()
        for event in (vtkCommand.StartEvent, vtkCommand.EndEvent):
            obj.AddObserver(event, self.plain)
        obj.AddObserver(vtkCommand.ProgressEvent, self.progress)

    def plain(self, caller, event):
        self.names.append(event)
        self.threads.add(threading.get_ident())

    @calldata_type(VTK_DOUBLE)
    def progress(self, caller, event, fraction=None):
        self.names.append(event)
        self.fractions.append(fraction)
        self.threads.add(threading.get_ident())


class TestCellWalkRayCaster(T.TestCase):
    def test_spx(self):
        compare_views("SPX", *data.load(T.data("SPX.vtu"))[:2])

    def test_blunt_fin(self):
        compare_views("Blunt Fin", *data.load(T.data("bluntfinxyz.bin"))[:2], axis_aligned=True)

    def test_combustor(self):
        compare_views("Combustor", *data.load(T.data("combxyz.bin"))[:2])

    def test_wavelet(self):
        compare_views("wavelet 20^3", scene.wavelet(20), "RTData", axis_aligned=True)

    def test_bracket_cell_scalars(self):
        bracket, bracket_array, association = data.load(T.data("bracket_quadratic_tets.vtu"))
        T.check(association == "cell", "the bracket's stress is cell data")
        compare("bracket (cell scalars) two-point", bracket, bracket_array, "two-point",
                scene.standard_camera(bracket.GetBounds()))

    def test_block_with_holes(self):
        compare_non_convex("block with holes", holes())

    def test_two_separate_blocks(self):
        compare_non_convex("two separate blocks", two_blocks())

    def test_camera_inside(self):
        # Rays start at the near plane.
        grid = scene.wavelet(20)
        camera = scene.standard_camera(grid.GetBounds())
        camera.SetPosition(2.0, 1.0, 3.0)
        camera.SetFocalPoint(-5.0, -3.0, -2.0)
        camera.SetClippingRange(0.05, 100.0)
        compare("wavelet, camera inside", grid, "RTData", "five-point", camera)

    def test_cameras_beyond_look_at(self):
        grid = scene.wavelet(20)
        centred = scene.standard_camera(grid.GetBounds(), 20, 10)
        centred.SetWindowCenter(-0.3, 0.25)
        compare("wavelet, window centre", grid, "RTData", "five-point", centred, (144, 112))
        sheared = scene.standard_camera(grid.GetBounds(), 20, 10)
        sheared.SetViewShear(-0.15, 0.2, 0.0)
        compare("wavelet, view shear", grid, "RTData", "five-point", sheared, (144, 112))
        parallel = scene.standard_camera(grid.GetBounds(), 20, 10, True)
        parallel.SetWindowCenter(0.2, 0.3)
        compare("wavelet, parallel, window centre", grid, "RTData", "five-point", parallel, (144, 112))
        horizontal = scene.standard_camera(grid.GetBounds(), 20, 10)
        horizontal.UseHorizontalViewAngleOn()
        compare("wavelet, horizontal view angle", grid, "RTData", "five-point", horizontal, (160, 96))

    def test_kept_caster_follows_changes(self):
        # One caster over several renders keeps its mesh and scalars, and must follow changes to them:
        # after the scalars and then the points change, it must match a fresh caster (bit for bit) and
        # differ from its own previous image.
        grid = scene.wavelet(12)
        prop = scene.standard_property(grid, "two-point")
        camera = scene.standard_camera(grid.GetBounds())
        kept = uvr.vtkCellWalkRayCaster()
        kept.SetInputData(grid)
        kept.SetVolumeProperty(prop)
        kept.SetCamera(camera)

        def kept_image():
            T.check(kept.Render(), "the kept caster renders")
            return vtk_to_numpy(kept.GetOutput().GetPointData().GetArray("RGB")).copy()

        before = kept_image()
        T.check((kept_image() == before).all(), "rendering again unchanged gives the same image")
        scalars = grid.GetPointData().GetArray("RTData")
        for p in range(scalars.GetNumberOfTuples()):
            scalars.SetValue(p, 0.5 * scalars.GetValue(p) + 40.0)
        scalars.Modified()
        for label, change in (("scalars", None), ("points", "points")):
            if change == "points":
                points = grid.GetPoints()
                for p in range(points.GetNumberOfPoints()):
                    x, y, z = points.GetPoint(p)
                    points.SetPoint(p, 0.9 * x, y, 1.1 * z)
                points.Modified()
            after = kept_image()
            # New scalars are not a new mesh: the adjacency is kept; moved points rebuild it.
            rebuilt = kept.GetAdjacencyBuildTime() > 0.0
            T.check(rebuilt == (change == "points"), "after a change of the %s: adjacency %s" % (
                label, "rebuilt" if rebuilt else "kept"))
            fresh_image, seconds, fresh = scene.cellwalk(grid, prop, camera)
            fresh_rgb = vtk_to_numpy(fresh_image.GetPointData().GetArray("RGB"))
            T.check((after == fresh_rgb).all(), "after a change of the %s: the kept caster matches a fresh one" % label)
            T.check(abs(after - before).max() > 0.05, "after a change of the %s: the image changed (%.3f)"
                    % (label, abs(after - before).max()))
            before = after

    def test_progress_events(self):
        grid = scene.wavelet(12)
        prop = scene.standard_property(grid, "two-point")
        camera = scene.standard_camera(grid.GetBounds())
        for label, renderer in (("cell walk", uvr.vtkCellWalkRayCaster()),
                                ("marched reference", uvr.vtkMarchedVolumeReference())):
            renderer.SetInputData(grid)
            renderer.SetVolumeProperty(prop)
            renderer.SetCamera(camera)
            renderer.SetSize(256, 256)  # 256 tiles or rows: several bands on up to 8 threads
            if label == "marched reference":
                renderer.SetStepsPerDiagonal(50)  # the events are checked here, not the picture
            events = Events(renderer)
            T.check(renderer.Render(), "%s: renders" % label)
            f = events.fractions
            T.check(events.names[0] == "StartEvent" and events.names[-1] == "EndEvent"
                    and events.names.count("StartEvent") == 1 and events.names.count("EndEvent") == 1,
                    "%s: StartEvent first, EndEvent last, once each" % label)
            T.check(len(f) >= 5 and f[0] == 0.0 and f[-1] == 1.0 and all(a < b for a, b in zip(f, f[1:])),
                    "%s: %d progress events rising from 0 to 1 (%s)"
                    % (label, len(f), ", ".join("%.2f" % x for x in f)))
            T.check(events.threads == {threading.get_ident()} and renderer.GetProgress() == 1.0,
                    "%s: every event from the calling thread; GetProgress() %.2f" % (label, renderer.GetProgress()))


if __name__ == "__main__":
    T.main()
