"""uvr-render's default mapper and the example script, with a display, against the reference.

`uvr-render` (default mapper: UVR's vtkMPVOProjectedTetrahedraMapper in a render window),
`uvr-render --mapper uvr-gl` (its OpenGL projected tetrahedra) and Examples/render_volume.py
render SPX and a hexahedral dataset (hexa.vtk, split by vtkCrackFreeTetrahedralize) at
128 x 128 in the standard scene; each PNG must match the marched reference to 40 dB over the
covered pixels (they reach about 56 dB, the 8-bit floor).
"""
import os
import subprocess
import sys
import tempfile

import uvrtesting as T
from uvr import data, scene
from vtkmodules.vtkIOImage import vtkPNGReader

BIN = os.path.join(os.environ["UVR_BINARY_DIR"], "bin", "uvr-render")
EXAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Examples", "render_volume.py")
OUT = os.environ.get("UVR_TEST_OUTPUT", tempfile.mkdtemp())


def psnr_of(png, reference):
    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    return scene.psnr(reference, reader.GetOutput())


def check_examples(filename):
    grid, name, _ = data.load(T.data(filename))
    prop = scene.standard_property(grid, "two-point", name=name)
    reference = scene.reference(grid, prop, scene.standard_camera(grid.GetBounds()), (128, 128), array=name)
    runs = [("uvr-render", [BIN, T.data(filename), "--size", "128", "128"]),
            ("uvr-render --mapper uvr-gl", [BIN, T.data(filename), "--size", "128", "128", "--mapper", "uvr-gl"]),
            ("Examples/render_volume.py", [sys.executable, EXAMPLE, T.data(filename), "--size", "128"])]
    for label, command in runs:
        png = os.path.join(OUT, "example-%s-%s.png" % (filename.replace(".", "_"), len(command)))
        if os.path.exists(png):
            os.remove(png)
        result = subprocess.run(command + ["-o", png], capture_output=True, text=True, timeout=600)
        T.check(result.returncode == 0 and os.path.exists(png),
                "%s %s writes a PNG (%s)" % (label, filename, result.stderr.strip()[-300:]))
        if os.path.exists(png):
            value = psnr_of(png, reference)
            T.figure("%s %s: PSNR against the reference (dB)" % (label, filename), value)
            T.check(value >= 40, "%s %s: %.1f dB >= 40" % (label, filename, value))


class TestRenderExamples(T.TestCase):
    def test_display(self):
        T.check(bool(os.environ.get("DISPLAY")), "a display is there (this test runs under with-xvfb.sh)")

    def test_spx(self):
        check_examples("SPX.vtu")

    def test_hexahedra(self):
        check_examples("hexa.vtk")


if __name__ == "__main__":
    T.main()
