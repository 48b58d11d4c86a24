"""vtkCrackFreeTetrahedralize on every test mesh, checked by vtkTetMeshVerifier: no cracks, no
inverted tets, exact volumes where faces are planar; randomized glued meshes of jittered hexes,
wedges and pyramids with shuffled ids; bad cells warn and count; duplicated seams are reported and
closed by MergePoints; the rendered split matches vtkDataSetTriangleFilter's (PSNR >= 45 dB)."""
import random
import time

import numpy as np
import uvrtesting as T
import uvr
from uvr import data as uvr_data
from uvr import scene
from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints, vtkIdList
from vtkmodules.vtkCommonDataModel import (
    vtkUnstructuredGrid, vtkCellArray, VTK_TETRA, VTK_HEXAHEDRON, VTK_WEDGE, VTK_PYRAMID)
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter

# --- Face planarity, to know where the volume must be exact -------------------------------------
QUAD_FACES = {
    12: [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)],
    13: [(0, 3, 4, 1), (1, 4, 5, 2), (2, 5, 3, 0)],
    14: [(0, 3, 2, 1)],
    15: [tuple(range(5)), tuple(range(5, 10))] + [(i, (i + 1) % 5, 5 + (i + 1) % 5, 5 + i) for i in range(5)],
    16: [tuple(range(6)), tuple(range(6, 12))] + [(i, (i + 1) % 6, 6 + (i + 1) % 6, 6 + i) for i in range(6)],
}
NODES = {12: 8, 13: 6, 14: 5, 15: 10, 16: 12}


def _deviation(P):
    """P: (m, k, 3) polygons; largest out-of-plane distance over the diameter, per polygon."""
    c = P.mean(axis=1, keepdims=True)
    Q = np.roll(P, -1, axis=1)
    n = np.stack([((P[..., 1] - Q[..., 1]) * (P[..., 2] + Q[..., 2])).sum(1),
                  ((P[..., 2] - Q[..., 2]) * (P[..., 0] + Q[..., 0])).sum(1),
                  ((P[..., 0] - Q[..., 0]) * (P[..., 1] + Q[..., 1])).sum(1)], axis=1)
    norm = np.linalg.norm(n, axis=1)
    norm[norm == 0] = 1
    n /= norm[:, None]
    d = np.abs(((P - c) * n[:, None, :]).sum(axis=2)).max(axis=1)
    diam = np.linalg.norm(P.max(axis=1) - P.min(axis=1), axis=1)
    diam[diam == 0] = 1
    return d / diam


def max_nonplanarity(grid):
    """Largest relative deviation of a polygon face with 4+ nodes from its plane (0: all planar)."""
    pts = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    conn = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).astype(np.int64)
    offs = vtk_to_numpy(grid.GetCells().GetOffsetsArray()).astype(np.int64)
    types = vtk_to_numpy(grid.GetCellTypesArray())
    worst = 0.0
    for t, faces in QUAD_FACES.items():
        sel = np.nonzero(types == t)[0]
        if len(sel):
            ids = conn[offs[sel][:, None] + np.arange(NODES[t])[None, :]]
            for f in faces:
                worst = max(worst, float(_deviation(pts[ids[:, list(f)]]).max()))
    for c in np.nonzero(types == 42)[0]:
        stream = vtkIdList()
        grid.GetFaceStream(int(c), stream)
        s = [stream.GetId(i) for i in range(stream.GetNumberOfIds())]
        k = 1
        for _ in range(s[0]):
            n = s[k]
            if n >= 4:
                worst = max(worst, float(_deviation(pts[np.array(s[k + 1:k + 1 + n])][None])[0]))
            k += 1 + n
    return worst


def cell_volume(grid):
    """Sum of |cell volume| by VTK's own cell integration (independent of this split)."""
    sizes = vtkCellSizeFilter()
    sizes.SetInputData(grid)
    sizes.ComputeVertexCountOff()
    sizes.ComputeLengthOff()
    sizes.ComputeAreaOff()
    sizes.Update()
    return float(np.abs(vtk_to_numpy(sizes.GetOutput().GetCellData().GetArray("Volume"))).sum())


