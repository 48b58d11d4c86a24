"""vtkMPVOVisibilitySort: the MPVO order against VTK's vtkCellCenterDepthSort.

1. Face order. On SPX, Blunt Fin, Combustor, a 20^3 and a 60^3 wavelet (1.08M tets), 3
   perspective and 2 parallel views: the MPVO order puts no interior face's cells the wrong
   way round (at most the cycle-break count where there are breaks), counted by the kernel and
   recounted independently from the drained GetNextCells batches; vtkCellCenterDepthSort's
   order has many such faces on every mesh. FRONT_TO_BACK is the reverse; a model transform
   moves the eye into model coordinates (the order is right for the untransformed view).
2. Bad input: a non-tetrahedral cell is an error naming the cell, and no cells come back;
   duplicated seams are joined (ordered across) without a warning, non-manifold faces are
   warned about once per mesh; degenerate tets
   are ordered without a word.
3. VTK's vtkProjectedTetrahedraMapper with this sort (SetVisibilitySort) against the marched
   reference, SPX, Blunt Fin, Combustor, 128x128, standard view, two-point opacity, beside the
   same mapper with its default vtkCellCenterDepthSort. The orders differ on thousands of faces,
   yet the images differ by at most 2/255 per channel and the PSNRs by under 0.1 dB either way
   (adjacent thin cells of low opacity commute almost exactly in the over operator): what is
   asserted is that MPVO is within 0.5 dB on each, and the images within 3/255. The image-space
   exact mode (sample grid = the window's pixels) is stated beside them; its order must have no
   ray violations.
"""
import functools

import numpy as np

import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkObject, vtkPoints, vtkSMPTools
from vtkmodules.vtkCommonDataModel import VTK_TETRA, VTK_TRIANGLE, vtkUnstructuredGrid
from vtkmodules.vtkCommonTransforms import vtkTransform
from vtkmodules.vtkRenderingCore import vtkCamera, vtkCellCenterDepthSort
from vtkmodules.vtkRenderingVolume import vtkProjectedTetrahedraMapper

Sort = uvr.vtkMPVOVisibilitySort
VIEWS = ((30.0, 20.0, False), (120.0, -40.0, False), (-60.0, 70.0, False),
         (200.0, 35.0, True), (-75.0, -15.0, True))


def drain(sort):
    """Every id from GetNextCells (InitTraversal already called), as one numpy array."""
    parts = []
    batch = sort.GetNextCells()
    while batch is not None:
        parts.append(numpy_support.vtk_to_numpy(batch).copy())
        batch = sort.GetNextCells()
    return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)


def as_id_array(values):
    return numpy_support.numpy_to_vtkIdTypeArray(np.ascontiguousarray(values, dtype=np.int64), deep=1)


def eye_of(camera):
    """What the order is relative to, in model coordinates with an identity model transform."""
    if camera.GetParallelProjection():
        return camera.GetDirectionOfProjection()
    return camera.GetPosition()


def violations(grid, order, camera):
    return Sort.CountOrderViolationsOf(grid, as_id_array(order), eye_of(camera),
                                       bool(camera.GetParallelProjection()))


# 1. Face order on real meshes, with the face tests on threads.
MESHES = {"SPX": lambda: data.load(T.data("SPX.vtu"))[0],
          "Blunt Fin": lambda: data.load(T.data("bluntfinxyz.bin"))[0],
          "Combustor": lambda: data.load(T.data("combxyz.bin"))[0],
          "wavelet 20^3": lambda: scene.wavelet(20),
          "wavelet 60^3": lambda: scene.wavelet(60)}


@functools.lru_cache(maxsize=None)
def mesh(label):
    """One of MESHES, built once for every test that uses it."""
    return MESHES[label]()


def check_face_order(label):
    grid = mesh(label)
    # MPVONC (the default, serial) and MPVO (sorted from both ends on two threads).
    for mode in ("MPVONC", "MPVO"):
        check_face_order_mode("%s, %s" % (label, mode), grid, mode)


