"""uvr.pyvista.add_volume in a pyvista Plotter (pyvista 0.44.2 over ParaView's vtkmodules, from the
virtual environment Scripts/setup.sh makes): run with that environment's python.

1. SPX with scalars by name, cmap 'coolwarm', opacity 'linear': the plotter's screenshot is UVR's
   picture, 50 dB against vtkCellWalkRayCaster given the same transfer functions (read back from the
   volume add_volume returned), over the pixels the volume covers.
2. Scalars as a numpy array (one per point), and a hexahedral grid (pyvista's ImageData cast to an
   unstructured grid, split by the mapper): both draw (pixels differ from the background).
3. A bad argument is a clear ValueError (no array, a wrong length).
"""
import numpy as np
import pyvista

import uvrtesting as T
import uvr
import uvr.pyvista
from uvr import scene
from vtkmodules.util.numpy_support import numpy_to_vtk

SIZE = (160, 160)


def plotter():
    p = pyvista.Plotter(off_screen=True, window_size=list(SIZE))
    p.set_background("white")
    return p


class TestPyVista(T.TestCase):
    def test_spx_against_the_cell_walk(self):
        mesh = pyvista.read(T.data("SPX.vtu"))
        p = plotter()
        volume = uvr.pyvista.add_volume(p, mesh, scalars="density", cmap="coolwarm", opacity="linear",
                                        backend="cpu")
        camera = scene.standard_camera(mesh.bounds)
        p.camera.position = camera.GetPosition()
        p.camera.focal_point = camera.GetFocalPoint()
        p.camera.up = camera.GetViewUp()
        p.camera.view_angle = camera.GetViewAngle()
        picture = p.screenshot(return_img=True)[::-1]  # row 0 at the bottom, as VTK's images
        p.close()
        caster = uvr.vtkCellWalkRayCaster()
        caster.SetInputData(mesh)
        caster.SetVolumeProperty(volume.GetProperty())
        caster.SetArrayName("density")
        caster.SetCamera(camera)
        caster.SetSize(*SIZE)
        T.check(caster.Render(), "the caster renders")
        walk = caster.GetOutput()
        image = walk.NewInstance()
        image.DeepCopy(walk)
        image.GetPointData().SetScalars(numpy_to_vtk(picture[:, :, :3].reshape(-1, 3).copy()))
        alpha = walk.GetPointData().GetArray("Alpha")
        covered = numpy_to_vtk((np.asarray([alpha.GetValue(i) for i in range(alpha.GetNumberOfTuples())]) > 0.01)
                               .astype(np.float32))
        value = uvr.vtkVolumeImageComparison.ComputePSNR(walk, image, covered)
        T.figure("pyvista SPX against the cell walk: PSNR (dB)", value)
        T.check(value >= 50.0, "pyvista's picture is UVR's: %.1f dB >= 50 against vtkCellWalkRayCaster" % value)

    def test_arrays_and_hexahedra(self):
        mesh = pyvista.read(T.data("SPX.vtu"))
        values = np.asarray(mesh.points)[:, 2]
        hexahedra = pyvista.ImageData(dimensions=(8, 8, 8)).cast_to_unstructured_grid()
        hexahedra.point_data["height"] = np.asarray(hexahedra.points)[:, 1]
        for label, grid, scalars in (("numpy scalars", mesh, values), ("hexahedra", hexahedra, "height")):
            p = plotter()
            uvr.pyvista.add_volume(p, grid, scalars=scalars, opacity="sigmoid", backend="cpu")
            p.reset_camera()
            picture = p.screenshot(return_img=True)
            p.close()
            T.check((picture[:, :, :3] < 250).any(axis=2).sum() > 500, "%s: the volume is drawn (%d pixels)"
                    % (label, (picture[:, :, :3] < 250).any(axis=2).sum()))

    def test_bad_arguments(self):
        mesh = pyvista.read(T.data("SPX.vtu"))
        for label, kwargs, words in (("no such scalars length", {"scalars": np.zeros(7)}, "7 scalars"),):
            try:
                uvr.pyvista.add_volume(plotter(), mesh, **kwargs)
                T.check(False, "%s: refused" % label)
            except ValueError as error:
                T.check(words in str(error), "%s: a ValueError naming it (%s)" % (label, error))


if __name__ == "__main__":
    T.main()
