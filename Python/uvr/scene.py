"""The standard scene of UVR's tests and benchmark, the same in every test, tool and figure.

Colour ramp (0.23,0.30,0.75) -> (0.87,0.87,0.87) -> (0.71,0.02,0.15) over the
scalar range, or uniform red; opacity "uniform", "two-point" (0 to 0.3) or
"five-point" (0, 0.02, 0.15, 0.05, 0.6 at 0, 0.3, 0.6, 0.8, 1 of the range);
ScalarOpacityUnitDistance = bounding-box diagonal / 50; white background;
camera ResetCamera, Azimuth 30, Elevation 20.
"""
import math
import os
import time

from vtkmodules.vtkCommonCore import vtkObject
from vtkmodules.vtkRenderingCore import (
    vtkCamera, vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume,
    vtkVolumeProperty, vtkWindowToImageFilter)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (registers the OpenGL render window)
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401  (registers OpenGL volume mappers)

OPACITY_FUNCTIONS = ("uniform", "two-point", "five-point")


def diagonal(bounds):
    return math.sqrt(sum((bounds[2 * a + 1] - bounds[2 * a]) ** 2 for a in range(3)))


def scalar_range(grid, name=None):
    data = grid.GetPointData()
    array = data.GetArray(name) if name else data.GetScalars()
    if array is None:
        data = grid.GetCellData()
        array = data.GetArray(name) if name else data.GetScalars()
    lo, hi = array.GetFiniteRange(0)  # NaN and +-Inf are transparent: they set no range
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        lo, hi = 0.0, 1.0
    if hi <= lo:
        hi = lo + 1.0
    return lo, hi


def make_property(value_range, opacity="two-point", color="ramp", unit_distance=1.0):
    lo, hi = value_range
    ctf = vtkColorTransferFunction()
    if color == "red":
        ctf.AddRGBPoint(lo, 1.0, 0.0, 0.0)
        ctf.AddRGBPoint(hi, 1.0, 0.0, 0.0)
    else:
        ctf.AddRGBPoint(lo, 0.23, 0.30, 0.75)
        ctf.AddRGBPoint(0.5 * (lo + hi), 0.87, 0.87, 0.87)
        ctf.AddRGBPoint(hi, 0.71, 0.02, 0.15)
    otf = vtkPiecewiseFunction()
    if opacity == "uniform":
        otf.AddPoint(lo, 0.3)
        otf.AddPoint(hi, 0.3)
    elif opacity == "two-point":
        otf.AddPoint(lo, 0.0)
        otf.AddPoint(hi, 0.3)
    elif opacity == "five-point":
        for fraction, value in zip((0, 0.3, 0.6, 0.8, 1.0), (0, 0.02, 0.15, 0.05, 0.6)):
            otf.AddPoint(lo + fraction * (hi - lo), value)
    else:
        raise ValueError("opacity must be one of %s" % (OPACITY_FUNCTIONS,))
    prop = vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetScalarOpacityUnitDistance(unit_distance)
    prop.ShadeOff()
    prop.SetInterpolationTypeToLinear()
    return prop


def standard_property(grid, opacity="two-point", color="ramp", name=None):
    return make_property(scalar_range(grid, name), opacity, color, diagonal(grid.GetBounds()) / 50.0)


def standard_camera(bounds, azimuth=30.0, elevation=20.0, parallel=False, zoom=1.0):
    """The camera of VTK's ResetCamera on bounds, turned by azimuth and elevation."""
    renderer = vtkRenderer()
    camera = renderer.GetActiveCamera()
    camera.SetParallelProjection(parallel)
    renderer.ResetCamera(bounds)
    camera.Azimuth(azimuth)
    camera.Elevation(elevation)
    camera.OrthogonalizeViewUp()
    camera.Zoom(zoom)
    renderer.ResetCameraClippingRange(bounds)
    result = vtkCamera()
    result.DeepCopy(camera)
    return result


UVR_MAPPERS = ("uvr", "uvr-gl", "uvr-gl-st", "uvr-avg", "uvr-gl-avg")


def make_mapper(name):
    """A mapper by its short name: UVR's (uvr: Backend AUTO, uvr-gl: OPENGL, uvr-gl-st: OPENGL
    with ProjectionMethod SHIRLEY_TUCHMAN, -avg: Averaged integration) or one of VTK's
    (make_vtk_mapper)."""
    if name not in UVR_MAPPERS:
        return make_vtk_mapper(name)
    from uvr import vtkMPVOProjectedTetrahedraMapper
    mapper = vtkMPVOProjectedTetrahedraMapper()
    if name.startswith("uvr-gl"):
        mapper.SetBackendToOpenGL()
    if name.startswith("uvr-gl-st"):
        mapper.SetProjectionMethodToShirleyTuchman()
    if name.endswith("-avg"):
        mapper.SetIntegrationModeToAveraged()
    return mapper