def check_face_order_mode(label, grid, mode):
    mpvo = Sort()
    getattr(mpvo, "SetSortModeTo" + mode)()
    mpvo.SetInput(grid)
    mpvo.SetMaxCellsReturned(1000)
    ccds = vtkCellCenterDepthSort()
    ccds.SetInput(grid)
    ccds.SetMaxCellsReturned(1000)
    ncells = grid.GetNumberOfCells()
    total_ccds, worst, exact, permutations, build = 0, 0, True, True, None
    for az, el, parallel in VIEWS:
        camera = scene.standard_camera(grid.GetBounds(), az, el, parallel=parallel)
        mpvo.SetCamera(camera)
        mpvo.InitTraversal()
        order = drain(mpvo)
        build = mpvo.GetAdjacencyBuildTime() if build is None else build  # 0 once cached
        breaks = mpvo.GetNumberOfCycleBreaks()
        own = mpvo.CountOrderViolations()
        recount = violations(grid, order, camera)
        permutations &= len(order) == ncells and len(np.unique(order)) == ncells
        exact &= own == recount and own <= breaks
        worst = max(worst, own)
        ccds.SetCamera(camera)
        ccds.InitTraversal()
        vtk_order = drain(ccds)
        vtk_violations = violations(grid, vtk_order, camera)
        total_ccds += vtk_violations
        view = "%s az %g el %g %s" % (label, az, el, "parallel" if parallel else "perspective")
        T.figure("%s: MPVO face violations (cycle breaks %d)" % (view, breaks), own)
        T.figure("%s: vtkCellCenterDepthSort face violations" % view, vtk_violations)
    T.figure("%s: MPVO adjacency build (s), %d tets" % (label, ncells), build)
    T.figure("%s: MPVO sort, last view (s)" % label, mpvo.GetLastSortTime())
    T.check(permutations, "%s: every MPVO order is a permutation of the %d cells" % (label, ncells))
    T.check(exact, "%s: MPVO face violations (max %d over %d views) are 0 or at most the cycle breaks, "
            "and an independent recount of the drained batches agrees" % (label, worst, len(VIEWS)))
    T.check(total_ccds > 100 * (worst + 1),
            "%s: vtkCellCenterDepthSort has many face violations (%d over %d views, MPVO at most %d per view)"
            % (label, total_ccds, len(VIEWS), worst))


# 2. Bad input.
def tet_grid(points, tets, extra_cell=None):
    grid = vtkUnstructuredGrid()
    pts = vtkPoints()
    for p in points:
        pts.InsertNextPoint(*p)
    grid.SetPoints(pts)
    grid.Allocate(len(tets) + 1)
    for tet in tets:
        grid.InsertNextCell(VTK_TETRA, 4, tet)
    if extra_cell:
        grid.InsertNextCell(extra_cell[0], len(extra_cell[1]), extra_cell[1])
    return grid


def traverse(grid, times=2):
    sort = Sort()
    messages = T.Messages(sort)
    sort.SetInput(grid)
    sort.SetCamera(scene.standard_camera(grid.GetBounds()))
    orders = []
    for _ in range(times):
        sort.InitTraversal()
        orders.append(drain(sort))
    return sort, messages, orders


BASE = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0.2, 0.2, 1), (0.3, 0.3, -1)]


