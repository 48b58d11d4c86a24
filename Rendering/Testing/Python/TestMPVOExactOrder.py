"""vtkMPVOVisibilitySort's IMAGE_SPACE_EXACT mode against the brute-force ray check.

On SPX, Blunt Fin, Combustor, a block with a tunnel through it (a ring: cells see each other
across the hole), two slabs with a gap, and the 60^3 wavelet (1.08M tets), from perspective
and parallel views, each of the modes MPVO, MPVONC and IMAGE_SPACE_EXACT sorts the mesh, and:
(a) its order has no interior face the wrong way round (CountOrderViolations), no cycle breaks;
(b) along the rays through a grid of pixel centres of the exact mode's sample grid, every tet
    each ray meets is found by brute force (CountRayOrderViolations: a box reject, then the
    exact ray-tet interval; no adjacency, no cell walk), and consecutive pairs with the
    farther cell not drawn first are counted. Asserted 0 for IMAGE_SPACE_EXACT; printed for
    the others, and on the non-convex meshes MPVO must show some (so the check can see them).
"""
import functools
import time
import types

import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.vtkCommonCore import vtkSMPTools

Sort = uvr.vtkMPVOVisibilitySort
MODES = (("MPVO", Sort.MPVO), ("MPVONC", Sort.MPVONC), ("exact", Sort.IMAGE_SPACE_EXACT))
VIEWS = ((30.0, 20.0, False), (-60.0, 70.0, False), (200.0, 35.0, True), (95.0, -25.0, True))
SAMPLES = (320, 240)  # the sample grid: not square, so the aspect ratio is exercised

# label: (mesh, rays per side of the ray check, views)
MESHES = {"SPX": (lambda: data.load(T.data("SPX.vtu"))[0], 32, VIEWS),
          "Blunt Fin": (lambda: data.load(T.data("bluntfinxyz.bin"))[0], 24, VIEWS),
          "Combustor": (lambda: data.load(T.data("combxyz.bin"))[0], 24, VIEWS),
          # a tunnel along z through a 12^3 block: a ring
          "ring": (lambda: scene.wavelet_without(12, lambda i, j, k: 4 <= i <= 7 and 3 <= j <= 8), 48, VIEWS),
          # two slabs, z < 4 and z >= 7
          "two slabs": (lambda: scene.wavelet_without(10, lambda i, j, k: 4 <= k <= 6), 48, VIEWS),
          "wavelet 60^3": (lambda: scene.wavelet(60), 12, VIEWS[::2])}
NON_CONVEX = ("SPX", "ring", "two slabs")


@functools.lru_cache(maxsize=None)
def mesh(label):
    return MESHES[label][0]()


@functools.lru_cache(maxsize=None)
def measure(label):
    """Sorts one mesh in every mode from every view and runs the ray check (printing the figures),
    once: the per-mesh test and the non-convex total both use it."""
    grid, (_, rays, views) = mesh(label), MESHES[label]
    sorts = {}
    for name, mode in MODES:
        sort = Sort()
        sort.SetSortMode(mode)
        sort.SetSampleResolution(*SAMPLES)
        sort.SetInput(grid)
        sorts[name] = sort
    totals = dict((name, 0) for name, _ in MODES)
    pairs_seen, faces_ok, breaks, extra, exact_time, check_time = 0, True, 0, 0, 0.0, 0.0
    for az, el, parallel in views:
        camera = scene.standard_camera(grid.GetBounds(), az, el, parallel=parallel)
        view = "%s az %g el %g %s" % (label, az, el, "parallel" if parallel else "perspective")
        counts = []
        for name, _ in MODES:
            sort = sorts[name]
            sort.SetCamera(camera)
            sort.InitTraversal()
            if name == "exact":
                exact_time = max(exact_time, sort.GetLastSortTime())
                extra += sort.GetNumberOfExtraRelations()
            faces = sort.CountOrderViolations()
            breaks += sort.GetNumberOfCycleBreaks()
            faces_ok &= faces == 0
            start = time.perf_counter()
            wrong = sort.CountRayOrderViolations(rays, rays)
            check_time += time.perf_counter() - start
            pairs_seen = max(pairs_seen, sort.GetRayCheckPairs())
            totals[name] += wrong
            counts.append("%s %d" % (name, wrong))
            T.figure("%s: %s ray-check violations (of %d pairs)" % (view, name, sort.GetRayCheckPairs()), wrong)
        print("  %s: %s" % (view, ", ".join(counts)))
    tets = grid.GetNumberOfCells()
    T.figure("%s: exact sort, slowest view (s), %d tets, %dx%d samples" % ((label, tets) + SAMPLES), exact_time)
    T.figure("%s: ray checks (s, %d of them)" % (label, len(views) * len(MODES)), check_time)
    return types.SimpleNamespace(tets=tets, totals=totals, pairs_seen=pairs_seen, faces_ok=faces_ok, breaks=breaks,
                                 extra=extra)


