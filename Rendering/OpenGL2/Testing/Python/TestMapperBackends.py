"""vtkMPVOProjectedTetrahedraMapper's backends: OPENGL (projected tetrahedra), CPU (the cell-walk ray
caster, composited as a texture) and AUTO.

1. AUTO takes CPU on a software OpenGL (llvmpipe, softpipe, swrast) and OPENGL otherwise, judged
   from the context's GL_RENDERER (checked against the render window's own capability report);
   a backend set explicitly is used as it is; GetLastBackend says which drew.
2. SPX in the standard scene (two-point and five-point opacity, 128x128): both backends reach
   50 dB against the marched reference, over the covered pixels.
3. A volume matrix (rotation, translation, non-uniform scale) on SPX: both backends against the
   reference of the mesh transformed by the same matrix, 50 dB.
4. Hexahedra given to the mapper as they are (hexa.vtk, not split): with SplitCells the mapper
   splits them with vtkCrackFreeTetrahedralize itself (the OpenGL backend always does); both
   backends against the reference of the split, 50 dB; without, the CPU backend walks them as they
   are, against the reference of the hexahedra, 50 dB.
5. The camera inside a 20^3 wavelet (60 degree view angle, near plane 0.5, two-point and
   five-point opacity): both backends against the marched reference (rays start at the near
   plane), 40 dB. The scene can fail a mapper that culls: the reference of the mesh without the
   tets that reach in front of the near plane must stay below 40 dB.
6. Cell scalars (a 10^3 wavelet's point scalars averaged to its tets, no point data left):
   both backends, 50 dB against the marched reference with cell scalars.
7. The mesh stays on the GPU: with the OPENGL backend the first frame uploads the points,
   scalars and tets, a second frame from another view uploads only the order (4 bytes a drawn
   tet), and a change of the scalars uploads the points and scalars again but not the tets.
8. Transparent cells are not drawn: with an opacity function zero below the middle of the range,
   OPENGL draws exactly the tets whose largest vertex scalar lies above it (counted here) and
   still reaches 50 dB; back on the full two-point ramp, the same mapper draws every tet with
   some attenuation again (the filter follows the transfer function). The CPU backend, which
   skips their integration, reaches the same bar.
9. Two volumes in one renderer (a 10^3 wavelet and a copy moved beside it, apart on screen), each
   with its own OPENGL mapper: 50 dB against the marched reference of the two meshes as one.
10. A non-convex mesh (a 12^3 block with a tunnel through it, where cells see each other across
   the hole), OPENGL with SortMode IMAGE_SPACE_EXACT (the order exact at the frame's pixels):
   50 dB against the marched reference from three oblique views; MPVONC's figure beside it.
11. The cell walk as the fast exact reference, where marching would be slow: the 1.08M-tet wavelet
   at 256x256, both backends against vtkCellWalkRayCaster's float image, over the pixels it
   covers, 50 dB.
12. Degenerate projections: a 10^3 wavelet seen along two axes and a face diagonal, parallel and
   perspective (vertices projecting onto edges and onto each other, tets edge-on), OPENGL with
   both projection methods, 50 dB against the marched reference.
13. Cameras beyond a plain look-at, as ParaView's tiled displays, stereo and VR build them: a
   window centre, a view shear, a horizontal view angle on a wide window and parallel projection
   with a window centre (SPX, 160x112): every variant, 50 dB against the marched reference, which
   unprojects through the camera's own composite projection matrix. The plain camera's image
   stays far below the bar, so a backend that ignored the projection would fail.
Cases 2-6 and 11 check the OpenGL backend with both ProjectionMethods (BACK_FACES and
SHIRLEY_TUCHMAN); case 5 also covers SHIRLEY_TUCHMAN's fallback to back faces for the tets that
reach the near plane.
"""
import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.vtkCommonTransforms import vtkTransform
from vtkmodules.vtkFiltersGeneral import vtkTransformFilter
from vtkmodules.vtkCommonCore import vtkIdList, vtkObject
from vtkmodules.vtkFiltersCore import vtkAppendFilter, vtkExtractCells, vtkPointDataToCellData
from vtkmodules.vtkRenderingCore import vtkCamera, vtkVolume