# 3. VTK's projected tetrahedra with either sort, against the marched reference.
def check_projected_tetrahedra(label, filename):
    vtkObject.GlobalWarningDisplayOff()
    grid, name, association = data.load(T.data(filename))
    camera = scene.standard_camera(grid.GetBounds())
    prop = scene.standard_property(grid, "two-point", name=name)
    reference = scene.reference(grid, prop, camera, array=name)
    results, pixels = {}, {}
    mpvo = Sort()
    exact = Sort()
    exact.SetSortModeToImageSpaceExact()
    exact.SetSampleResolution(128, 128)  # the window's pixels
    for sort_name in ("vtkCellCenterDepthSort", "MPVO", "MPVO image-space exact"):
        mapper = vtkProjectedTetrahedraMapper()
        if sort_name == "MPVO":
            mapper.SetVisibilitySort(mpvo)
        elif sort_name != "vtkCellCenterDepthSort":
            mapper.SetVisibilitySort(exact)
        image = scene.render_image(grid, mapper, prop, camera, name, association)
        results[sort_name] = scene.psnr(reference, image)
        pixels[sort_name] = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).astype(int)
        T.figure("%s two-point, VTK PT with %s: PSNR (dB)" % (label, sort_name), results[sort_name])
    difference = int(np.abs(pixels["MPVO"] - pixels["vtkCellCenterDepthSort"]).max())
    gain = results["MPVO"] - results["vtkCellCenterDepthSort"]
    T.figure("%s two-point, VTK PT: PSNR with MPVO minus with vtkCellCenterDepthSort (dB)" % label, gain)
    T.figure("%s two-point, VTK PT: largest pixel difference between the two sorts (/255)" % label, difference)
    T.check(mpvo.CountOrderViolations() == 0 and mpvo.GetNumberOfCycleBreaks() == 0,
            "%s: the mapper drove the MPVO sort, and its last order has no face violations" % label)
    T.check(gain > -0.5, "%s: VTK PT with MPVO within 0.5 dB of vtkCellCenterDepthSort (%+.3f dB)" % (label, gain))
    T.check(difference <= 3, "%s: the two sorts' images differ by at most 3/255 (%d)" % (label, difference))
    T.check(exact.CountRayOrderViolations(32, 32) == 0 and exact.GetRayCheckPairs() > 0,
            "%s: the mapper drove the exact sort, and its last order has no ray violations" % label)
    T.check(results["MPVO image-space exact"] > results["MPVO"] - 0.5,
            "%s: VTK PT with the exact sort within 0.5 dB of plain MPVO or better (%+.3f dB)"
            % (label, results["MPVO image-space exact"] - results["MPVO"]))


