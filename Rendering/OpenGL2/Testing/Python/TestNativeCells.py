"""The walk through the user's own cells (uvr::NativeCellWalk): voxels, hexahedra, wedges and pyramids
without the split into tetrahedra, with their own (isoparametric) interpolation.

The oracle: vtkMarchedVolumeReference samples the input as it is, through vtkStaticCellLocator and
each cell's own EvaluatePosition weights (trilinear in a hexahedron), so it shows the field the user
has; case 1 checks it is not the split's field.
1. A coarse hexahedral mesh (3^3 cells) of a trilinear saddle s = x y: the native walk against the
   reference 50 dB; the split (SplitCells: vtkCrackFreeTetrahedralize, piecewise linear) measurably
   wrong against it (under 40 dB); and the reference itself far from the split's own reference
   (it samples the native field).
2. vtkCellWalkRayCaster on meshes as users have them, perspective and parallel: the 20^3 wavelet as
   voxels and the 12^3 one as hexahedra, Blunt Fin and Combustor as hexahedra, AngularSector (hexahedra and pyramids, duplicated
   seams), a mixed mesh (a layer each of tetrahedra, wedges, hexahedra and pyramids about cube
   centres, with unmatched triangle-quadrilateral interfaces), and the stress corpus (a pole of
   collapsed cells, aspect ratio 1000, offsets of 1e6, scales of 1e-6 and 1e-9, glued blocks, an
   O-grid seam): 50 dB against the reference, the native walk used, no dead ends; the camera inside
   the wavelet's hexahedra (two opacities), 50 dB; and the blend
   modes MIP and average on Blunt Fin, the mixed mesh and the voxels. (Combustor's MIP is not
   among them: the reference's samples miss its maxima, 36.5 dB at 1000 steps a diagonal, 47.9 dB
   at 4000, converging on the walk's picture, which the split walk's matches to 56 dB.)
3. The walk's state is at most a third of the split walk's (WalkMemorySize, Blunt Fin and the
   mixed mesh).
4. The mapper: the CPU backend walks the cells as they are (GetLastRenderNative) and gives the
   caster's picture (50 dB against its float image); SplitCells, the OpenGL backend and shading
   take the split.
5. Bad cells: NaN scalars make their cells transparent (the picture of the mesh without them, 50
   dB); a hexahedron collapsed to zero volume and an inverted one render without a crash or a dead
   end; polyhedra and quadratic cells are split (not native), a triangle-only grid is refused
   with a message.
"""
import numpy as np
import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkObject
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
from vtkmodules.vtkFiltersCore import vtkAppendFilter
from vtkmodules.util.vtkConstants import VTK_HEXAHEDRON, VTK_TRIANGLE

vtkObject.GlobalWarningDisplayOff()
BAR = 50.0
M = uvr.vtkMPVOProjectedTetrahedraMapper


def unstructured(dataset):
    append = vtkAppendFilter()
    append.SetInputData(dataset)
    append.Update()
    return append.GetOutput()


def grid_of(points, cells, field):
    return scene.grid_of(points, cells, field)


def lattice(n):
    """Points of an (n+1)^3 lattice on [0, 1]^3 and the id function."""
    points = [(i / n, j / n, k / n) for k in range(n + 1) for j in range(n + 1) for i in range(n + 1)]
    return points, lambda i, j, k: i + (n + 1) * (j + (n + 1) * k)


def hex_ids(pid, i, j, k):
    return (pid(i, j, k), pid(i + 1, j, k), pid(i + 1, j + 1, k), pid(i, j + 1, k),
            pid(i, j, k + 1), pid(i + 1, j, k + 1), pid(i + 1, j + 1, k + 1), pid(i, j + 1, k + 1))


def saddle_mesh(n=3):
    points, pid = lattice(n)
    cells = [(VTK_HEXAHEDRON, hex_ids(pid, i, j, k)) for k in range(n) for j in range(n) for i in range(n)]
    return grid_of(points, cells, [(x - 0.5) * (y - 0.5) * 4.0 for x, y, z in points])


