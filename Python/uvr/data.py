"""Loading every file format UVR ships test data in, as a vtkUnstructuredGrid.

load(path) reads .vtu, .pvtu, legacy .vtk, Exodus II (.ex2, .exo, .e), PLOT3D
pairs (a *xyz.bin grid whose solution *q.bin sits beside it) and AVS UCD
(.inp), and returns an unstructured grid with only its 3D cells. Problems are
raised as LoadError with a one-line message that names the file and the
problem; nothing here crashes on bad input.
"""
import math
import os

from vtkmodules.vtkCommonDataModel import (
    vtkDataObject, vtkDataSet, vtkImageData, vtkRectilinearGrid, vtkStructuredGrid,
    vtkUnstructuredGrid, vtkCompositeDataSet, vtkCellTypes)
from vtkmodules.vtkFiltersCore import vtkAppendFilter


class LoadError(RuntimeError):
    """A file UVR cannot render, with the reason."""


def _read_xml(path, parallel):
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    if parallel:
        from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader
        reader = vtkXMLPUnstructuredGridReader()
    else:
        reader = vtkXMLUnstructuredGridReader()
    if not reader.CanReadFile(path):
        raise LoadError("%s: not a readable VTK XML unstructured grid" % path)
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutputDataObject(0)


def _read_legacy(path):
    from vtkmodules.vtkIOLegacy import vtkDataSetReader
    reader = vtkDataSetReader()
    reader.SetFileName(path)
    reader.ReadAllScalarsOn()
    reader.ReadAllVectorsOn()
    reader.ReadAllFieldsOn()
    if not reader.IsFileValid("unstructured_grid") and reader.OpenVTKFile() == 0:
        raise LoadError("%s: not a readable legacy VTK file" % path)
    reader.Update()
    output = reader.GetOutput()
    if output is None:
        raise LoadError("%s: not a readable legacy VTK file" % path)
    return output


def _read_exodus(path, time_step=None):
    from vtkmodules.vtkIOExodus import vtkExodusIIReader
    reader = vtkExodusIIReader()
    if not reader.CanReadFile(path):
        raise LoadError("%s: not a readable Exodus II file" % path)
    reader.SetFileName(path)
    reader.UpdateInformation()
    if time_step is not None:
        steps = reader.GetNumberOfTimeSteps()
        if not 0 <= time_step < max(steps, 1):
            raise LoadError("%s: time step %d does not exist (the file has %d: 0 to %d)"
                            % (path, time_step, steps, max(steps - 1, 0)))
        reader.SetTimeStep(time_step)
    for kind in (vtkExodusIIReader.NODAL, vtkExodusIIReader.ELEM_BLOCK):
        for i in range(reader.GetNumberOfObjectArrays(kind)):
            reader.SetObjectArrayStatus(kind, i, 1)
    reader.Update()
    return reader.GetOutputDataObject(0)


def _read_plot3d(path):
    from vtkmodules.vtkIOParallel import vtkMultiBlockPLOT3DReader
    directory, name = os.path.split(path)
    if name.endswith("xyz.bin"):
        grid, solution = path, os.path.join(directory, name[:-len("xyz.bin")] + "q.bin")
    else:
        grid, solution = os.path.join(directory, name[:-len("q.bin")] + "xyz.bin"), path
    if not os.path.exists(grid):
        raise LoadError("%s: the PLOT3D grid file %s is missing" % (path, grid))
    reader = vtkMultiBlockPLOT3DReader()
    reader.SetXYZFileName(grid)
    if os.path.exists(solution):
        reader.SetQFileName(solution)
    reader.AutoDetectFormatOn()
    # Density can be constant in a PLOT3D solution: pressure is always informative.
    reader.SetScalarFunctionNumber(110)
    reader.SetVectorFunctionNumber(200)
    reader.AddFunction(153)
    reader.Update()
    output = reader.GetOutput()
    if output.GetNumberOfBlocks() == 1:
        return output.GetBlock(0)  # keep the structured grid: it splits with the parity rule
    return output