class TestMPVOVisibilitySort(T.TestCase):
    def setUp(self):
        super().setUp()
        # The face tests on threads (a test that switches the backend may have failed half way).
        vtkSMPTools.SetBackend("STDThread")

    def hear_messages(self):
        """Section 2 hears the sort's messages: the observers see them only while this is on."""
        vtkObject.GlobalWarningDisplayOn()
        self.addCleanup(vtkObject.GlobalWarningDisplayOff)

    # 1. Face order on real meshes, with the face tests on threads.
    def test_face_order_spx(self):
        check_face_order("SPX")

    def test_face_order_blunt_fin(self):
        check_face_order("Blunt Fin")

    def test_face_order_combustor(self):
        check_face_order("Combustor")

    def test_face_order_wavelet_20(self):
        check_face_order("wavelet 20^3")

    def test_face_order_wavelet_60(self):
        check_face_order("wavelet 60^3")

    def test_order_independent_of_backend(self):
        # The face tests and the two ends of the sort run on vtkSMPTools threads: the order must not
        # depend on the backend.
        label = "wavelet 60^3"
        grid = mesh(label)
        camera = scene.standard_camera(grid.GetBounds())
        for mode in ("MPVONC", "MPVO", "MPVONCDeferBoundary"):
            by_backend = {}
            for backend in ("Sequential", "STDThread"):
                vtkSMPTools.SetBackend(backend)
                sort = Sort()
                getattr(sort, "SetSortModeTo" + mode)()
                sort.SetInput(grid)
                sort.SetCamera(camera)
                sort.InitTraversal()
                by_backend[backend] = (drain(sort), sort.GetNumberOfEdgeOnFaces(),
                                       vtkSMPTools.GetEstimatedNumberOfThreads())
            T.check(np.array_equal(by_backend["Sequential"][0], by_backend["STDThread"][0])
                    and by_backend["Sequential"][1] == by_backend["STDThread"][1],
                    "%s, %s: the same order and edge-on count with Sequential and STDThread (%d threads)"
                    % (label, mode, by_backend["STDThread"][2]))
        vtkSMPTools.SetBackend("STDThread")

    def test_batches_and_front_to_back(self):
        # FRONT_TO_BACK is the reverse; batches respect MaxCellsReturned.
        grid = mesh("SPX")
        camera = scene.standard_camera(grid.GetBounds())
        sort = Sort()
        sort.SetInput(grid)
        sort.SetCamera(camera)
        sort.SetMaxCellsReturned(777)
        sort.InitTraversal()
        sizes = []
        batch = sort.GetNextCells()
        back_to_front = []
        while batch is not None:
            sizes.append(batch.GetNumberOfTuples())
            back_to_front.extend(batch.GetValue(i) for i in range(batch.GetNumberOfTuples()))
            batch = sort.GetNextCells()
        T.check(max(sizes) == 777 and sum(sizes) == grid.GetNumberOfCells(),
                "batches of at most MaxCellsReturned (%d batches, largest %d)" % (len(sizes), max(sizes)))
        sort.SetDirectionToFrontToBack()
        sort.InitTraversal()
        front_to_back = drain(sort)
        T.check(list(front_to_back) == back_to_front[::-1], "FRONT_TO_BACK gives the reverse order")
        T.check(sort.GetNextCells() is None, "GetNextCells gives None once drained")

    def test_model_transform(self):
        # Sorting in model coordinates with the camera moved along with the model gives an order
        # right for the untransformed view.
        grid = mesh("SPX")
        transform = vtkTransform()
        transform.Translate(3.0, -1.0, 2.0)
        transform.RotateWXYZ(37.0, 0.3, 0.8, -0.5)
        transform.Scale(2.0, 0.5, 1.5)  # non-uniform: directions must go through the inverse's linear part
        model = transform.GetMatrix()
        for parallel in (False, True):
            camera = scene.standard_camera(grid.GetBounds(), 50.0, 30.0, parallel=parallel)
            moved = vtkCamera()
            moved.DeepCopy(camera)
            moved.SetPosition(transform.TransformPoint(camera.GetPosition()))
            moved.SetFocalPoint(transform.TransformPoint(camera.GetFocalPoint()))
            sort = Sort()
            sort.SetInput(grid)
            sort.SetModelTransform(model)
            sort.SetCamera(moved)
            sort.InitTraversal()
            count = violations(grid, drain(sort), camera)
            T.check(count == 0, "model transform, %s: the order has %d face violations in model coordinates"
                    % ("parallel" if parallel else "perspective", count))

    # 2. Bad input.
    def test_non_tetrahedral_cells(self):
        self.hear_messages()
        sort, messages, orders = traverse(tet_grid(BASE, [(3, 0, 1, 2), (1, 2, 0, 4)], (VTK_TRIANGLE, (0, 1, 2))))
        T.check(len(orders[-1]) == 0, "a triangle among the tets: no cells returned")
        T.check(len(messages.errors) >= 1 and "Cell 2" in messages.errors[0] and "vtkTriangle" in messages.errors[0],
                "a triangle among the tets: the error names cell 2 and its type (%s)"
                % (messages.errors[0].strip().splitlines()[-1] if messages.errors else "no error"))
        hexes = scene.wavelet(3, tetrahedralize=False)
        sort, messages, orders = traverse(hexes, 1)
        T.check(len(orders[-1]) == 0 and len(messages.errors) == 1 and "Cell 0" in messages.errors[0],
                "hexahedral input: one error naming cell 0, no cells")

    def test_duplicated_seam(self):
        # Two tets glued by coordinates but not by ids (a duplicated seam): counted, joined without a
        # word, and ordered across the joined face (tet 0 lies above it, tet 1 below); counted again
        # after the mesh changes.
        self.hear_messages()
        duplicated = tet_grid(BASE + [(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(3, 0, 1, 2), (6, 7, 5, 4)])
        sort, messages, orders = traverse(duplicated, 3)
        T.check(len(messages.warnings) == 0 and sort.GetNumberOfDuplicateBoundaryFaces() == 2,
                "duplicate points: the seam is counted (%d coincident boundary faces) and joined without a warning "
                "(%s)" % (sort.GetNumberOfDuplicateBoundaryFaces(), messages.warnings))
        T.check(all(sorted(o) == [0, 1] for o in orders), "duplicate points: both cells returned")
        for eye, expected in (((0.3, 0.3, 6.0), [1, 0]), ((0.3, 0.3, -6.0), [0, 1])):
            camera = vtkCamera()
            camera.SetPosition(*eye)
            camera.SetFocalPoint(0.3, 0.3, 0.0)
            camera.SetViewUp(0, 1, 0)
            sort.SetCamera(camera)
            sort.SetSortMode(Sort.MPVO)
            sort.InitTraversal()
            order = list(drain(sort))
            T.check(order == expected and sort.CountOrderViolations() == 0,
                    "duplicate points, eye at z = %g: the order %s crosses the joined face (%s expected)"
                    % (eye[2], order, expected))
        duplicated.GetPoints().SetPoint(0, 0.0, 0.0, 0.0)
        duplicated.GetPoints().Modified()
        sort.InitTraversal()
        T.check(len(messages.warnings) == 0 and sort.GetAdjacencyBuildTime() > 0
                and sort.GetNumberOfDuplicateBoundaryFaces() == 2,
                "duplicate points: the adjacency is rebuilt once the points change, the seam joined again")
        sort.InitTraversal()
        T.check(sort.GetAdjacencyBuildTime() == 0, "an unchanged mesh keeps its adjacency")

    def test_non_manifold_face(self):
        # Three tets on one triangle: non-manifold, warned once.
        self.hear_messages()
        sort, messages, orders = traverse(tet_grid(BASE + [(0.1, 0.1, 2)],
                                                   [(3, 0, 1, 2), (1, 2, 0, 4), (0, 1, 2, 5)]), 2)
        T.check(len(messages.warnings) == 1 and sort.GetNumberOfNonManifoldFaces() == 1
                and "more than two tets" in messages.warnings[0],
                "non-manifold face: one warning over 2 traversals")
        T.check(sorted(orders[-1]) == [0, 1, 2], "non-manifold face: every cell returned")

    def test_degenerate_tets(self):
        # Flat, repeated ids. No message, every cell once.
        # (0.5, 0.1, 0.5) lies in the face (0, 1, 3) of the first tet: a flat tet glued to it.
        self.hear_messages()
        sort, messages, orders = traverse(tet_grid(BASE + [(0.5, 0.1, 0.5)],
                                                   [(3, 0, 1, 2), (1, 2, 0, 4), (0, 1, 3, 5), (0, 0, 1, 3)]), 1)
        T.check(not messages.errors and not messages.warnings and sorted(orders[-1]) == [0, 1, 2, 3],
                "degenerate tets: no message, every cell returned once")

    # 3. VTK's projected tetrahedra with either sort, against the marched reference.
    def test_projected_tetrahedra_spx(self):
        check_projected_tetrahedra("SPX", "SPX.vtu")

    def test_projected_tetrahedra_blunt_fin(self):
        check_projected_tetrahedra("Blunt Fin", "bluntfinxyz.bin")

    def test_projected_tetrahedra_combustor(self):
        check_projected_tetrahedra("Combustor", "combxyz.bin")


if __name__ == "__main__":
    T.main()