def split(grid, merge=False):
    f = uvr.vtkCrackFreeTetrahedralize()
    f.SetInputData(grid)
    f.SetMergePoints(merge)
    warnings = []
    f.AddObserver("WarningEvent", lambda obj, event: warnings.append(event))
    f.Update()
    return f, f.GetOutput(), warnings


def verify(tets, original, merge=False):
    v = uvr.vtkTetMeshVerifier()
    v.SetMergeCoincidentPoints(merge)
    v.Verify(tets, original)
    return v


# --- 1. Every test mesh ------------------------------------------------------------------------
# Meshes whose own cells overlap: their worst cells have no valid split (reported, not hidden).
SELF_INTERSECTING = {"can.vtu"}


def check_mesh(name):
    """Split one test mesh (and its structured form, for the grid files) and verify the tets."""
    variants = [("unstructured", uvr_data.read(T.data(name)))]
    if name.endswith("xyz.bin"):
        variants.append(("structured", uvr_data.read(T.data(name), keep_structured=True)))
    outputs, volumes = {}, {}
    for kind, grid in variants:
        label = "%s (%s)" % (name, kind)
        start = time.perf_counter()
        f, tets, _ = split(grid)
        seconds = time.perf_counter() - start
        v = verify(tets, grid)
        outputs[kind] = tets
        volumes[kind] = v.GetTotalVolume()
        print("      %s: %s" % (label, f.GetReport()))
        print("      %s: %s" % (label, v.GetSummary()))
        T.check(tets.GetNumberOfCells() > 0 and tets.IsHomogeneous() and tets.GetCellType(0) == VTK_TETRA,
                "%s: tetrahedra only" % label)
        T.check(v.GetCracks() == 0 and v.GetUncoveredBoundary() == 0,
                "%s: boundary equals the input's (cracks %d, uncovered %d)" % (
                    label, v.GetCracks(), v.GetUncoveredBoundary()))
        T.check(v.GetInvertedTets() == 0 and v.GetZeroVolumeTets() == 0 and v.GetInvalidTets() == 0,
                "%s: no inverted, flat or invalid tets (%d, %d, %d)" % (
                    label, v.GetInvertedTets(), v.GetZeroVolumeTets(), v.GetInvalidTets()))
        if name in SELF_INTERSECTING:
            T.check(f.GetNumberOfFailedCells() > 0, "%s: its self-intersecting cells are counted (%d)" % (
                label, f.GetNumberOfFailedCells()))
            T.figure("%s failed (self-intersecting) cells" % name, f.GetNumberOfFailedCells())
            T.figure("%s overlapping triangles (non-manifold + same-side)" % name,
                     v.GetNonManifoldTriangles() + v.GetSameSideTriangles())
        else:
            T.check(v.GetNonManifoldTriangles() == 0 and v.GetSameSideTriangles() == 0,
                    "%s: manifold, no overlap (%d, %d)" % (
                        label, v.GetNonManifoldTriangles(), v.GetSameSideTriangles()))
            T.check(f.GetNumberOfFailedCells() == 0, "%s: no failed cells (%d)" % (label, f.GetNumberOfFailedCells()))
        ids = vtk_to_numpy(tets.GetCellData().GetArray("vtkOriginalCellIds"))
        T.check(len(ids) == tets.GetNumberOfCells() and ids.min() >= 0 and ids.max() < grid.GetNumberOfCells(),
                "%s: vtkOriginalCellIds maps every tet to an input cell" % label)
        T.figure("%s split seconds" % label, seconds, "s")
    unstructured = variants[0][1]
    reference = cell_volume(unstructured)
    difference = abs(volumes["unstructured"] - reference) / reference
    nonplanar = max_nonplanarity(unstructured)
    if nonplanar < 1e-12:
        T.check(difference < 1e-9, "%s: planar faces, volume exact (relative difference %.2e)" % (name, difference))
    else:
        T.figure("%s volume difference (non-planar faces, %.1e)" % (name, nonplanar), 1e6 * difference, "ppm")
    if "structured" in outputs:
        a = vtk_to_numpy(outputs["structured"].GetCells().GetConnectivityArray())
        b = vtk_to_numpy(outputs["unstructured"].GetCells().GetConnectivityArray())
        T.check(a.shape == b.shape and (a == b).all(),
                "%s: the structured fast path gives exactly the general path's tets" % name)