def make_vtk_mapper(name):
    """One of VTK's own unstructured mappers by its short name: pt, raycast, zsweep."""
    from vtkmodules.vtkRenderingVolume import (
        vtkProjectedTetrahedraMapper, vtkUnstructuredGridVolumeRayCastMapper,
        vtkUnstructuredGridVolumeZSweepMapper)
    mappers = {"pt": vtkProjectedTetrahedraMapper,
               "raycast": vtkUnstructuredGridVolumeRayCastMapper,
               "zsweep": vtkUnstructuredGridVolumeZSweepMapper}
    if name not in mappers:
        raise ValueError("unknown mapper '%s' (one of %s)" % (name, ", ".join(sorted(mappers))))
    return mappers[name]()


class Window:
    """An off-screen render window holding one volume, for tests and the benchmark."""

    def __init__(self, grid, mapper, prop, size=(128, 128), background=(1.0, 1.0, 1.0),
                 array=None, association="point"):
        self.mapper = mapper
        mapper.SetInputData(grid)
        if array:
            mapper.SelectScalarArray(array)
            if association == "cell":
                mapper.SetScalarModeToUseCellFieldData()
            else:
                mapper.SetScalarModeToUsePointFieldData()
        self.volume = vtkVolume()
        self.volume.SetMapper(mapper)
        self.volume.SetProperty(prop)
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(*background)
        self.renderer.AddVolume(self.volume)
        self.window = vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.SetSize(*size)
        self.window.AddRenderer(self.renderer)
        self.window.SetMultiSamples(0)

    def render(self, camera):
        self.renderer.GetActiveCamera().DeepCopy(camera)
        start = time.perf_counter()
        self.window.Render()
        return time.perf_counter() - start

    def image(self):
        grab = vtkWindowToImageFilter()
        grab.SetInput(self.window)
        grab.SetInputBufferTypeToRGB()
        grab.ReadFrontBufferOff()
        grab.Update()
        from vtkmodules.vtkCommonDataModel import vtkImageData
        image = vtkImageData()
        image.DeepCopy(grab.GetOutput())
        return image

    def close(self):
        self.window.Finalize()


def render_image(grid, mapper, prop, camera, array=None, association="point", size=(128, 128)):
    """One frame of the scene through a mapper, in an off-screen Window: the RGB image."""
    window = Window(grid, mapper, prop, size, array=array, association=association)
    window.render(camera)
    image = window.image()
    window.close()
    return image


# Blend mode names (uvr-render --blend) and their values (vtkVolumeRayCaster::BlendModes, the
# mapper's likewise: vtkVolumeMapper's and UVR's ABSORPTION_BLEND).
BLEND_MODES = {"composite": 0, "maximum": 1, "minimum": 2, "average": 3, "additive": 4, "absorption": 16}


def reference(grid, prop, camera, size=(128, 128), steps=1000, array=None, blend="composite",
              average_range=None, observe=None):
    """The marched reference image (vtkMarchedVolumeReference) of the scene; observe(renderer), if
    given, may add observers (progress)."""
    from uvr import vtkMarchedVolumeReference
    marcher = vtkMarchedVolumeReference()
    if observe:
        observe(marcher)
    marcher.SetBlendMode(BLEND_MODES[blend])
    if average_range:
        marcher.SetAverageIPScalarRange(*average_range)
    marcher.SetInputData(grid)
    marcher.SetVolumeProperty(prop)
    marcher.SetCamera(camera)
    marcher.SetSize(*size)
    marcher.SetStepsPerDiagonal(steps)
    if array:
        marcher.SetArrayName(array)
    if not marcher.Render():
        raise RuntimeError("the marched reference failed")
    return marcher.GetOutput()


def cellwalk(grid, prop, camera, size=(128, 128), array=None, mode="exact", blend="composite",
             average_range=None, observe=None):
    """UVR's exact CPU ray caster (vtkCellWalkRayCaster): (image, seconds, caster)."""
    from uvr import vtkCellWalkRayCaster
    caster = vtkCellWalkRayCaster()
    if observe:
        observe(caster)
    caster.SetBlendMode(BLEND_MODES[blend])
    if average_range:
        caster.SetAverageIPScalarRange(*average_range)
    caster.SetInputData(grid)
    caster.SetVolumeProperty(prop)
    caster.SetCamera(camera)
    caster.SetSize(*size)
    caster.SetIntegrationMode(caster.AVERAGED if mode == "averaged" else caster.EXACT)
    if array:
        caster.SetArrayName(array)
    if not caster.Render():
        raise RuntimeError("the cell-walk ray caster failed")
    return caster.GetOutput(), caster.GetLastRenderTime(), caster