vtkObject.GlobalWarningDisplayOff()
BAR = 50.0
M = uvr.vtkMPVOProjectedTetrahedraMapper
NAMES = {M.AUTO: "AUTO", M.OPENGL: "OPENGL", M.CPU: "CPU"}
# The renderers every picture below is checked for: the CPU backend and the OpenGL backend with
# each of its two projection methods.
VARIANTS = ("CPU", "OPENGL", "OPENGL SHIRLEY_TUCHMAN")
# Case 5: the bar with the camera inside the volume, and the camera's near plane.
INSIDE_BAR = 40.0
NEAR = 0.5


def make(variant):
    mapper = M()
    mapper.SetBackend(M.CPU if variant == "CPU" else M.OPENGL)
    if variant.endswith("SHIRLEY_TUCHMAN"):
        mapper.SetProjectionMethodToShirleyTuchman()
    return mapper


def transformed(mesh, transform):
    """The mesh with its points moved by the transform."""
    moved = vtkTransformFilter()
    moved.SetInputData(mesh)
    moved.SetTransform(transform)
    moved.Update()
    return moved.GetOutput()


class TestMapperBackends(T.TestCase):
    @classmethod
    def setUpClass(cls):
        # SPX in the standard scene (cases 1-3) and the 10^3 wavelet (cases 6, 8, 9 and 12), only read.
        cls.grid, cls.name, cls.association = data.load(T.data("SPX.vtu"))
        cls.camera = scene.standard_camera(cls.grid.GetBounds())
        cls.prop = scene.standard_property(cls.grid, "two-point", name=cls.name)
        cls.small = scene.wavelet(10)

    def render(self, mapper, grid=None, prop=None, camera=None, transform=None, array=None):
        """One frame: (image, the window's capability report). Without a grid: SPX and its array."""
        if grid is None:
            grid, array = self.grid, self.name
        window = scene.Window(grid, mapper, self.prop if prop is None else prop, array=array,
                              association=self.association)
        if transform is not None:
            window.volume.SetUserTransform(transform)
        window.render(self.camera if camera is None else camera)
        image = window.image()
        capabilities = window.window.ReportCapabilities() or ""
        window.close()
        return image, capabilities

    def test_auto_backend_choice(self):
        # 1. The choice.
        mapper = M()
        T.check(mapper.GetBackend() == M.AUTO and mapper.GetLastBackend() == M.AUTO,
                "default Backend AUTO, no frame drawn yet")
        image, capabilities = self.render(mapper)
        renderer = mapper.GetOpenGLRenderer()
        line = [l for l in capabilities.splitlines() if "renderer string" in l.lower()]
        T.check(bool(renderer) and bool(line) and renderer in line[0],
                "the mapper read GL_RENDERER '%s' (window reports: %s)" % (renderer, line[0].strip() if line else "?"))
        software = any(k in renderer.lower() for k in ("llvmpipe", "softpipe", "swrast"))
        expected = M.CPU if software else M.OPENGL
        T.check(mapper.GetLastBackend() == expected, "AUTO on '%s' drew with %s (expected %s)"
                % (renderer, NAMES[mapper.GetLastBackend()], NAMES[expected]))
        if "llvmpipe" in capabilities:
            T.check(mapper.GetLastBackend() == M.CPU, "AUTO picks CPU under llvmpipe")
        for backend in (M.OPENGL, M.CPU):
            mapper = M()
            mapper.SetBackend(backend)
            self.render(mapper)
            T.check(mapper.GetLastBackend() == backend, "Backend %s set explicitly draws with %s"
                    % (NAMES[backend], NAMES[mapper.GetLastBackend()]))

    def test_spx_standard_scene(self):
        # 2. SPX, standard scene.
        grid, name, camera = self.grid, self.name, self.camera
        for opacity in ("two-point", "five-point"):
            p = scene.standard_property(grid, opacity, name=name)
            reference = scene.reference(grid, p, camera, array=name)
            for variant in VARIANTS:
                mapper = make(variant)
                image, _ = self.render(mapper, prop=p)
                value = scene.psnr(reference, image)
                T.figure("SPX %s, %s: PSNR (dB)" % (opacity, variant), value)
                T.figure("SPX %s, %s: draw time (s)" % (opacity, variant), mapper.GetDrawTime(), "s")
                T.check(value >= BAR, "SPX %s, %s: %.1f dB >= %.0f" % (opacity, variant, value, BAR))
                if variant.endswith("SHIRLEY_TUCHMAN"):
                    T.check(mapper.GetLastProjectionMethod() == M.SHIRLEY_TUCHMAN,
                            "SPX %s: drew with SHIRLEY_TUCHMAN (LastProjectionMethod %d), not its fallback"
                            % (opacity, mapper.GetLastProjectionMethod()))

    def test_volume_matrix(self):
        # 3. A volume matrix.
        grid, name, prop = self.grid, self.name, self.prop
        transform = vtkTransform()
        transform.Translate(0.4, -0.3, 0.2)
        transform.RotateWXYZ(35.0, 0.3, 1.0, 0.2)
        transform.Scale(1.3, 0.8, 1.1)
        moved_grid = transformed(grid, transform)
        moved_camera = scene.standard_camera(moved_grid.GetBounds())
        reference = scene.reference(moved_grid, prop, moved_camera, array=name)
        for variant in VARIANTS:
            mapper = make(variant)
            image, _ = self.render(mapper, camera=moved_camera, transform=transform)
            value = scene.psnr(reference, image)
            T.figure("SPX with a volume matrix, %s: PSNR (dB)" % variant, value)
            T.check(value >= BAR, "SPX with a volume matrix, %s: %.1f dB >= %.0f" % (variant, value, BAR))

    def test_hexahedra_split_by_mapper(self):
        # 4. Non-tetrahedral input, split by the mapper (SplitCells; the OpenGL backend always splits).
        hexahedra = data.read(T.data("hexa.vtk"))
        T.check(hexahedra.GetCellType(0) == 12, "hexa.vtk's cells are hexahedra (type %d)" % hexahedra.GetCellType(0))
        hex_name, hex_association = data.pick_array(hexahedra)
        tets = data.tetrahedralize(hexahedra)
        hex_prop = scene.standard_property(tets, "two-point", name=hex_name)
        hex_camera = scene.standard_camera(tets.GetBounds())
        reference = scene.reference(tets, hex_prop, hex_camera, array=hex_name)
        for variant in VARIANTS:
            mapper = make(variant)
            mapper.SplitCellsOn()  # the CPU backend's split path too (by default it walks them as they are)
            window = scene.Window(hexahedra, mapper, hex_prop, array=hex_name, association=hex_association)
            window.render(hex_camera)
            image = window.image()
            window.close()
            value = scene.psnr(reference, image)
            T.figure("hexa.vtk as hexahedra, %s: PSNR (dB)" % variant, value)
            T.check(value >= BAR, "hexa.vtk as hexahedra, %s: %.1f dB >= %.0f" % (variant, value, BAR))
        # Without SplitCells the CPU backend walks the hexahedra themselves: the native field's reference.
        native_reference = scene.reference(hexahedra, hex_prop, hex_camera, array=hex_name)
        mapper = M()
        mapper.SetBackendToCPU()
        window = scene.Window(hexahedra, mapper, hex_prop, array=hex_name, association=hex_association)
        window.render(hex_camera)
        value = scene.psnr(native_reference, window.image())
        window.close()
        T.check(mapper.GetLastRenderNative() and value >= BAR,
                "hexa.vtk as hexahedra, CPU backend, native: %.1f dB >= %.0f" % (value, BAR))

    def test_camera_inside(self):
        # 5. The camera inside the volume.
        wavelet = scene.wavelet(20)
        inside = vtkCamera()
        inside.SetPosition(3.0, -2.0, 1.5)
        inside.SetFocalPoint(-6.0, 5.0, -2.0)
        inside.SetViewUp(0.0, 0.0, 1.0)
        inside.SetViewAngle(60.0)
        inside.SetClippingRange(NEAR, 60.0)
        eye = inside.GetPosition()
        axis = inside.GetDirectionOfProjection()
        keep = vtkIdList()
        for c in range(wavelet.GetNumberOfCells()):
            ids = wavelet.GetCell(c).GetPointIds()
            if all(sum((wavelet.GetPoint(ids.GetId(k))[a] - eye[a]) * axis[a] for a in range(3)) > NEAR
                   for k in range(4)):
                keep.InsertNextId(c)
        extract = vtkExtractCells()
        extract.SetInputData(wavelet)
        extract.SetCellList(keep)
        extract.Update()
        for opacity in ("two-point", "five-point"):
            p = scene.standard_property(wavelet, opacity)
            reference = scene.reference(wavelet, p, inside)
            culled = scene.psnr(reference, scene.reference(extract.GetOutput(), p, inside))
            T.figure("camera inside, %s: the culled mesh's reference: PSNR (dB)" % opacity, culled)
            T.check(culled < INSIDE_BAR,
                    "camera inside, %s: culling the %d tets in front of the near plane fails the bar (%.1f dB < %.0f)"
                    % (opacity, wavelet.GetNumberOfCells() - keep.GetNumberOfIds(), culled, INSIDE_BAR))
            for variant in VARIANTS:
                mapper = make(variant)
                image, _ = self.render(mapper, grid=wavelet, prop=p, camera=inside, array=None)
                value = scene.psnr(reference, image)
                T.figure("camera inside, %s, %s: PSNR (dB)" % (opacity, variant), value)
                T.check(value >= INSIDE_BAR, "camera inside, %s, %s: %.1f dB >= %.0f"
                        % (opacity, variant, value, INSIDE_BAR))

    def test_cell_scalars(self):
        # 6. Cell scalars.
        small = self.small
        to_cells = vtkPointDataToCellData()
        to_cells.SetInputData(small)
        to_cells.Update()
        cell_grid = to_cells.GetOutput()
        cell_grid.GetPointData().Initialize()
        T.check(cell_grid.GetCellData().GetArray("RTData") is not None
                and cell_grid.GetPointData().GetNumberOfArrays() == 0,
                "the cell-scalar wavelet has cell data RTData and no point data")
        cell_camera = scene.standard_camera(cell_grid.GetBounds())
        for opacity in ("two-point", "five-point"):
            p = scene.standard_property(cell_grid, opacity, name="RTData")
            reference = scene.reference(cell_grid, p, cell_camera, array="RTData")
            for variant in VARIANTS:
                mapper = make(variant)
                value = scene.psnr(reference, scene.render_image(cell_grid, mapper, p, cell_camera, "RTData", "cell"))
                T.figure("cell scalars, %s, %s: PSNR (dB)" % (opacity, variant), value)
                T.check(NAMES[mapper.GetLastBackend()] == variant.split()[0] and value >= BAR,
                        "cell scalars, %s, %s: %.1f dB >= %.0f" % (opacity, variant, value, BAR))

    def test_mesh_stays_on_the_gpu(self):
        # 7. Uploads (on a wavelet of its own: its scalars are marked modified).
        small = scene.wavelet(10)
        mapper = M()
        mapper.SetBackendToOpenGL()
        p = scene.standard_property(small, "two-point")
        window = scene.Window(small, mapper, p)
        window.render(scene.standard_camera(small.GetBounds()))
        first = mapper.GetLastUploadBytes()
        mesh_bytes = 16 * small.GetNumberOfPoints() + 16 * small.GetNumberOfCells()
        window.render(scene.standard_camera(small.GetBounds(), 110.0, -30.0))
        second, drawn = mapper.GetLastUploadBytes(), mapper.GetNumberOfTetsDrawn()
        small.GetPointData().GetScalars().Modified()
        window.render(scene.standard_camera(small.GetBounds()))
        third = mapper.GetLastUploadBytes()
        window.close()
        T.figure("uploads: first frame (bytes)", first)
        T.figure("uploads: second frame (bytes)", second)
        T.figure("uploads: after a scalar change (bytes)", third)
        T.check(first >= mesh_bytes, "first frame uploads the mesh (%d bytes >= %d)" % (first, mesh_bytes))
        T.check(drawn > 0 and second == 4 * drawn, "second frame uploads the order only (%d bytes, %d tets drawn)"
                % (second, drawn))
        T.check(16 * small.GetNumberOfPoints() + 4 * drawn <= third < mesh_bytes,
                "a scalar change uploads the points and scalars again, not the tets (%d bytes)" % third)

    def test_transparent_cells(self):
        # 8. Transparent cells.
        small = self.small
        lo, hi = scene.scalar_range(small)
        middle = 0.5 * (lo + hi)
        half = scene.standard_property(small, "two-point")
        half.GetScalarOpacity().RemoveAllPoints()
        half.GetScalarOpacity().AddPoint(lo, 0.0)
        half.GetScalarOpacity().AddPoint(middle, 0.0)
        half.GetScalarOpacity().AddPoint(hi, 0.3)
        scalars = small.GetPointData().GetScalars()
        expected = sum(1 for c in range(small.GetNumberOfCells())
                       if max(scalars.GetValue(small.GetCell(c).GetPointId(k)) for k in range(4)) > middle)
        camera10 = scene.standard_camera(small.GetBounds())
        reference = scene.reference(small, half, camera10)
        mapper = M()
        mapper.SetBackendToOpenGL()
        window = scene.Window(small, mapper, half)
        window.render(camera10)
        value = scene.psnr(reference, window.image())
        drawn_half = mapper.GetNumberOfTetsDrawn()
        T.figure("opacity zero below the middle: tets drawn", drawn_half)
        T.figure("opacity zero below the middle: PSNR (dB)", value)
        T.check(drawn_half == expected and expected < small.GetNumberOfCells(),
                "opacity zero below the middle: %d tets drawn, %d expected of %d" % (drawn_half, expected,
                                                                                     small.GetNumberOfCells()))
        T.check(value >= BAR, "opacity zero below the middle: %.1f dB >= %.0f" % (value, BAR))
        window.volume.SetProperty(scene.standard_property(small, "two-point"))
        window.render(camera10)
        T.check(mapper.GetNumberOfTetsDrawn() > drawn_half, "back on the two-point ramp: %d tets drawn (> %d)"
                % (mapper.GetNumberOfTetsDrawn(), drawn_half))
        window.close()
        # The CPU backend crosses the transparent tets without integrating them: the same bar.
        cpu = M()
        cpu.SetBackendToCPU()
        value = scene.psnr(reference, scene.render_image(small, cpu, half, camera10))
        T.figure("opacity zero below the middle, CPU: PSNR (dB)", value)
        T.check(value >= BAR, "opacity zero below the middle, CPU: %.1f dB >= %.0f" % (value, BAR))

    def test_two_volumes(self):
        # 9. Two volumes in one renderer.
        small = self.small
        shift = vtkTransform()
        shift.Translate(14.0, 0.0, 0.0)
        second_grid = transformed(small, shift)
        union = vtkAppendFilter()
        union.AddInputData(small)
        union.AddInputData(second_grid)
        union.Update()
        both = union.GetOutput()
        p = scene.standard_property(both, "two-point")
        two_camera = scene.standard_camera(both.GetBounds(), 0.0, 15.0)
        reference = scene.reference(both, p, two_camera)
        first_mapper = M()
        first_mapper.SetBackendToOpenGL()
        window = scene.Window(small, first_mapper, p)
        second_mapper = M()
        second_mapper.SetBackendToOpenGL()
        second_mapper.SetInputData(second_grid)
        second_volume = vtkVolume()
        second_volume.SetMapper(second_mapper)
        second_volume.SetProperty(p)
        window.renderer.AddVolume(second_volume)
        window.render(two_camera)
        value = scene.psnr(reference, window.image())
        window.close()
        T.figure("two volumes in one renderer, OPENGL: PSNR (dB)", value)
        T.check(first_mapper.GetNumberOfTetsDrawn() > 0 and second_mapper.GetNumberOfTetsDrawn() > 0,
                "two volumes: both mappers drew (%d, %d tets)" % (first_mapper.GetNumberOfTetsDrawn(),
                                                                  second_mapper.GetNumberOfTetsDrawn()))
        T.check(value >= BAR, "two volumes in one renderer: %.1f dB >= %.0f" % (value, BAR))

    def test_non_convex_ring(self):
        # 10. A ring: the image-space exact order.
        ring = scene.wavelet_without(12, lambda i, j, k: 4 <= i <= 7 and 3 <= j <= 8)
        ring_prop = scene.standard_property(ring, "five-point")
        for azimuth, elevation in ((30.0, 20.0), (-60.0, 70.0), (75.0, -35.0)):
            ring_camera = scene.standard_camera(ring.GetBounds(), azimuth, elevation)
            reference = scene.reference(ring, ring_prop, ring_camera)
            values = {}
            for label, mode in (("MPVONC", M.MPVONC), ("IMAGE_SPACE_EXACT", M.IMAGE_SPACE_EXACT)):
                mapper = M()
                mapper.SetBackendToOpenGL()
                mapper.SetSortMode(mode)
                values[label] = scene.psnr(reference, self.render(mapper, ring, ring_prop, ring_camera, array=None)[0])
                T.figure("ring az %d el %d, OPENGL %s: PSNR (dB)" % (azimuth, elevation, label), values[label])
            T.check(values["IMAGE_SPACE_EXACT"] >= BAR, "ring az %d el %d: the exact order reaches %.1f dB >= %.0f"
                    % (azimuth, elevation, values["IMAGE_SPACE_EXACT"], BAR))

    def test_million_tets_against_the_cell_walk(self):
        # 11. The 1.08M-tet wavelet against the cell walk.
        big = scene.wavelet(60)
        big_prop = scene.standard_property(big, "two-point")
        big_camera = scene.standard_camera(big.GetBounds(), -40.0, 25.0)
        walk, seconds, walker = scene.cellwalk(big, big_prop, big_camera, size=(256, 256))
        walk_alpha = walk.GetPointData().GetArray("Alpha")
        covered = uvr.vtkVolumeImageComparison.CountMaskedPixels(walk, walk_alpha)
        T.check(covered > 20000, "1.08M tets: the cell walk covers %d pixels" % covered)
        for variant in VARIANTS:
            mapper = make(variant)
            image = scene.render_image(big, mapper, big_prop, big_camera, size=(256, 256))
            value = uvr.vtkVolumeImageComparison.ComputePSNR(walk, image, walk_alpha)
            T.figure("1.08M tets, %s against the cell walk: PSNR (dB)" % variant, value)
            T.check(value >= BAR, "1.08M tets, %s against the cell walk: %.1f dB >= %.0f" % (variant, value, BAR))

    def test_degenerate_projections(self):
        # 12. Degenerate projections: a grid-derived mesh seen along its axes and a face diagonal, parallel
        # and perspective, where many tets project with vertices on edges or on each other and whole
        # tets edge-on (Shirley-Tuchman's degenerate classes).
        small = self.small
        degenerate_prop = scene.standard_property(small, "five-point")
        bounds = small.GetBounds()
        centre = [0.5 * (bounds[2 * a] + bounds[2 * a + 1]) for a in range(3)]
        for label, direction, up in (("x axis", (1, 0, 0), (0, 0, 1)), ("z axis", (0, 0, 1), (0, 1, 0)),
                                     ("xy diagonal", (1, 1, 0), (0, 0, 1))):
            for parallel in (True, False):
                axis_camera = vtkCamera()
                axis_camera.SetFocalPoint(centre)
                axis_camera.SetPosition([centre[a] + 40.0 * direction[a] for a in range(3)])
                axis_camera.SetViewUp(up)
                axis_camera.SetViewAngle(30.0)
                axis_camera.SetParallelProjection(parallel)
                axis_camera.SetParallelScale(13.0)
                axis_camera.SetClippingRange(10.0, 80.0)
                reference = scene.reference(small, degenerate_prop, axis_camera)
                for variant in VARIANTS[1:]:
                    mapper = make(variant)
                    value = scene.psnr(reference, scene.render_image(small, mapper, degenerate_prop, axis_camera))
                    what = "%s, %s, %s" % (label, "parallel" if parallel else "perspective", variant)
                    T.figure("degenerate projections, %s: PSNR (dB)" % what, value)
                    T.check(value >= BAR and mapper.GetLastProjectionMethod() == mapper.GetProjectionMethod(),
                            "degenerate projections, %s: %.1f dB >= %.0f" % (what, value, BAR))

    def test_cameras_beyond_look_at(self):
        # 13. Window centre, view shear, horizontal view angle: the projection matrix is the camera.
        grid, name, prop = self.grid, self.name, self.prop
        size = (160, 112)
        cases = []
        centred = scene.standard_camera(grid.GetBounds())
        centred.SetWindowCenter(0.3, -0.2)
        cases.append(("window centre", centred))
        sheared = scene.standard_camera(grid.GetBounds())
        sheared.SetViewShear(0.2, -0.1, 0.0)
        cases.append(("view shear", sheared))
        horizontal = scene.standard_camera(grid.GetBounds())
        horizontal.UseHorizontalViewAngleOn()
        horizontal.SetViewAngle(40.0)
        cases.append(("horizontal view angle", horizontal))
        parallel = scene.standard_camera(grid.GetBounds(), parallel=True)
        parallel.SetWindowCenter(-0.25, 0.2)
        cases.append(("parallel, window centre", parallel))
        for label, camera in cases:
            reference = scene.reference(grid, prop, camera, size=size, array=name)
            plain = scene.standard_camera(grid.GetBounds(), parallel=camera.GetParallelProjection())
            plain_value = scene.psnr(reference, scene.reference(grid, prop, plain, size=size, array=name))
            T.check(plain_value < 30.0, "%s: the plain camera's picture differs (%.1f dB)" % (label, plain_value))
            for variant in VARIANTS:
                mapper = make(variant)
                image = scene.render_image(grid, mapper, prop, camera, array=name, size=size)
                value = scene.psnr(reference, image)
                T.figure("SPX, %s, %s: PSNR (dB)" % (label, variant), value)
                T.check(value >= BAR, "SPX, %s, %s: %.1f dB >= %.0f" % (label, variant, value, BAR))


if __name__ == "__main__":
    T.main()
