"""A moving camera in ParaView (pvpython): "MPVO Volume" keeps drawing the volume, with fewer
rays, and the still render after it is the exact image.

ParaView renders interactively (vtkSMRenderViewProxy::InteractiveRender, what a mouse drag in
the GUI calls) at the view's interactive update rate, and there swaps a volume above the view's
LOD threshold for its LOD (an outline). "MPVO Volume" keeps UVR's mapper instead, whose
AutoAdjustSampleDistances casts fewer rays for the time allotted. Checked on a tetrahedralized
wavelet with the LOD threshold at 0 (so every interactive render asks for the LOD):
1. interactive renders draw the volume (not an outline): within 25 dB of the still render of the
   same camera, over the pixels the still render covers;
2. the still render that follows is the same image, bit for bit, as a still render of that
   camera before any interaction (one ray per pixel: distance 1);
3. the interactive and still render times, read from the view's mapper, as figures.
Time steps (ParaView's animation over a reader's file series: each step is read anew, so its
points and cells are new arrays with the same values):
4. hexahedra (hexa.vtk, split inside the mapper: MPVOSplitCells) and tetrahedra (a tetrahedralized wavelet), four
   steps of new point scalars each: after the first step no frame splits again or rebuilds the
   adjacency (the mapper's split and adjacency times are 0);
5. every step's picture is the one a fresh reader of that step's file alone gives, bit for bit;
6. a step whose points move (a deforming mesh) does split again;
7. without MPVOSplitCells the hexahedra are walked as they are at every step (never split), each
   step's picture a fresh reader's, bit for bit.
"""
import os
import tempfile
import uvrparaview as P
import uvrtesting as T

SIZE = (256, 256)
TIME_SIZE = (160, 140)