def coverage(reference_image):
    return reference_image.GetPointData().GetArray("Coverage")


def psnr(reference_image, image, covered=True):
    from uvr import vtkVolumeImageComparison
    mask = coverage(reference_image) if covered else None
    return vtkVolumeImageComparison.ComputePSNR(reference_image, image, mask)


def mean_error(reference_image, image, covered=True):
    from uvr import vtkVolumeImageComparison
    mask = coverage(reference_image) if covered else None
    return vtkVolumeImageComparison.ComputeMeanDifference(reference_image, image, mask)


def wavelet(n, tetrahedralize=True):
    """vtkRTAnalyticSource on n^3 cells, as an unstructured grid (tets when asked)."""
    from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
    from vtkmodules.vtkFiltersCore import vtkAppendFilter
    from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
    half = n // 2
    source = vtkRTAnalyticSource()
    source.SetWholeExtent(-half, n - half, -half, n - half, -half, n - half)
    if tetrahedralize:
        split = vtkDataSetTriangleFilter()
        split.SetInputConnection(source.GetOutputPort())
        split.Update()
        return split.GetOutput()
    append = vtkAppendFilter()
    append.SetInputConnection(source.GetOutputPort())
    append.Update()
    return append.GetOutput()


def hexahedra(grid):
    """The grid with its voxels renumbered as hexahedra (VTK_VOXEL's points 2, 3 and 6, 7 swap):
    the unstructured hexahedral mesh a CFD or FEM code writes, from vtkAppendFilter's voxels."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkUnstructuredGrid
    from vtkmodules.util.vtkConstants import VTK_HEXAHEDRON, VTK_VOXEL, VTK_ID_TYPE
    types = vtk_to_numpy(grid.GetCellTypesArray()).copy()
    offsets = vtk_to_numpy(grid.GetCells().GetOffsetsArray()).astype(np.int64)
    ids = vtk_to_numpy(grid.GetCells().GetConnectivityArray()).astype(np.int64).copy()
    for c in np.nonzero(types == VTK_VOXEL)[0]:
        start = offsets[c]
        ids[start:start + 8] = ids[start:start + 8][[0, 1, 3, 2, 4, 5, 7, 6]]
    types[types == VTK_VOXEL] = VTK_HEXAHEDRON
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtk(offsets, deep=1, array_type=VTK_ID_TYPE),
                  numpy_to_vtk(ids, deep=1, array_type=VTK_ID_TYPE))
    out = vtkUnstructuredGrid()
    out.SetPoints(grid.GetPoints())
    out.SetCells(numpy_to_vtk(types, deep=1), cells)
    out.GetPointData().ShallowCopy(grid.GetPointData())
    out.GetCellData().ShallowCopy(grid.GetCellData())
    return out


def mixed_cells(n=4, conforming=False):
    """An n x n x n box of unit cubes (coordinates in [0, 1]) in four kinds of cell by layer in z,
    with the point array 'field', smooth.

    conforming=False: six tetrahedra a cube, two wedges (split by the plane x = y), a hexahedron,
    six pyramids about an added centre point; the interfaces between the layers of triangles and
    of quadrilaterals do not match (blocks glued without merging).
    conforming=True: every face shared by two cells is one face of both, as in the meshes of
    meshers: a hexahedron; six pyramids about the centre; two wedges split by the plane y = z (their
    triangles face x, their quadrilaterals y and z); two pyramids (bases on the cube's z faces) and
    eight tetrahedra (each side face cut along the diagonal through its smallest point id) about
    the centre."""
    import math
    from vtkmodules.util.vtkConstants import VTK_HEXAHEDRON, VTK_PYRAMID, VTK_TETRA, VTK_WEDGE

    def pid(i, j, k):
        return i + (n + 1) * (j + (n + 1) * k)
    points = [(i / n, j / n, k / n) for k in range(n + 1) for j in range(n + 1) for i in range(n + 1)]
    cells = []
    perms = ((0, 1, 2), (0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0))
    # The cube's faces as hexahedron corner numbers: z = 0, z = 1, y = 0, x = 1, y = 1, x = 0.
    cube_faces = ((0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7))

    def centre_of(i, j, k):
        points.append(((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n))
        return len(points) - 1
    for k in range(n):
        for j in range(n):
            for i in range(n):
                h = (pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k),
                     pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1), pid(i, j + 1, k + 1))
                layer = k % 4
                if conforming:
                    if layer == 0:
                        cells.append((VTK_HEXAHEDRON, h))
                    elif layer == 1:
                        centre = centre_of(i, j, k)
                        for face in cube_faces:
                            cells.append((VTK_PYRAMID, tuple(h[f] for f in reversed(face)) + (centre,)))
                    elif layer == 2:
                        # Triangles in the planes x = i and x = i + 1, clockwise in (y, z) seen
                        # from +x (VTK's orientation: the first triangle's normal points out).
                        for a, b, c in ((pid(i, j, k), pid(i, j + 1, k + 1), pid(i, j + 1, k)),
                                        (pid(i, j, k), pid(i, j, k + 1), pid(i, j + 1, k + 1))):
                            cells.append((VTK_WEDGE, (a, b, c, a + 1, b + 1, c + 1)))
                    else:
                        centre = centre_of(i, j, k)
                        for face in cube_faces[:2]:
                            cells.append((VTK_PYRAMID, tuple(h[f] for f in reversed(face)) + (centre,)))
                        for face in cube_faces[2:]:
                            q = [h[f] for f in face]
                            first = q.index(min(q))
                            q = q[first:] + q[:first]
                            cells.append((VTK_TETRA, (q[0], q[2], q[1], centre)))
                            cells.append((VTK_TETRA, (q[0], q[3], q[2], centre)))
                    continue
                if layer == 0:
                    for p in perms:
                        c = [i, j, k]
                        tet = [pid(*c)]
                        for a in p:
                            c[a] += 1
                            tet.append(pid(*c))
                        cells.append((VTK_TETRA, tet))
                elif layer == 1:
                    cells.append((VTK_WEDGE, (h[0], h[1], h[2], h[4], h[5], h[6])))
                    cells.append((VTK_WEDGE, (h[0], h[2], h[3], h[4], h[6], h[7])))
                elif layer == 2:
                    cells.append((VTK_HEXAHEDRON, h))
                else:
                    centre = centre_of(i, j, k)
                    for face in cube_faces:
                        cells.append((VTK_PYRAMID, tuple(h[f] for f in face) + (centre,)))
    return grid_of(points, cells, [math.sin(3.0 * x) * math.cos(2.0 * y) + 0.5 * z for x, y, z in points])


def grid_of(points, cells, field, name="field"):
    """An unstructured grid of (VTK cell type, point ids) cells over the points, with the point
    array `name` (the active scalars) of the values `field`."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
    grid = vtkUnstructuredGrid()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.asarray(points, dtype=float), deep=1))
    grid.SetPoints(pts)
    grid.Allocate(len(cells))
    for cell_type, ids in cells:
        grid.InsertNextCell(cell_type, len(ids), list(ids))
    array = numpy_to_vtk(np.asarray(field, dtype=float), deep=1)
    array.SetName(name)
    grid.GetPointData().SetScalars(array)
    return grid