def read_avs_ucd(path):
    """AVS UCD text (.inp), read directly: VTK's vtkAVSucdReader was seen to crash on SPX."""
    from vtkmodules.vtkCommonCore import vtkPoints, vtkDoubleArray, vtkIdList
    from vtkmodules.vtkCommonDataModel import VTK_TETRA, VTK_HEXAHEDRON, VTK_WEDGE, VTK_PYRAMID
    types = {"tet": (VTK_TETRA, 4), "hex": (VTK_HEXAHEDRON, 8), "prism": (VTK_WEDGE, 6),
             "pyr": (VTK_PYRAMID, 5)}
    with open(path) as stream:
        tokens = iter(stream.read().split("\n"))
        lines = [line for line in tokens if line.strip() and not line.startswith("#")]
    try:
        header = lines[0].split()
        npoints, ncells, nnode_data, ncell_data = (int(v) for v in header[:4])
        points = vtkPoints()
        points.SetDataTypeToDouble()
        index = {}
        for k in range(npoints):
            fields = lines[1 + k].split()
            index[int(fields[0])] = k
            points.InsertNextPoint(float(fields[1]), float(fields[2]), float(fields[3]))
        grid = vtkUnstructuredGrid()
        grid.SetPoints(points)
        ids = vtkIdList()
        skipped = 0
        for k in range(ncells):
            fields = lines[1 + npoints + k].split()
            kind = fields[2]
            if kind not in types:
                skipped += 1
                continue
            cell_type, count = types[kind]
            ids.Reset()
            for value in fields[3:3 + count]:
                ids.InsertNextId(index[int(value)])
            grid.InsertNextCell(cell_type, ids)
        row = 1 + npoints + ncells
        if nnode_data > 0:
            counts = [int(v) for v in lines[row].split()]
            names = [lines[row + 1 + c].split(",")[0].strip() for c in range(counts[0])]
            row += 1 + counts[0]
            arrays = []
            for c, name in enumerate(names):
                array = vtkDoubleArray()
                array.SetName(name)
                array.SetNumberOfComponents(counts[1 + c])
                array.SetNumberOfTuples(npoints)
                arrays.append(array)
            for k in range(npoints):
                values = [float(v) for v in lines[row + k].split()[1:]]
                offset = 0
                for c, array in enumerate(arrays):
                    width = counts[1 + c]
                    for j in range(width):
                        array.SetComponent(index[int(lines[row + k].split()[0])], j, values[offset + j])
                    offset += width
            for array in arrays:
                grid.GetPointData().AddArray(array)
            grid.GetPointData().SetActiveScalars(names[0])
    except (IndexError, ValueError, KeyError) as error:
        raise LoadError("%s: malformed AVS UCD file (%s)" % (path, error))
    return grid


def _to_unstructured(data, path):
    """Any dataset or composite of datasets, merged into one vtkUnstructuredGrid."""
    if data is None:
        raise LoadError("%s: the reader returned nothing" % path)
    if isinstance(data, vtkUnstructuredGrid):
        return data
    if data.IsA("vtkCompositeDataSet"):
        append = vtkAppendFilter()
        append.MergePointsOn()
        iterator = data.NewIterator()
        iterator.InitTraversal()
        blocks = 0
        while not iterator.IsDoneWithTraversal():
            block = iterator.GetCurrentDataObject()
            if block is not None and block.IsA("vtkDataSet") and block.GetNumberOfCells() > 0:
                append.AddInputData(block)
                blocks += 1
            iterator.GoToNextItem()
        if blocks == 0:
            raise LoadError("%s: no cells in any block" % path)
        append.Update()
        return append.GetOutput()
    if data.IsA("vtkDataSet"):
        append = vtkAppendFilter()
        append.AddInputData(data)
        append.Update()
        return append.GetOutput()
    raise LoadError("%s: holds a %s, not a dataset" % (path, data.GetClassName()))


def read(path, keep_structured=False, time_step=None):
    """The file as VTK's readers give it, merged into one unstructured grid (all cell types).

    With keep_structured, a structured dataset (a PLOT3D grid) is returned as it is.
    """
    if not os.path.exists(path):
        raise LoadError("%s: no such file" % path)
    lower = path.lower()
    if lower.endswith(".vtu"):
        data = _read_xml(path, parallel=False)
    elif lower.endswith(".pvtu"):
        data = _read_xml(path, parallel=True)
    elif lower.endswith(".vtk"):
        data = _read_legacy(path)
    elif lower.endswith((".ex2", ".exo", ".e", ".exii", ".g")):
        data = _read_exodus(path, time_step)
    elif lower.endswith(("xyz.bin", "q.bin")):
        data = _read_plot3d(path)
    elif lower.endswith(".inp"):
        data = read_avs_ucd(path)
    else:
        raise LoadError("%s: unknown format (expected .vtu, .pvtu, .vtk, .ex2/.exo, "
                        "PLOT3D *xyz.bin/*q.bin or .inp)" % path)
    if time_step and not lower.endswith((".ex2", ".exo", ".e", ".exii", ".g")):
        raise LoadError("%s: has no time steps (--time-step %d)" % (path, time_step))
    if keep_structured and data is not None and data.IsA("vtkDataSet") and \
            not data.IsA("vtkUnstructuredGrid") and not data.IsA("vtkPolyData"):
        return data
    return _to_unstructured(data, path)


def tetrahedralize(grid, merge_points=False):
    """Split every 3D cell into positively oriented tetrahedra, crack-free (vtkCrackFreeTetrahedralize).

    Any vtkDataSet; structured grids take the filter's fast path. 2D/1D/0D cells are dropped.
    With merge_points, coincident points are merged first, so duplicated seams close.
    """
    from uvr import vtkCrackFreeTetrahedralize
    split = vtkCrackFreeTetrahedralize()
    split.SetInputData(grid)
    split.SetMergePoints(merge_points)
    split.Update()
    return split.GetOutput()


