"""Arrays as VTK and ParaView select them, one rule for every backend and the CPU casters
(uvrVTKScalars.h): point or cell data by ScalarMode / SelectScalarArray; a component, or the
magnitude, by ScalarComponent (ArrayComponent), whose default follows the colour transfer function's
VectorMode and VectorComponent (what ParaView's "Color By" with a component sets).

1. A 3-component point array on a 10^3 wavelet: with the default, the colour transfer function's
   VectorMode MAGNITUDE, COMPONENT 2 and the plain default (component 0) give the same picture, bit
   for bit, as ScalarComponent -1, 2 and 0 set explicitly, on the CPU and OpenGL backends;
   GetLastScalarComponent says which; vtkCellWalkRayCaster follows the same rule (50 dB against the
   mapper's CPU picture each time); the three pictures differ from each other.
2. A 6-component array (ParaView's own Volume crashes on one): the magnitude and component 5 draw,
   on both backends, at 50 dB against vtkCellWalkRayCaster with the same component; component 6
   is refused with a message naming the array and its 6 components, and nothing is drawn.
3. Cell data chosen by SetScalarModeToUseCellFieldData and the array's name (a point array of the
   same grid left beside it): both backends draw the cell values, 50 dB against the caster.
"""
import uvrtesting as T
import uvr
from uvr import scene
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkFloatArray

M = uvr.vtkMPVOProjectedTetrahedraMapper
BAR = 50.0


def vector_grid():
    grid = scene.wavelet(10)
    rt = grid.GetPointData().GetArray("RTData")
    three = vtkFloatArray()
    three.SetName("three")
    three.SetNumberOfComponents(3)
    six = vtkFloatArray()
    six.SetName("six")
    six.SetNumberOfComponents(6)
    for i in range(grid.GetNumberOfPoints()):
        x, y, z = grid.GetPoint(i)
        v = rt.GetValue(i)
        three.InsertNextTuple((v, 20.0 * x, 10.0 * y * z))
        six.InsertNextTuple((v, x, y, z, x * y, 0.5 * v + 30.0 * z))
    grid.GetPointData().AddArray(three)
    grid.GetPointData().AddArray(six)
    cells = vtkFloatArray()
    cells.SetName("cellvalue")
    for c in range(grid.GetNumberOfCells()):
        cells.InsertNextValue(float((c * 37) % 101))
    grid.GetCellData().AddArray(cells)
    return grid


def prop_for(grid, name, component, association="point", vector_mode=None, vector_component=0):
    """The standard property over the range of that component, its colour function set to choose."""
    attributes = grid.GetPointData() if association == "point" else grid.GetCellData()
    lo, hi = attributes.GetArray(name).GetRange(component)
    prop = scene.make_property((lo, hi), "two-point", "ramp", scene.diagonal(grid.GetBounds()) / 50.0)
    color = prop.GetRGBTransferFunction(0)
    if vector_mode == "magnitude":
        color.SetVectorModeToMagnitude()
    elif vector_mode == "component":
        color.SetVectorModeToComponent()
        color.SetVectorComponent(vector_component)
    return prop


def mapper_picture(grid, name, prop, backend, component=None, association="point"):
    mapper = M()
    mapper.SetBackend(backend)
    if component is not None:
        mapper.SetScalarComponent(component)
    image = scene.render_image(grid, mapper, prop, scene.standard_camera(grid.GetBounds()), array=name,
                               association=association)
    return vtk_to_numpy(image.GetPointData().GetScalars()).copy(), image, mapper


def caster_picture(grid, name, prop, component=None):
    caster = uvr.vtkCellWalkRayCaster()
    caster.SetInputData(grid)
    caster.SetVolumeProperty(prop)
    caster.SetCamera(scene.standard_camera(grid.GetBounds()))
    caster.SetArrayName(name)
    if component is not None:
        caster.SetArrayComponent(component)
    T.check(caster.Render(), "the caster renders %s" % name)
    return caster.GetOutput()


class TestArraySelection(T.TestCase):
    def test_component_follows_transfer_function(self):
        grid = vector_grid()
        pictures = {}
        for label, mode, component, explicit in (("magnitude", "magnitude", 0, -1),
                                                 ("component 2", "component", 2, 2),
                                                 ("default", None, 0, 0)):
            prop = prop_for(grid, "three", explicit, vector_mode=mode, vector_component=component)
            for backend, backend_name in ((M.CPU, "CPU"), (M.OPENGL, "OPENGL")):
                followed, image, mapper = mapper_picture(grid, "three", prop, backend)
                T.check(mapper.GetLastScalarComponent() == explicit, "%s, %s: LastScalarComponent %d (want %d)"
                        % (label, backend_name, mapper.GetLastScalarComponent(), explicit))
                told, _, _ = mapper_picture(grid, "three", prop, backend, explicit)
                T.check((followed == told).all(), "%s, %s: the transfer function's choice is ScalarComponent %d, "
                        "bit for bit" % (label, backend_name, explicit))
                if backend == M.CPU:
                    pictures[label] = image
                    walk = caster_picture(grid, "three", prop)
                    value = scene.psnr(walk, image, covered=False)
                    T.check(value >= BAR, "%s: vtkCellWalkRayCaster follows the same rule (%.1f dB >= %.0f)"
                            % (label, value, BAR))
        for a, b in (("magnitude", "component 2"), ("magnitude", "default"), ("component 2", "default")):
            value = scene.psnr(pictures[a], pictures[b], covered=False)
            T.check(value < 40.0, "%s and %s differ (%.1f dB < 40)" % (a, b, value))

    def test_six_components(self):
        grid = vector_grid()
        for component in (-1, 5):
            prop = prop_for(grid, "six", component)
            walk = caster_picture(grid, "six", prop, component)
            for backend, backend_name in ((M.CPU, "CPU"), (M.OPENGL, "OPENGL")):
                _, image, mapper = mapper_picture(grid, "six", prop, backend, component)
                value = scene.psnr(walk, image, covered=False)
                T.check(mapper.GetNumberOfTetsDrawn() > 0 and value >= BAR,
                        "6 components, component %d, %s: draws (%d tets), %.1f dB >= %.0f against the caster"
                        % (component, backend_name, mapper.GetNumberOfTetsDrawn(), value, BAR))
        mapper = M()
        messages = T.Messages(mapper)
        mapper.SetScalarComponent(6)
        window = scene.Window(grid, mapper, prop_for(grid, "six", 0), array="six")
        window.render(scene.standard_camera(grid.GetBounds()))
        window.close()
        T.check(any("Component 6 does not exist" in m and "'six' has 6 components" in m for m in messages.errors),
                "component 6 of 6 is refused with a message naming the array (%s)" % messages.errors[:1])
        T.check(mapper.GetNumberOfTetsDrawn() == 0, "nothing drawn for a component that does not exist")

    def test_cell_data_by_name(self):
        grid = vector_grid()
        prop = prop_for(grid, "cellvalue", 0, association="cell")
        walk = caster_picture(grid, "cellvalue", prop)
        for backend, backend_name in ((M.CPU, "CPU"), (M.OPENGL, "OPENGL")):
            _, image, mapper = mapper_picture(grid, "cellvalue", prop, backend, association="cell")
            value = scene.psnr(walk, image, covered=False)
            T.check(value >= BAR, "cell data by name, %s: %.1f dB >= %.0f against the caster"
                    % (backend_name, value, BAR))


if __name__ == "__main__":
    T.main()