def wavelet_without(n, remove):
    """The n^3-cell wavelet grid without the cells (i, j, k) for which remove(i, j, k) is true, in
    tets: non-convex test meshes (a block with a tunnel, slabs with a gap)."""
    from vtkmodules.vtkCommonCore import vtkIdList
    from vtkmodules.vtkFiltersCore import vtkExtractCells
    from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
    from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
    source = vtkRTAnalyticSource()
    source.SetWholeExtent(0, n, 0, n, 0, n)
    source.Update()
    keep = vtkIdList()
    for c in range(n * n * n):
        i, j, k = c % n, (c // n) % n, c // (n * n)
        if not remove(i, j, k):
            keep.InsertNextId(c)
    extract = vtkExtractCells()
    extract.SetInputData(source.GetOutput())
    extract.SetCellList(keep)
    split = vtkDataSetTriangleFilter()
    split.SetInputConnection(extract.GetOutputPort())
    split.Update()
    return split.GetOutput()


def write_png(image, path):
    """Write an RGB image (unsigned char, or float in [0, 1] as the reference gives) to PNG."""
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkImagingCore import vtkImageShiftScale
    source = image
    scalars = image.GetPointData().GetScalars()
    if scalars.GetDataType() != 3:  # VTK_UNSIGNED_CHAR
        scale = vtkImageShiftScale()
        scale.SetInputData(image)
        scale.SetScale(255.0)
        scale.SetOutputScalarTypeToUnsignedChar()
        scale.ClampOverflowOn()
        scale.Update()
        source = scale.GetOutput()
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(source)
    writer.Write()
    if writer.GetErrorCode() != 0 or not os.path.exists(path):
        raise IOError("could not write %s" % path)