def mixed_mesh(n=4):
    return scene.mixed_cells(n)


def caster_image(grid, prop, camera, split=False, blend="composite", size=(128, 128), name="field"):
    caster = uvr.vtkCellWalkRayCaster()
    caster.SetInputData(grid)
    caster.SetVolumeProperty(prop)
    caster.SetCamera(camera)
    caster.SetSize(*size)
    caster.SetSplitCells(split)
    caster.SetBlendMode(scene.BLEND_MODES[blend])
    caster.SetArrayName(name)
    T.check(caster.Render(), "the caster renders")
    return caster.GetOutput(), caster


def name_of(grid):
    return data.pick_array(grid)[0]


def user_meshes():
    yield "wavelet voxels", scene.wavelet(20, tetrahedralize=False)
    yield "wavelet hexahedra", scene.hexahedra(scene.wavelet(12, tetrahedralize=False))
    for path in ("bluntfinxyz.bin", "combxyz.bin"):
        yield path, unstructured(data.read(T.data(path), keep_structured=True))
    yield "AngularSector", data.read(T.data("AngularSector.vtk"))
    yield "mixed", mixed_mesh()
    yield "mixed conforming", scene.mixed_cells(4, conforming=True)
    for name in ("pole", "aspect-1000", "offset-1e6", "scaled-1e-6", "cells-1e-9", "glued-blocks", "ogrid-seam"):
        yield name, data.read(T.data("Stress/%s.vtu" % name))


def with_scalars(grid):
    """The grid with its picked array as the active point scalars (the casters' default)."""
    name = name_of(grid)
    array = grid.GetPointData().GetArray(name)
    if array is not None:
        grid.GetPointData().SetActiveScalars(name)
    return grid, name


def surface_area_and_volume(grid):
    """The area of the grid's faces used by one cell, and its cells' signed volumes."""
    from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter
    from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
    surface = vtkDataSetSurfaceFilter()
    surface.SetInputData(grid)
    areas = vtkCellSizeFilter()
    areas.SetInputConnection(surface.GetOutputPort())
    areas.Update()
    volumes = vtkCellSizeFilter()
    volumes.SetInputData(grid)
    volumes.Update()
    return (vtk_to_numpy(areas.GetOutput().GetCellData().GetArray("Area")).sum(),
            vtk_to_numpy(volumes.GetOutput().GetCellData().GetArray("Volume")))