# A Schoenhardt prism as a VTK_POLYHEDRON has no split without an interior point: the Steiner
# point gets point data interpolated from the polyhedron's nodes.
def schoenhardt(twist, diagonal):
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    for z, turn in ((0.0, 0.0), (1.0, twist)):
        for i in range(3):
            a = 2 * np.pi * i / 3 + turn
            points.InsertNextPoint(np.cos(a), np.sin(a), z)
    grid.SetPoints(points)
    faces = [[0, 2, 1], [3, 4, 5]]
    for i in range(3):
        j = (i + 1) % 3
        faces += [[i, j, 3 + j], [i, 3 + j, 3 + i]] if diagonal else [[i, j, 3 + i], [j, 3 + j, 3 + i]]
    stream = []
    for f in faces:
        stream += [3] + f
    ids = vtkIdList()  # a polyhedron is inserted as its face stream: nfaces, then (n, ids...) per face
    for value in [len(faces)] + stream:
        ids.InsertNextId(value)
    grid.InsertNextCell(42, ids)
    scalars = numpy_to_vtk(np.array([float(i * i) for i in range(6)]), deep=True)
    scalars.SetName("s")
    grid.GetPointData().SetScalars(scalars)
    p = [np.array(points.GetPoint(i)) for i in range(6)]
    volume = abs(sum(np.dot(p[a], np.cross(p[b], p[c])) for a, b, c in faces)) / 6.0  # divergence theorem
    return grid, volume


