"""Generated meshes with the awkward features of real CFD and FEM meshes, for the stress tests.

Every generator returns a vtkUnstructuredGrid of linear cells with a point array "s" that is a
smooth function of the coordinates, so duplicated points carry equal values and the marched
reference of the mesh is the picture the mesh should give.
"""
import math

from vtkmodules.util.vtkConstants import VTK_HEXAHEDRON
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid

HEX_CORNERS = ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1))


def field(x, y, z):
    return math.sin(2.0 * x) + 0.8 * math.cos(1.5 * y + 0.5 * z) + 0.3 * z


def _grid(coordinates, hexes, value=field):
    """Unstructured hexahedra from a point list and 8-id cells; "s" = value(point)."""
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetDataTypeToDouble()
    scalars = vtkDoubleArray()
    scalars.SetName("s")
    for p in coordinates:
        points.InsertNextPoint(*p)
        scalars.InsertNextValue(value(*p))
    grid.SetPoints(points)
    grid.GetPointData().SetScalars(scalars)
    for cell in hexes:
        grid.InsertNextCell(VTK_HEXAHEDRON, 8, list(cell))
    return grid


def o_grid(nr=4, nt=16, nz=5, r0=0.5, r1=1.0, height=1.0, pole=False):
    """A cylinder around the z axis as a structured O-grid: points (r_i, theta_j, z_k) with the seam
    theta = 0 = 2 pi given twice (j = 0 and j = nt have their own ids, as a structured grid writes
    them). pole=True starts the radius at 0: the cells at i = 0 collapse onto the axis (a singular
    line with nt coincident copies of every axis point)."""
    start = 0.0 if pole else r0
    coordinates, index = [], {}
    for i in range(nr + 1):
        r = start + (r1 - start) * i / nr
        for j in range(nt + 1):
            t = 2.0 * math.pi * j / nt if j < nt else 2.0 * math.pi
            # the seam's second copy gets theta = 2 pi, whose sine is not exactly 0: use the first copy's
            c, s = (math.cos(t), math.sin(t)) if j < nt else (1.0, 0.0)
            for k in range(nz + 1):
                index[i, j, k] = len(coordinates)
                coordinates.append((r * c, r * s, height * k / nz))
    hexes = [[index[i + a, j + b, k + c] for a, b, c in HEX_CORNERS]
             for i in range(nr) for j in range(nt) for k in range(nz)]
    return _grid(coordinates, hexes)


def glued_blocks(n=6, seam=None):
    """An n^3 box of unit hexes (slightly sheared) in two blocks meeting at x = seam (n // 2 by
    default) whose shared points are duplicated: blocks glued without merging."""
    seam = n // 2 if seam is None else seam
    coordinates, index = [], {}
    for block, (lo, hi) in enumerate(((0, seam), (seam, n))):
        for i in range(lo, hi + 1):
            for j in range(n + 1):
                for k in range(n + 1):
                    index[block, i, j, k] = len(coordinates)
                    coordinates.append((i / n, (j + 0.1 * i * i / n) / n, k / n))
    hexes = [[index[(0 if i < seam else 1, i + a, j + b, k + c)] for a, b, c in HEX_CORNERS]
             for i in range(n) for j in range(n) for k in range(n)]
    return _grid(coordinates, hexes)


def moved(grid, scale=1.0, offset=(0.0, 0.0, 0.0)):
    """The grid with its points at scale * p + offset (the scalars stay): geo-referenced meshes
    (offset 1e6), micro-scale ones (scale 1e-6), cells of 1e-9."""
    out = vtkUnstructuredGrid()
    out.DeepCopy(grid)
    points = vtkPoints()
    points.SetDataTypeToDouble()
    source = grid.GetPoints()
    for p in range(source.GetNumberOfPoints()):
        x = source.GetPoint(p)
        points.InsertNextPoint(*(scale * x[k] + offset[k] for k in range(3)))
    out.SetPoints(points)
    return out


def slab(n=10, layers=10, aspect=1000.0):
    """n x n x layers hexahedra, each aspect times wider than thick (a boundary-layer mesh)."""
    h = 1.0 / n
    dz = h / aspect
    coordinates, index = [], {}
    for i in range(n + 1):
        for j in range(n + 1):
            for k in range(layers + 1):
                index[i, j, k] = len(coordinates)
                coordinates.append((i * h, j * h, k * dz))
    hexes = [[index[i + a, j + b, k + c] for a, b, c in HEX_CORNERS]
             for i in range(n) for j in range(n) for k in range(layers)]
    return _grid(coordinates, hexes, value=lambda x, y, z: field(x, y, 0.0))


def with_non_finite(grid, every=7):
    """A copy of the grid whose scalar "s" is NaN, +Inf and -Inf in turn at every `every`-th point,
    and the grid without the cells that use any of those points (the picture it should give)."""
    from vtkmodules.vtkCommonCore import vtkIdList
    from vtkmodules.vtkFiltersCore import vtkExtractCells
    out = vtkUnstructuredGrid()
    out.DeepCopy(grid)
    scalars = out.GetPointData().GetArray("s")
    bad = set()
    specials = (float("nan"), float("inf"), float("-inf"))
    for n, p in enumerate(range(3, out.GetNumberOfPoints(), every)):
        scalars.SetValue(p, specials[n % 3])
        bad.add(p)
    keep = vtkIdList()
    ids = vtkIdList()
    for c in range(out.GetNumberOfCells()):
        out.GetCellPoints(c, ids)
        if not any(ids.GetId(k) in bad for k in range(ids.GetNumberOfIds())):
            keep.InsertNextId(c)
    extract = vtkExtractCells()
    extract.SetInputData(out)
    extract.SetCellList(keep)
    extract.Update()
    return out, extract.GetOutput()


def corpus():
    """(file name, grid) of the stress corpus in Testing/Data/Stress (Scripts/generate-stress-meshes.py)."""
    return [
        ("ogrid-seam", o_grid()),
        ("glued-blocks", glued_blocks()),
        ("pole", o_grid(nr=4, nt=12, nz=4, pole=True)),
        ("aspect-1000", slab()),
        ("offset-1e6", moved(glued_blocks(), offset=(1e6, -2e6, 1e6))),
        ("scaled-1e-6", moved(o_grid(nr=3, nt=12, nz=3), scale=1e-6)),
        ("cells-1e-9", moved(glued_blocks(4), scale=4e-9)),
    ]
