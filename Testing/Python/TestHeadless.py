"""Truly headless: the CPU renderers need no X server and no display at all.

With DISPLAY unset, `uvr-render --mapper cellwalk` and a plain Python script
that asks vtkCellWalkRayCaster for an image both write a PNG, and that PNG
matches the marched reference (PSNR >= 50 dB over the covered pixels).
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


if __name__ == "__main__":
    T.main()