# --- 2. Randomized glued meshes ----------------------------------------------------------------
def random_mesh(seed, n=12, jitter=0.15):
    """n^3 cubes; per column all hexes/pyramid-sextets, or all wedge pairs (so faces match);
    interior points jittered, ids shuffled, node orders rotated, some cells mirrored."""
    rng = np.random.default_rng(seed)
    lattice = np.stack(np.meshgrid(np.arange(n + 1), np.arange(n + 1), np.arange(n + 1), indexing="ij"),
                       axis=-1).reshape(-1, 3).astype(float)
    inner = np.all((lattice > 0) & (lattice < n), axis=1)
    lattice[inner] += rng.uniform(-jitter, jitter, (inner.sum(), 3))
    pts = list(map(tuple, lattice))

    def pid(i, j, k):
        return (i * (n + 1) + j) * (n + 1) + k

    cells = []
    for i in range(n):
        for j in range(n):
            column = rng.integers(3)  # 0 hex/pyramids, 1 and 2 wedge pairs along either diagonal
            for k in range(n):
                h = [pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k),
                     pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1), pid(i, j + 1, k + 1)]
                if column == 0 and rng.random() < 0.7:
                    r = int(rng.integers(4))  # rotate the node order about the cube's axis
                    cells.append((VTK_HEXAHEDRON, h[r:4] + h[:r] + h[4 + r:] + h[4:4 + r]))
                elif column == 0:
                    centre = np.mean([pts[p] for p in h], axis=0) + rng.uniform(-0.05, 0.05, 3)
                    pts.append(tuple(centre))
                    apex = len(pts) - 1
                    for base in ([0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]):
                        # the pyramid's base is listed clockwise from outside; VTK wants it towards the apex
                        q = [h[b] for b in base][::-1]
                        r = int(rng.integers(4))
                        cells.append((VTK_PYRAMID, q[r:] + q[:r] + [apex]))
                else:
                    if column == 1:
                        wedges = ([0, 1, 2, 4, 5, 6], [0, 2, 3, 4, 6, 7])
                    else:
                        wedges = ([1, 2, 3, 5, 6, 7], [1, 3, 0, 5, 7, 4])
                    for w in wedges:
                        ids = [h[x] for x in w]
                        # VTK wedge: the first triangle points into the cell (0,1,2 then 3,4,5)
                        cells.append((VTK_WEDGE, ids[:3][::-1] + ids[3:][::-1]))
    # Mirror a few cells: reversed orientation must be detected and fixed.
    mirrored = 0
    for c in rng.choice(len(cells), size=len(cells) // 20, replace=False):
        t, ids = cells[c]
        if t == VTK_HEXAHEDRON:
            cells[c] = (t, ids[4:] + ids[:4])
        elif t == VTK_WEDGE:
            cells[c] = (t, ids[3:] + ids[:3])
        else:
            cells[c] = (t, ids[:4][::-1] + ids[4:])
        mirrored += 1
    perm = rng.permutation(len(pts))  # new id of old point p
    new_pts = np.empty((len(pts), 3))
    new_pts[perm] = np.array(pts)
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetData(numpy_to_vtk(new_pts, deep=True))
    grid.SetPoints(points)
    order = rng.permutation(len(cells))
    grid.Allocate(len(cells))
    for c in order:
        t, ids = cells[c]
        grid.InsertNextCell(t, len(ids), [int(perm[p]) for p in ids])
    return grid, mirrored, n ** 3


# --- 3. Duplicated seams: reported, and closed by MergePoints -----------------------------------
def two_halves(n=6):
    """An n^3 box of hexes cut at x = n/2 into two blocks whose shared points are duplicated."""
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    index = {}
    for half in (0, 1):
        for i in range(half * n // 2, (half + 1) * n // 2 + 1):
            for j in range(n + 1):
                for k in range(n + 1):
                    index[half, i, j, k] = points.InsertNextPoint(i, j + 0.1 * i * i / n, k)
    grid.SetPoints(points)
    for i in range(n):
        half = 0 if i < n // 2 else 1
        for j in range(n):
            for k in range(n):
                c = [(i, j, k), (i + 1, j, k), (i + 1, j + 1, k), (i, j + 1, k),
                     (i, j, k + 1), (i + 1, j, k + 1), (i + 1, j + 1, k + 1), (i, j + 1, k + 1)]
                grid.InsertNextCell(VTK_HEXAHEDRON, 8, [index[(half,) + q] for q in c])
    return grid


def check_seam(label, grid):
    f, tets, warnings = split(grid)
    v = verify(tets, grid)
    T.check(f.GetNumberOfCoincidentBoundaryFaces() > 0 and v.GetCoincidentBoundaryTriangles() > 0 and not v.GetClean()
            and len(warnings) > 0,
            "%s, unmerged: the seam is reported (%d coincident faces, %d coincident triangles, warned)" % (
                label, f.GetNumberOfCoincidentBoundaryFaces(), v.GetCoincidentBoundaryTriangles()))
    f, tets, _ = split(grid, merge=True)
    v = verify(tets, grid, merge=True)
    T.check(f.GetNumberOfMergedPoints() > 0 and v.GetCoincidentBoundaryTriangles() == 0 and v.GetClean(),
            "%s, MergePoints: %d points merged, seam closed (%s)" % (
                label, f.GetNumberOfMergedPoints(), v.GetSummary()))
    T.check(f.GetNumberOfCoincidentBoundaryFaces() == 0, "%s, MergePoints: no coincident faces left" % label)


class TestCrackFreeTetrahedralize(T.TestCase):
    # 1. Every test mesh.
    def test_hexa(self):
        check_mesh("hexa.vtk")

    def test_disk_out_ref(self):
        check_mesh("disk_out_ref.ex2")

    def test_can(self):
        check_mesh("can.vtu")

    def test_angular_sector(self):
        check_mesh("AngularSector.vtk")

    def test_penta_hexa(self):
        check_mesh("PentaHexa.vtk")

    def test_polyhedron2pieces(self):
        check_mesh("polyhedron2pieces.vtu")

    def test_mesh_fs8(self):
        check_mesh("mesh_fs8.exo")

    def test_ugrid_ex(self):
        check_mesh("uGridEx.vtk")

    def test_bracket_quadratic_tets(self):
        check_mesh("bracket_quadratic_tets.vtu")

    def test_cylinder_quadratic(self):
        check_mesh("CylinderQuadratic.vtk")

    def test_cylinder_linear(self):
        check_mesh("CylinderLinear.vtk")

    def test_blunt_fin(self):
        check_mesh("bluntfinxyz.bin")

    def test_combustor(self):
        check_mesh("combxyz.bin")

    def test_cell_counts(self):
        # Lower-dimensional cells are dropped and counted; quadratic tets give 8 tets each.
        f, _, _ = split(uvr_data.read(T.data("uGridEx.vtk")))
        T.check(f.GetNumberOfDroppedCells() == 8,
                "uGridEx.vtk: 8 lower-dimensional cells dropped (%d)" % f.GetNumberOfDroppedCells())
        f, tets, _ = split(uvr_data.read(T.data("CylinderQuadratic.vtk")))
        T.check(tets.GetNumberOfCells() == 8 * 1522, "CylinderQuadratic.vtk: 8 tets per quadratic tet")
        f, tets, _ = split(uvr_data.read(T.data("mesh_fs8.exo")))
        T.check(f.GetNumberOfMirroredCells() == 1344,
                "mesh_fs8.exo: its mirrored wedges are counted and reoriented (%d)" % f.GetNumberOfMirroredCells())

    def test_point_and_cell_data(self):
        # Point data passes through; cell data is copied to every tet of its cell.
        disk = uvr_data.read(T.data("disk_out_ref.ex2"))
        f, tets, _ = split(disk)
        T.check(tets.GetPointData().GetNumberOfArrays() == disk.GetPointData().GetNumberOfArrays() and
                tets.GetNumberOfPoints() == disk.GetNumberOfPoints(), "disk_out_ref.ex2: point data passed through")
        orig = vtk_to_numpy(tets.GetCellData().GetArray("vtkOriginalCellIds"))
        for i in range(disk.GetCellData().GetNumberOfArrays()):
            a_in = disk.GetCellData().GetArray(i)
            a_out = tets.GetCellData().GetArray(disk.GetCellData().GetArrayName(i))
            if a_in is not None and a_out is not None:
                T.check((vtk_to_numpy(a_out) == vtk_to_numpy(a_in)[orig]).all(),
                        "disk_out_ref.ex2: cell array %s copied to the tets" % a_in.GetName())

    def test_schoenhardt_steiner_point(self):
        steiner_found = False
        for twist in (np.pi / 6, -np.pi / 6):
            for diagonal in (True, False):
                prism, prism_volume = schoenhardt(twist, diagonal)
                f, tets, _ = split(prism)
                if f.GetNumberOfSteinerPoints() == 0:
                    continue
                steiner_found = True
                v = verify(tets, prism)
                values = vtk_to_numpy(tets.GetPointData().GetArray("s"))
                T.check(v.GetClean() and abs(v.GetTotalVolume() - prism_volume) < 1e-12,
                        "Schoenhardt polyhedron: clean split with %d Steiner point(s) (%s)" % (
                            f.GetNumberOfSteinerPoints(), v.GetSummary()))
                T.check(len(values) == 6 + f.GetNumberOfSteinerPoints() and values[6:].min() > 0
                        and values[6:].max() < 25,
                        "Schoenhardt polyhedron: Steiner point data interpolated from the nodes (%s)" % values[6:])
        T.check(steiner_found, "a Schoenhardt polyhedron needs a Steiner point")

    # 2. Randomized glued meshes.
    def test_randomized_meshes(self):
        total_cells = 0
        for seed in range(6):
            grid, mirrored, volume = random_mesh(seed)
            f, tets, warnings = split(grid)
            v = verify(tets, grid)
            total_cells += grid.GetNumberOfCells()
            ok = v.GetClean() and f.GetNumberOfFailedCells() == 0 and abs(v.GetTotalVolume() - volume) < 1e-9 * volume
            T.check(ok, "random mesh %d (%d cells): verifier clean, volume %.12g == %d (%s)" % (
                seed, grid.GetNumberOfCells(), v.GetTotalVolume(), volume, v.GetSummary()))
            T.check(f.GetNumberOfMirroredCells() >= mirrored,
                    "random mesh %d: %d mirrored cells found (%d mirrored)" % (
                        seed, f.GetNumberOfMirroredCells(), mirrored))
        T.figure("randomized meshes: cells split and verified", total_cells)

    def test_self_intersecting_cells(self):
        # A bow-tied hexahedron and a folded wedge give a warning and a count.
        grid, _, _ = random_mesh(99, n=4)
        bad = vtkUnstructuredGrid()
        bad.DeepCopy(grid)
        points = bad.GetPoints()
        base = points.GetNumberOfPoints()
        for p in [(10, 0, 0), (11, 0, 0), (11, 1, 0), (10, 1, 0), (10, 0, 1), (11, 0, 1), (10, 1, 1), (11, 1, 1),
                  (20, 0, 0), (21, 0, 0), (20, 1, 0), (21, 1, 1), (20, 1, 1), (20, 0, 1)]:
            points.InsertNextPoint(p)
        bad.InsertNextCell(VTK_HEXAHEDRON, 8, [base + k for k in range(8)])  # top face is a bow tie
        bad.InsertNextCell(VTK_WEDGE, 6, [base + 8 + k for k in range(6)])  # top triangle folded over
        bad.InsertNextCell(VTK_TETRA, 4, [base, base + 1, base + 2, base + 3])  # flat tet
        f, tets, warnings = split(bad)
        T.check(f.GetNumberOfFailedCells() + f.GetNumberOfFallbackCells() >= 2
                and f.GetNumberOfZeroVolumeTetsDropped() >= 1,
                "self-intersecting cells are counted (fallback %d, failed %d, zero-volume %d)" % (
                    f.GetNumberOfFallbackCells(), f.GetNumberOfFailedCells(), f.GetNumberOfZeroVolumeTetsDropped()))
        T.check(f.GetNumberOfFailedCells() == 0 or len(warnings) > 0,
                "failed cells come with a warning (%d)" % len(warnings))
        T.check(tets.GetNumberOfCells() > 0, "the rest of the mesh is split (%d tets)" % tets.GetNumberOfCells())

    # 3. Duplicated seams: reported, and closed by MergePoints.
    def test_seam_two_glued_halves(self):
        check_seam("two glued halves", two_halves())

    def test_seam_angular_sector(self):
        check_seam("AngularSector.vtk", uvr_data.read(T.data("AngularSector.vtk")))

    # 4. Rendering: the split of a hexahedral mesh beside vtkDataSetTriangleFilter's.
    def test_rendered_split(self):
        hexa = uvr_data.read(T.data("hexa.vtk"))
        _, ours, _ = split(hexa)
        theirs = vtkDataSetTriangleFilter()
        theirs.SetInputData(hexa)
        theirs.TetrahedraOnlyOn()
        theirs.Update()
        prop = scene.standard_property(hexa)
        camera = scene.standard_camera(hexa.GetBounds())
        image_ours = scene.reference(ours, prop, camera)
        image_theirs = scene.reference(theirs.GetOutput(), prop, camera)
        value = scene.psnr(image_theirs, image_ours)
        T.figure("hexa.vtk: PSNR of UVR's split vs vtkDataSetTriangleFilter's (marched reference)", value, "dB")
        T.check(value >= 45.0, "hexa.vtk: rendered splits agree, PSNR %.1f dB >= 45" % value)


if __name__ == "__main__":
    T.main()