def verify_report(grid_tets, original=None):
    """One paragraph on a tetrahedral grid, from vtkTetMeshVerifier (original: the unsplit input)."""
    from uvr import vtkTetMeshVerifier
    verifier = vtkTetMeshVerifier()
    clean = verifier.Verify(grid_tets, original)
    if not clean and original is not None and verifier.GetCoincidentBoundaryTriangles() == 0 \
            and verifier.GetBoundaryMismatch() > 0:
        # A MergePoints split numbers seams by their merged ids: compare through coincident points.
        merged = vtkTetMeshVerifier()
        merged.SetMergeCoincidentPoints(True)
        if merged.Verify(grid_tets, original):
            verifier, clean = merged, True
    text = "Mesh check: %s." % verifier.GetSummary()
    if original is not None:
        text += " Its boundary was compared triangle by triangle with the input's boundary (%d triangles);" \
                " %d cracks, %d uncovered input triangles." % (
                    verifier.GetOriginalBoundaryTriangles(), verifier.GetCracks(), verifier.GetUncoveredBoundary())
    if verifier.GetCoincidentBoundaryTriangles():
        text += " %d boundary triangles lie on other boundary triangles through duplicated points:" \
                " an unmerged seam, which renders as a crack (split with merge_points=True)." % \
                verifier.GetCoincidentBoundaryTriangles()
    if verifier.GetNonManifoldTriangles() or verifier.GetSameSideTriangles():
        text += " Some tets overlap (%d non-manifold, %d same-side triangles), usually from self-intersecting" \
                " input cells." % (verifier.GetNonManifoldTriangles(), verifier.GetSameSideTriangles())
    text += " Verdict: %s." % ("conforming, positively oriented, crack-free" if clean else "NOT clean")
    return text


def pick_array(grid, name=None):
    """(array name, 'point' or 'cell') of the scalar to render; LoadError when there is none."""
    pd, cd = grid.GetPointData(), grid.GetCellData()
    if name:
        if pd.GetArray(name) is not None:
            return name, "point"
        if cd.GetArray(name) is not None:
            return name, "cell"
        available = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())] + \
                    [cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())]
        raise LoadError("no array named '%s' (available: %s)" % (name, ", ".join(
            a for a in available if a) or "none"))
    if pd.GetScalars() is not None and pd.GetScalars().GetName():
        return pd.GetScalars().GetName(), "point"
    for i in range(pd.GetNumberOfArrays()):
        array = pd.GetArray(i)
        if array is not None and array.GetName() and not array.GetName().startswith("vtk"):
            return array.GetName(), "point"
    for i in range(cd.GetNumberOfArrays()):
        array = cd.GetArray(i)
        if array is not None and array.GetName() and not array.GetName().startswith(("vtk", "Object")):
            return array.GetName(), "cell"
    raise LoadError("no scalar array to render")


NATIVE_CELL_TYPES = (10, 11, 12, 13, 14)  # tetrahedron, voxel, hexahedron, wedge, pyramid


def only_native_cells(grid):
    """Whether every cell is one UVR's cell walk takes as it is (NATIVE_CELL_TYPES)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import numpy as np
    types = grid.GetCellTypesArray() if grid.IsA("vtkUnstructuredGrid") else None
    return types is not None and grid.GetNumberOfCells() > 0 and \
        bool(np.isin(vtk_to_numpy(types), NATIVE_CELL_TYPES).all())


def load(path, array=None, merge_points=False, original=None, time_step=None, split=True):
    """(grid with the chosen array active, array name, association).

    With split (the default) the grid holds only tetrahedra, as VTK's unstructured mappers need.
    Without, a file of tetrahedra, voxels, hexahedra, wedges and pyramids keeps its cells as they
    are (UVR's cell walk and reference take them, with their own interpolation); other cells are
    split all the same. Raises LoadError when the file has no 3D cells or no usable scalar array.
    merge_points merges coincident points before the split (closes duplicated seams). A list passed
    as original receives the grid before the split, for vtkTetMeshVerifier. time_step (0, 1, ...)
    picks a step of a file with time steps.
    """
    grid = read(path, keep_structured=split, time_step=time_step)
    if original is not None:
        original.append(grid)
    if grid.GetNumberOfCells() == 0:
        raise LoadError("%s: no cells" % path)
    # One split for every kind of input: structured grids take the splitter's fast path, and
    # 2D, 1D and 0D cells are dropped there.
    if split or merge_points or not only_native_cells(grid):
        grid = tetrahedralize(grid, merge_points)
    if grid.GetNumberOfCells() == 0:
        raise LoadError("%s: no 3D (volume) cells" % path)
    try:
        name, association = pick_array(grid, array)
    except LoadError as error:
        raise LoadError("%s: %s" % (path, error))
    data = grid.GetPointData() if association == "point" else grid.GetCellData()
    data.SetActiveScalars(name)
    scalars = data.GetArray(name)
    # NaN and +-Inf (divergence, masked cells) are transparent; only an array without one finite
    # value is refused.
    lo, hi = scalars.GetFiniteRange(-1 if scalars.GetNumberOfComponents() > 1 else 0)
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        raise LoadError("%s: array '%s' has no finite values" % (path, name))
    return grid, name, association
