"""Time steps: new scalars on the same cells reuse the mesh, its adjacency and its split.

UVR's mapper on hexahedra (split crack-free inside the mapper: SplitCells, as the OpenGL backend
always does), CPU backend:
1. new point scalars (a new array of the same name, as a reader's next step gives; and the same
   array changed in place) render without splitting again or rebuilding the adjacency, and give the
   image a fresh mapper gives for the new values, bit for bit;
2. the same for cell scalars (the split's tets take their cell's new value);
3. moved points do split again;
4. a reader's next step: a new grid object whose points and cells are copies (new arrays, the same
   values) with new scalars keeps the split and the adjacency, for hexahedra and for tetrahedra,
   and gives the fresh mapper's image; the same copies with one point moved split again;
5. a mesh whose split adds points (a polyhedron's centre) splits again on a time step, since those
   points' values come from the split, and still gives the fresh mapper's image;
6. without SplitCells (the native walk through the hexahedra), new point and cell scalars give the
   fresh mapper's image bit for bit, with no split at any step.
"""
import uvrtesting as T
from uvr import data, scene
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkFloatArray
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

SIZE = (120, 100)
SPLIT = [True]  # the mappers' SplitCells: the split path, except in test_native


def image(window, camera, times=None):
    """The frame's pixels; `times` (a list) gets the mapper's split and adjacency times of this
    render (the capture renders again)."""
    window.render(camera)
    if times is not None:
        times[:] = [window.mapper.GetSplitTime(), window.mapper.GetAdjacencyBuildTime()]
    return vtk_to_numpy(window.image().GetPointData().GetScalars()).copy()


def fresh_image(grid, name, association, prop, camera):
    copy = vtkUnstructuredGrid()
    copy.DeepCopy(grid)
    mapper = scene.make_mapper("uvr")
    mapper.SetBackendToCPU()
    mapper.SetSplitCells(SPLIT[0])
    window = scene.Window(copy, mapper, prop, size=SIZE, array=name, association=association)
    result = image(window, camera)
    window.close()
    return result


def new_values(grid, name, association, scale, offset, in_place):
    attributes = grid.GetPointData() if association == "point" else grid.GetCellData()
    old = attributes.GetArray(name)
    target = old if in_place else vtkFloatArray()
    if not in_place:
        target.SetName(name)
        target.SetNumberOfTuples(old.GetNumberOfTuples())
    for i in range(old.GetNumberOfTuples()):
        target.SetValue(i, scale * old.GetValue(i) + offset)
    if in_place:
        target.Modified()
    else:
        attributes.AddArray(target)


def cell_data_wavelet():
    """The 14^3 wavelet's voxels with the cell array 'cellvalue'."""
    grid = scene.wavelet(14, tetrahedralize=False)
    values = vtkFloatArray()
    values.SetName("cellvalue")
    for c in range(grid.GetNumberOfCells()):
        values.InsertNextValue(float(c % 97))
    grid.GetCellData().AddArray(values)
    return grid


