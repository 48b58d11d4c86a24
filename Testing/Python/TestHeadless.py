"""Truly headless: the CPU renderers need no X server and no display at all.

With DISPLAY unset, `uvr-render --mapper cellwalk` and a plain Python script
that asks vtkCellWalkRayCaster for an image both write a PNG, and that PNG
matches the marched reference (PSNR >= 50 dB over the covered pixels).
The CPU ray casters are VTK image algorithms: in a pipeline (a reader's output port into
vtkCellWalkRayCaster into vtkPNGWriter) the picture is the same as Render() gives; Update draws
again only when something changed (a camera move, a new transfer function point, new scalars on
an input given by SetInputData), and each of those changes the picture.
"""
import os
import subprocess
import sys
import tempfile

import uvrtesting as T
from uvr import data, scene
from vtkmodules.vtkIOImage import vtkPNGReader

env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "XAUTHORITY")}
out = os.environ.get("UVR_TEST_OUTPUT", tempfile.mkdtemp())
spx = T.data("SPX.vtu")
# What the second case runs in a fresh interpreter without a display.
SCRIPT = """
import sys
from uvr import data, scene
grid, name, _ = data.load(sys.argv[1])
prop = scene.standard_property(grid, "two-point", name=name)
image = scene.cellwalk(grid, prop, scene.standard_camera(grid.GetBounds()), (128, 128), array=name)[0]
scene.write_png(image, sys.argv[2])
"""


class TestHeadless(T.TestCase):
    @classmethod
    def setUpClass(cls):
        grid, name, _ = data.load(spx)
        prop = scene.standard_property(grid, "two-point", name=name)
        cls.reference = scene.reference(grid, prop, scene.standard_camera(grid.GetBounds()), (128, 128), array=name)

    def check_png(self, label, path):
        T.check(os.path.exists(path), "%s wrote %s" % (label, path))
        if not os.path.exists(path):
            return
        reader = vtkPNGReader()
        reader.SetFileName(path)
        reader.Update()
        psnr = scene.psnr(self.reference, reader.GetOutput())
        T.figure("%s: PSNR against the reference (dB)" % label, psnr)
        T.check(psnr >= 50, "%s: %.1f dB >= 50" % (label, psnr))

    def test_uvr_render_without_display(self):
        png = os.path.join(out, "headless-uvr-render.png")
        result = subprocess.run([os.path.join(os.environ["UVR_BINARY_DIR"], "bin", "uvr-render"), spx, "--mapper",
                                 "cellwalk", "--size", "128", "128", "-o", png],
                                env=env, capture_output=True, text=True, timeout=300)
        T.check(result.returncode == 0, "uvr-render without a display exits 0 (%s)" % result.stderr.strip()[-200:])
        self.check_png("uvr-render, no display", png)

    def test_python_script_without_display(self):
        png = os.path.join(out, "headless-python.png")
        result = subprocess.run([sys.executable, "-c", SCRIPT, spx, png], env=env, capture_output=True, text=True,
                                timeout=300)
        T.check(result.returncode == 0, "a Python script without a display exits 0 (%s)" % result.stderr.strip()[-200:])
        self.check_png("Python script, no display", png)

    def test_pipeline(self):
        import uvr
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
        from vtkmodules.vtkCommonCore import vtkCommand
        from vtkmodules.util.numpy_support import vtk_to_numpy
        reader = vtkXMLUnstructuredGridReader()
        reader.SetFileName(spx)
        reader.Update()
        grid = reader.GetOutput()
        name, _ = data.pick_array(grid)
        prop = scene.standard_property(grid, "two-point", name=name)
        camera = scene.standard_camera(grid.GetBounds())
        caster = uvr.vtkCellWalkRayCaster()
        caster.SetInputConnection(reader.GetOutputPort())
        caster.SetArrayName(name)
        caster.SetVolumeProperty(prop)
        caster.SetCamera(camera)
        runs = []
        caster.AddObserver(vtkCommand.StartEvent, lambda *args: runs.append(1))
        png = os.path.join(out, "headless-pipeline.png")
        from vtkmodules.vtkImagingCore import vtkImageShiftScale
        from vtkmodules.vtkIOImage import vtkPNGWriter
        to_bytes = vtkImageShiftScale()
        to_bytes.SetInputConnection(caster.GetOutputPort())
        to_bytes.SetScale(255.0)
        to_bytes.ClampOverflowOn()
        to_bytes.SetOutputScalarTypeToUnsignedChar()
        writer = vtkPNGWriter()
        writer.SetInputConnection(to_bytes.GetOutputPort())
        writer.SetFileName(png)
        writer.Write()
        self.check_png("vtkCellWalkRayCaster in a pipeline", png)

        # Changes of the input data itself are seen through SetInputData (VTK tracks a filter's
        # output edited in place only when the filter runs again).
        caster.SetInputData(grid)
        caster.Update()
        runs[:] = [1]

        def rgb():
            caster.Update()
            return vtk_to_numpy(caster.GetOutput().GetPointData().GetArray("RGB")).copy()

        first = rgb()
        T.check(len(runs) == 1 and (rgb() == first).all() and len(runs) == 1,
                "Update without a change draws nothing again (%d executions)" % len(runs))
        changes = (("a camera move", lambda: camera.Azimuth(20.0)),
                   ("a new opacity point", lambda: prop.GetScalarOpacity().AddPoint(
                       sum(prop.GetScalarOpacity().GetRange()) / 2, 0.8)),
                   ("new scalars", lambda: scale(grid, name)))
        for label, change in changes:
            before = rgb()
            count = len(runs)
            change()
            after = rgb()
            T.check(len(runs) == count + 1 and abs(after - before).max() > 0.02,
                    "%s: Update draws again (%d execution) and the picture changes (%.3f)"
                    % (label, len(runs) - count, abs(after - before).max()))


def scale(grid, name):
    values = grid.GetPointData().GetArray(name)
    for i in range(values.GetNumberOfTuples()):
        values.SetTuple1(i, 0.5 * values.GetTuple1(i))
    values.Modified()


if __name__ == "__main__":
    T.main()