class TestNativeCells(T.TestCase):
    def test_mixed_meshes(self):
        # The conforming mixed mesh (uvr-native-bench's mixedN) has no face but the unit cube's own; the
        # glued one (gluedN) keeps its unmatched layer interfaces as faces of one cell each.
        area, volumes = surface_area_and_volume(scene.mixed_cells(4, conforming=True))
        T.check(abs(area - 6.0) < 1e-9, "conforming mixed mesh: its only unshared faces are the cube's (area %.6f)"
                % area)
        T.check(volumes.min() > 0.0 and abs(volumes.sum() - 1.0) < 1e-9,
                "conforming mixed mesh: every cell in VTK's orientation, filling the cube")
        area, _ = surface_area_and_volume(scene.mixed_cells(4))
        T.check(area > 7.0, "glued mixed mesh: its layer interfaces are unshared faces (area %.3f)" % area)

    def test_saddle(self):
        grid = saddle_mesh()
        prop = scene.standard_property(grid, "five-point", name="field")
        for parallel in (False, True):
            camera = scene.standard_camera(grid.GetBounds(), parallel=parallel)
            view = "perspective" if not parallel else "parallel"
            reference = scene.reference(grid, prop, camera, array="field")
            native, caster = caster_image(grid, prop, camera)
            T.check(caster.GetLastRenderNative(), "saddle %s: the hexahedra are walked as they are" % view)
            value = scene.psnr(reference, native)
            T.figure("saddle %s: native walk against the reference (dB)" % view, value)
            T.check(value >= BAR, "saddle %s: native walk %.1f dB >= %.0f" % (view, value, BAR))
            # The tolerance is the error's control: a hundredth of it, a picture far nearer the reference.
            caster.SetNativeTolerance(1e-5)
            T.check(caster.Render(), "saddle %s: renders at NativeTolerance 1e-5" % view)
            finer = scene.psnr(reference, caster.GetOutput())
            T.figure("saddle %s: native walk at NativeTolerance 1e-5 (dB)" % view, finer)
            T.check(finer >= 90.0 and finer >= value + 20.0, "saddle %s: NativeTolerance 1e-5 gives %.1f dB, 1e-3 "
                    "%.1f dB" % (view, finer, value))
            split, caster = caster_image(grid, prop, camera, split=True)
            T.check(not caster.GetLastRenderNative(), "saddle %s: SplitCells splits" % view)
            value = scene.psnr(reference, split)
            T.figure("saddle %s: split walk against the reference (dB)" % view, value)
            T.check(value < 40.0, "saddle %s: the split's piecewise-linear field is measurably wrong (%.1f dB < 40)"
                    % (view, value))
            split_reference = scene.reference(data.tetrahedralize(grid), prop, camera, array="field")
            value = scene.psnr(split_reference, split)
            T.check(value >= BAR, "saddle %s: the split walk is its own field's picture (%.1f dB): the difference "
                    "is the interpolant" % (view, value))
            value = scene.psnr(reference, split_reference)
            T.check(value < 40.0, "saddle %s: the reference samples the native field, not the split's (%.1f dB)"
                    % (view, value))

    def test_user_meshes(self):
        for label, grid in user_meshes():
            grid, name = with_scalars(grid)
            prop = scene.standard_property(grid, "five-point", name=name)
            for parallel in (False, True):
                camera = scene.standard_camera(grid.GetBounds(), parallel=parallel)
                view = "%s %s" % (label, "parallel" if parallel else "perspective")
                reference = scene.reference(grid, prop, camera, array=name)
                image, caster = caster_image(grid, prop, camera, name=name)
                T.check(caster.GetLastRenderNative(), "%s: walked as it is" % view)
                T.check(caster.GetNumberOfDeadEnds() == 0 and caster.GetNumberOfGuardHits() == 0,
                        "%s: no dead ends (%d) or guard hits (%d)" % (view, caster.GetNumberOfDeadEnds(),
                                                                     caster.GetNumberOfGuardHits()))
                value = scene.psnr(reference, image)
                T.figure("%s: native walk against the reference (dB)" % view, value)
                T.check(value >= BAR, "%s: %.1f dB >= %.0f" % (view, value, BAR))

    def test_camera_inside(self):
        # The eye inside the hexahedra (as TestMapperBackends' case 5): rays start at the near plane
        # in the cell that holds it, found by walking the line from its boundary entry behind the eye.
        from vtkmodules.vtkRenderingCore import vtkCamera
        grid, name = with_scalars(scene.hexahedra(scene.wavelet(20, tetrahedralize=False)))
        camera = vtkCamera()
        camera.SetPosition(3.0, -2.0, 1.5)
        camera.SetFocalPoint(-6.0, 5.0, -2.0)
        camera.SetViewUp(0.0, 0.0, 1.0)
        camera.SetViewAngle(60.0)
        camera.SetClippingRange(0.5, 60.0)
        for opacity in ("two-point", "five-point"):
            prop = scene.standard_property(grid, opacity, name=name)
            reference = scene.reference(grid, prop, camera, array=name)
            image, caster = caster_image(grid, prop, camera, name=name)
            value = scene.psnr(reference, image)
            T.figure("camera inside the hexahedra, %s (dB)" % opacity, value)
            T.check(caster.GetLastRenderNative() and caster.GetNumberOfDeadEnds() == 0 and value >= BAR,
                    "camera inside the hexahedra, %s: native, %.1f dB >= %.0f" % (opacity, value, BAR))

    def test_blend_modes(self):
        for label, grid in (("Blunt Fin", unstructured(data.read(T.data("bluntfinxyz.bin"), keep_structured=True))),
                            ("mixed", mixed_mesh()), ("wavelet voxels", scene.wavelet(20, tetrahedralize=False))):
            grid, name = with_scalars(grid)
            prop = scene.standard_property(grid, "five-point", name=name)
            camera = scene.standard_camera(grid.GetBounds())
            for blend in ("maximum", "average"):
                reference = scene.reference(grid, prop, camera, array=name, blend=blend)
                image, caster = caster_image(grid, prop, camera, blend=blend, name=name)
                # As in TestBlendModes: a ray that grazes the silhouette is all or nothing in these modes.
                covered = vtk_to_numpy(scene.coverage(reference)) > 0
                agree = (vtk_to_numpy(reference.GetPointData().GetArray("Alpha")) > 1e-6) == \
                    (vtk_to_numpy(image.GetPointData().GetArray("Alpha")) > 1e-6)
                T.check(np.count_nonzero(covered & ~agree) <= 0.01 * covered.sum(), "%s %s: silhouette"
                        % (label, blend))
                value = uvr.vtkVolumeImageComparison.ComputePSNR(
                    reference, image, numpy_to_vtk((covered & agree).astype(np.float32)))
                T.figure("%s %s: native walk against the reference (dB)" % (label, blend), value)
                T.check(caster.GetLastRenderNative() and value >= BAR, "%s %s: native, %.1f dB >= %.0f"
                        % (label, blend, value, BAR))

    def test_memory(self):
        for label, grid in (("Blunt Fin", unstructured(data.read(T.data("bluntfinxyz.bin"), keep_structured=True))),
                            ("mixed", mixed_mesh(8))):
            grid, name = with_scalars(grid)
            prop = scene.standard_property(grid, "five-point", name=name)
            camera = scene.standard_camera(grid.GetBounds())
            native = caster_image(grid, prop, camera, name=name)[1].GetWalkMemorySize()
            split = caster_image(grid, prop, camera, split=True, name=name)[1].GetWalkMemorySize()
            T.figure("%s: walk state, native (bytes)" % label, native)
            T.figure("%s: walk state, split (bytes)" % label, split)
            T.check(0 < native <= split / 3.0, "%s: the native walk's state (%d bytes) is at most a third of the "
                    "split walk's (%d)" % (label, native, split))

    def test_mapper(self):
        grid, name = with_scalars(unstructured(data.read(T.data("combxyz.bin"), keep_structured=True)))
        prop = scene.standard_property(grid, "five-point", name=name)
        camera = scene.standard_camera(grid.GetBounds())
        walk = caster_image(grid, prop, camera, name=name)[0]
        covered = scene.coverage(scene.reference(grid, prop, camera, array=name, steps=200))
        mapper = M()
        mapper.SetBackendToCPU()
        image = scene.render_image(grid, mapper, prop, camera, array=name)
        T.check(mapper.GetLastRenderNative(), "mapper, CPU backend: the hexahedra walked as they are")
        value = uvr.vtkVolumeImageComparison.ComputePSNR(walk, image, covered)
        T.check(value >= BAR, "mapper, CPU backend: the caster's picture (%.1f dB >= %.0f)" % (value, BAR))
        for label, configure in (("SplitCells", lambda m: (m.SetBackendToCPU(), m.SetSplitCells(True))),
                                 ("OpenGL backend", lambda m: m.SetBackendToOpenGL())):
            mapper = M()
            configure(mapper)
            scene.render_image(grid, mapper, prop, camera, array=name)
            T.check(not mapper.GetLastRenderNative(), "mapper, %s: split" % label)
        shaded = scene.standard_property(grid, "five-point", name=name)
        shaded.ShadeOn()
        mapper = M()
        mapper.SetBackendToCPU()
        scene.render_image(grid, mapper, shaded, camera, array=name)
        T.check(not mapper.GetLastRenderNative(), "mapper, shading: split (the native walk does not shade)")

    def test_bad_cells(self):
        # NaN: the cells that use the point are transparent.
        grid = saddle_mesh(6)  # the point of id 100 is inside
        field = vtk_to_numpy(grid.GetPointData().GetArray("field"))
        poisoned = vtkUnstructuredGrid()
        poisoned.DeepCopy(grid)
        values = field.copy()
        values[100] = np.nan
        array = numpy_to_vtk(values, deep=1)
        array.SetName("field")
        poisoned.GetPointData().SetScalars(array)
        without = vtkUnstructuredGrid()
        without.DeepCopy(grid)
        keep = [c for c in range(grid.GetNumberOfCells())
                if 100 not in [grid.GetCell(c).GetPointId(k) for k in range(8)]]
        without.Reset()
        without.SetPoints(grid.GetPoints())
        without.Allocate(len(keep))
        for c in keep:
            cell = grid.GetCell(c)
            without.InsertNextCell(cell.GetCellType(), cell.GetPointIds())
        without.GetPointData().SetScalars(grid.GetPointData().GetArray("field"))
        prop = scene.standard_property(grid, "two-point", name="field")
        camera = scene.standard_camera(grid.GetBounds())
        reference = scene.reference(without, prop, camera, array="field")
        image, caster = caster_image(poisoned, prop, camera)
        value = scene.psnr(reference, image)
        T.check(caster.GetLastRenderNative() and value >= BAR,
                "a NaN point: its cells transparent (%.1f dB against the mesh without them)" % value)
        # A hexahedron collapsed to zero volume (its top face onto its bottom) and an inverted one.
        points, pid = lattice(2)
        cells = [(VTK_HEXAHEDRON, hex_ids(pid, i, j, k)) for k in range(2) for j in range(2) for i in range(2)]
        flat = list(cells[0][1])
        flat[4:] = flat[:4]
        inverted = list(cells[1][1])
        inverted = inverted[4:] + inverted[:4]
        for label, replaced in (("collapsed", flat), ("inverted", inverted)):
            broken = list(cells)
            broken[0 if label == "collapsed" else 1] = (VTK_HEXAHEDRON, replaced)
            g = grid_of(points, broken, [x + y + z for x, y, z in points])
            image, caster = caster_image(g, scene.standard_property(g, "two-point", name="field"),
                                         scene.standard_camera(g.GetBounds()))
            alpha = vtk_to_numpy(image.GetPointData().GetArray("Alpha"))
            T.check(caster.GetLastRenderNative() and np.isfinite(alpha).all() and alpha.max() > 0.0,
                    "a %s hexahedron: a finite picture, no crash" % label)
        # Cells the native walk does not take are split; a grid without 3D cells is refused.
        for path in ("polyhedron2pieces.vtu", "CylinderQuadratic.vtk"):
            g = data.read(T.data(path))
            g.GetPointData().SetScalars(numpy_to_vtk(np.arange(g.GetNumberOfPoints(), dtype=float), deep=1))
            g.GetPointData().GetScalars().SetName("field")
            caster = uvr.vtkCellWalkRayCaster()
            caster.SetInputData(g)
            caster.SetVolumeProperty(scene.standard_property(g, "two-point", name="field"))
            caster.SetArrayName("field")
            caster.SetCamera(scene.standard_camera(g.GetBounds()))
            caster.SetSize(32, 32)
            T.check(caster.Render() and not caster.GetLastRenderNative(), "%s: split, then walked" % path)
        triangles = grid_of([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(VTK_TRIANGLE, (0, 1, 2))], [0.0, 1.0, 2.0])
        caster = uvr.vtkCellWalkRayCaster()
        caster.SetInputData(triangles)
        caster.SetVolumeProperty(scene.standard_property(triangles, "two-point", name="field"))
        caster.SetCamera(scene.standard_camera(triangles.GetBounds()))
        caster.SetSize(16, 16)
        messages = T.Messages(caster)
        vtkObject.GlobalWarningDisplayOn()
        ok = caster.Render()
        vtkObject.GlobalWarningDisplayOff()
        T.check(not ok and messages.errors, "a grid of triangles: refused with a message (%s)" % messages.errors)


if __name__ == "__main__":
    T.main()