class TestTimeSteps(T.TestCase):
    def run_steps(self, grid, name, association, label, expect_kept_split=True):
        prop = scene.standard_property(grid, name=name)
        camera = scene.standard_camera(grid.GetBounds())
        mapper = scene.make_mapper("uvr")
        mapper.SetBackendToCPU()
        mapper.SetSplitCells(SPLIT[0])
        window = scene.Window(grid, mapper, prop, size=SIZE, array=name, association=association)
        times = []
        first = image(window, camera, times)
        if not SPLIT[0]:
            expect_kept_split = False
            T.check(times == [0.0, 0.0] and mapper.GetLastRenderNative(), "%s: native, no split" % label)
        else:
            T.check(times[0] > 0 and times[1] > 0, "%s: the first frame splits and builds the adjacency" % label)
        for step, in_place in ((1, False), (2, True)):
            new_values(grid, name, association, 0.8, 0.1 * step * (prop.GetScalarOpacity().GetRange()[1] or 1.0),
                       in_place)
            frame = image(window, camera, times)
            kept = times == [0.0, 0.0]
            what = "a new array" if not in_place else "the array changed in place"
            if expect_kept_split:
                T.check(kept, "%s, step %d (%s): split and adjacency kept (split %.3f s, adjacency %.3f s)"
                        % (label, step, what, times[0], times[1]))
            if not SPLIT[0]:
                T.check(times == [0.0, 0.0] and mapper.GetLastRenderNative(), "%s, step %d: native, no split"
                        % (label, step))
            T.check(not (frame == first).all(), "%s, step %d: the new values change the picture" % (label, step))
            T.check((frame == fresh_image(grid, name, association, prop, camera)).all(),
                    "%s, step %d (%s): the fresh mapper's image, bit for bit" % (label, step, what))
        window.close()
        return mapper, window

    def test_point_scalars(self):
        self.run_steps(scene.wavelet(14, tetrahedralize=False), "RTData", "point", "hexahedra, point data")

    def test_native(self):
        SPLIT[0] = False
        try:
            self.run_steps(scene.wavelet(14, tetrahedralize=False), "RTData", "point", "native, point data")
            self.run_steps(cell_data_wavelet(), "cellvalue", "cell", "native, cell data")
        finally:
            SPLIT[0] = True

    def test_cell_scalars(self):
        self.run_steps(cell_data_wavelet(), "cellvalue", "cell", "hexahedra, cell data")

    def test_moved_points_split_again(self):
        grid = scene.wavelet(10, tetrahedralize=False)
        prop = scene.standard_property(grid, name="RTData")
        camera = scene.standard_camera(grid.GetBounds())
        mapper = scene.make_mapper("uvr")
        mapper.SetBackendToCPU()
        mapper.SplitCellsOn()
        window = scene.Window(grid, mapper, prop, size=SIZE, array="RTData")
        times = []
        image(window, camera)
        points = grid.GetPoints()
        for i in range(points.GetNumberOfPoints()):
            x, y, z = points.GetPoint(i)
            points.SetPoint(i, x * 1.1, y, z)
        points.Modified()
        image(window, camera, times)
        T.check(times[0] > 0 and times[1] > 0, "moved points: split and adjacency again")
        window.close()

    def test_next_step_in_new_objects(self):
        for label, grid in (("hexahedra", scene.wavelet(10, tetrahedralize=False)), ("tetrahedra", scene.wavelet(10))):
            prop = scene.standard_property(grid, name="RTData")
            camera = scene.standard_camera(grid.GetBounds())
            mapper = scene.make_mapper("uvr")
            mapper.SetBackendToCPU()
            mapper.SplitCellsOn()
            window = scene.Window(grid, mapper, prop, size=SIZE, array="RTData")
            image(window, camera)
            for moved in (False, True):
                step = vtkUnstructuredGrid()
                step.DeepCopy(grid)  # new points, cells and types arrays with the same values
                new_values(step, "RTData", "point", 0.8, 5.0, in_place=False)
                if moved:
                    step.GetPoints().SetPoint(7, *[c + 0.01 for c in step.GetPoints().GetPoint(7)])
                mapper.SetInputData(step)
                times = []
                frame = image(window, camera, times)
                if moved:
                    T.check(times[1] > 0, "%s: a moved point in the next step's copies builds the mesh "
                            "again (split %.3f s, adjacency %.3f s)" % (label, times[0], times[1]))
                else:
                    T.check(times == [0.0, 0.0], "%s: the next step in new objects keeps the split and "
                            "adjacency (split %.3f s, adjacency %.3f s)" % (label, times[0], times[1]))
                T.check((frame == fresh_image(step, "RTData", "point", prop, camera)).all(),
                        "%s, %s: the fresh mapper's image, bit for bit" % (label, "moved" if moved else "same mesh"))
            window.close()

    def test_split_with_added_points(self):
        grid = data.read(T.data("polyhedron2pieces.vtu"))
        values = vtkFloatArray()
        values.SetName("height")
        for i in range(grid.GetNumberOfPoints()):
            values.InsertNextValue(grid.GetPoint(i)[2])
        grid.GetPointData().AddArray(values)
        self.run_steps(grid, "height", "point", "polyhedra", expect_kept_split=False)


if __name__ == "__main__":
    T.main()