class TestParaViewInteraction(T.TestCase):
    def test_moving_camera(self):
        from paraview import simple as pv
        import uvr  # noqa: F401  (wraps the mapper's class for Python)
        P.load_plugin()
        wavelet = pv.Wavelet(WholeExtent=[-16, 16, -16, 16, -16, 16])
        tets = pv.Tetrahedralize(Input=wavelet)
        view = P.make_view(SIZE)
        view.LODThreshold = 0.0
        display = P.show(tets, view, "RTData")
        P.set_standard_camera(view, P.bounds(tets))
        pv.Render(view)
        representation = display.SMProxy.GetClientSideObject().GetActiveRepresentation()
        mapper = representation.GetActiveVolumeMapper()
        T.check(mapper.GetClassName() == "vtkMPVOProjectedTetrahedraMapper", "the view draws UVR's mapper")
        still_before = P.grab(view)
        T.check(mapper.GetLastImageSampleDistance() == 1.0, "still render: one ray per pixel")
        worst, times, distance, renderer_times = P.interact(view, mapper)
        T.figure("interactive render: mapper time, median (s)", sorted(times)[len(times) // 2])
        T.figure("interactive render: renderer time, median (s)", sorted(renderer_times)[len(renderer_times) // 2])
        T.figure("interactive render: largest image sample distance", distance)
        T.figure("interactive render against the still render, worst (dB)", worst)
        T.check(worst >= 25.0, "interactive renders draw the volume: %.1f dB >= 25 against the still "
                "render of the same camera (an outline would not)" % worst)

        pv.Render(view)
        T.figure("still render: mapper time (s)", mapper.GetTimeToDraw())
        T.check(mapper.GetLastImageSampleDistance() == 1.0 and (P.grab(view) == still_before).all(),
                "the still render after interaction is the exact still image, bit for bit")

    def time_series(self, grid, name, folder, moved_step=None):
        """Files of `grid` with the scalars scaled per step (and the points moved at moved_step)."""
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
        from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
        files = []
        for step in range(4):
            copy = vtkUnstructuredGrid()
            copy.DeepCopy(grid)
            values = copy.GetPointData().GetArray(name)
            for i in range(values.GetNumberOfTuples()):
                values.SetTuple1(i, values.GetTuple1(i) * (1.0 + 0.25 * step))
            if step == moved_step:
                points = copy.GetPoints()
                for i in range(points.GetNumberOfPoints()):
                    x, y, z = points.GetPoint(i)
                    points.SetPoint(i, x * 1.05, y, z)
            writer = vtkXMLUnstructuredGridWriter()
            writer.SetInputData(copy)
            writer.SetFileName(os.path.join(folder, "%s_%d.vtu" % (name, step)))
            writer.Write()
            files.append(writer.GetFileName())
        return files

    def render_series(self, files, name, value_range, camera_bounds, split=True):
        """(images, split times, adjacency times, native flags), one per time step, in one view."""
        from paraview import simple as pv
        reader = pv.XMLUnstructuredGridReader(FileName=files)
        view = P.make_view(TIME_SIZE)
        display = P.show(reader, view, name, value_range=value_range)
        display.MPVOSplitCells = 1 if split else 0
        P.set_standard_camera(view, camera_bounds)
        mapper = display.SMProxy.GetClientSideObject().GetActiveRepresentation().GetActiveVolumeMapper()
        images, splits, adjacencies, natives = [], [], [], []
        for t in reader.TimestepValues:
            view.ViewTime = t
            pv.Render(view)
            images.append(P.grab(view))
            splits.append(mapper.GetSplitTime())
            adjacencies.append(mapper.GetAdjacencyBuildTime())
            natives.append(mapper.GetLastRenderNative())
        pv.Delete(view)
        return images, splits, adjacencies, natives

    def fresh_image(self, path, name, value_range, camera_bounds, split=True):
        from paraview import simple as pv
        reader = pv.XMLUnstructuredGridReader(FileName=[path])
        view = P.make_view(TIME_SIZE)
        display = P.show(reader, view, name, value_range=value_range)
        display.MPVOSplitCells = 1 if split else 0
        P.set_standard_camera(view, camera_bounds)
        pv.Render(view)
        image = P.grab(view)
        pv.Delete(view)
        return image

    def test_time_steps(self):
        from paraview import simple as pv
        import uvr  # noqa: F401
        from uvr import data, scene
        P.load_plugin()
        hexahedra = data.read(T.data("hexa.vtk"))
        hex_name, _ = data.pick_array(hexahedra)
        tets = scene.wavelet(12)
        with tempfile.TemporaryDirectory() as folder:
            for label, grid, name in (("hexahedra", hexahedra, hex_name), ("tetrahedra", tets, "RTData")):
                files = self.time_series(grid, name, folder)
                lo, hi = grid.GetPointData().GetArray(name).GetRange()
                value_range = (min(lo, 1.75 * lo), max(hi, 1.75 * hi))
                images, splits, adjacencies, _ = self.render_series(files, name, value_range, grid.GetBounds())
                T.figure("%s: first step's split + adjacency (s)" % label, splits[0] + adjacencies[0], "s")
                T.check(all(s == 0.0 for s in splits[1:]) and all(a == 0.0 for a in adjacencies[1:]),
                        "%s: steps 2-4 neither split again nor rebuild the adjacency (split %s, adjacency %s)"
                        % (label, ["%.4f" % s for s in splits], ["%.4f" % a for a in adjacencies]))
                T.check(not (images[0] == images[-1]).all(), "%s: the steps' pictures differ" % label)
                for step, path in enumerate(files):
                    fresh = self.fresh_image(path, name, value_range, grid.GetBounds())
                    T.check((images[step] == fresh).all(), "%s, step %d: the picture of a fresh reader of "
                            "that file, bit for bit" % (label, step + 1))
                if label == "hexahedra":
                    # The CPU backend's native walk (no MPVOSplitCells): no split at any step, and
                    # each step's picture is a fresh reader's.
                    images, splits, _, natives = self.render_series(files, name, value_range, grid.GetBounds(),
                                                                    split=False)
                    T.check(all(natives) and all(s == 0.0 for s in splits),
                            "hexahedra, native: every step walked as it is (%s), never split" % natives)
                    for step, path in enumerate(files):
                        fresh = self.fresh_image(path, name, value_range, grid.GetBounds(), split=False)
                        T.check((images[step] == fresh).all(), "hexahedra, native, step %d: the picture of a "
                                "fresh reader of that file, bit for bit" % (step + 1))
            files = self.time_series(hexahedra, hex_name, folder, moved_step=2)
            lo, hi = hexahedra.GetPointData().GetArray(hex_name).GetRange()
            _, splits, _, _ = self.render_series(files, hex_name, (lo, 1.75 * hi), hexahedra.GetBounds())
            T.check(splits[2] > 0.0 and splits[1] == 0.0,
                    "moved points split again (split times %s)" % ["%.4f" % s for s in splits])


if __name__ == "__main__":
    T.main()