def check_mesh(label):
    m = measure(label)
    _, rays, views = MESHES[label]
    T.check(m.faces_ok and m.breaks == 0,
            "%s (%d tets): no face violations and no cycle breaks in any mode, %d views (breaks %d)"
            % (label, m.tets, len(views), m.breaks))
    T.check(m.pairs_seen > 10 * rays, "%s: the ray check saw consecutive cells (%d pairs in one view)"
            % (label, m.pairs_seen))
    T.check(m.totals["exact"] == 0,
            "%s: exact mode, 0 ray-check violations over %d views of %dx%d rays (MPVO %d, MPVONC %d; "
            "%d boundary relations)" % (label, len(views), rays, rays, m.totals["MPVO"], m.totals["MPVONC"], m.extra))
    if label == "wavelet 60^3":
        T.check(m.extra == 0, "%s: convex, so no boundary relations (%d)" % (label, m.extra))


class TestMPVOExactOrder(T.TestCase):
    def setUp(self):
        super().setUp()
        vtkSMPTools.SetBackend("STDThread")  # a test that switches the backend may have failed half way

    def test_spx(self):
        check_mesh("SPX")

    def test_blunt_fin(self):
        check_mesh("Blunt Fin")

    def test_combustor(self):
        check_mesh("Combustor")

    def test_ring(self):
        check_mesh("ring")

    def test_two_slabs(self):
        check_mesh("two slabs")

    def test_wavelet_60(self):
        check_mesh("wavelet 60^3")

    def test_mpvo_misorders_non_convex_meshes(self):
        nonconvex_mpvo = sum(measure(label).totals["MPVO"] for label in NON_CONVEX)
        T.check(nonconvex_mpvo > 0, "MPVO misorders cells along rays on the non-convex meshes (%d ray pairs): "
                "the check sees what the exact mode fixes" % nonconvex_mpvo)

    def test_threads(self):
        # The exact mode's boundary relations do not depend on the threads.
        grid = mesh("ring")
        camera = scene.standard_camera(grid.GetBounds(), 30.0, 20.0)
        orders = {}
        for backend in ("Sequential", "STDThread"):
            vtkSMPTools.SetBackend(backend)
            sort = Sort()
            sort.SetSortMode(Sort.IMAGE_SPACE_EXACT)
            sort.SetInput(grid)
            sort.SetCamera(camera)
            sort.InitTraversal()
            batches = []
            batch = sort.GetNextCells()
            while batch is not None:
                batches.extend(batch.GetValue(i) for i in range(batch.GetNumberOfTuples()))
                batch = sort.GetNextCells()
            orders[backend] = (batches, sort.GetNumberOfExtraRelations())
        T.check(orders["Sequential"] == orders["STDThread"] and orders["STDThread"][1] > 0,
                "ring: the exact order and its %d boundary relations are the same with Sequential and STDThread"
                % orders["STDThread"][1])

    def test_default_sample_grid(self):
        T.check(Sort().GetSampleResolution() == (512, 512), "the default sample grid is 512 x 512")


if __name__ == "__main__":
    T.main()
