"""Stored, reviewed baselines under Testing/Data/Baseline, compared with VTK's own vtkTesting.

- TornadoReference.png: the marched reference of the bundled tornado, 128 x 128, two-point opacity.
- SPXCellWalk.png: UVR's cell-walk ray caster on SPX, 128 x 128, five-point opacity.
- BluntFinCellWalk.png: the cell walk on Blunt Fin, parallel axis-aligned view.

vtkTesting's image difference (threshold 0.05: these renderers are deterministic) must pass. Run with
UVR_UPDATE_BASELINES=1 to write new baselines into the output folder for review (never in place).
"""
import os
import tempfile

import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.vtkCommonCore import vtkObject

vtkObject.GlobalWarningDisplayOff()
BASELINES = os.path.join(T.DATA, "Baseline")
OUT = os.environ.get("UVR_TEST_OUTPUT", tempfile.mkdtemp())
os.makedirs(OUT, exist_ok=True)
THRESHOLD = 0.05


def check(name, image):
    png = os.path.join(OUT, name)
    scene.write_png(image, png)
    T.check_baseline(name, png, OUT, THRESHOLD)


class TestBaselineImages(T.TestCase):
    def test_tornado_reference(self):
        source = uvr.vtkTornadoSource()
        source.Update()
        tornado = source.GetOutput()
        prop = scene.standard_property(tornado, "two-point")
        check("TornadoReference.png", scene.reference(tornado, prop, scene.standard_camera(tornado.GetBounds())))

    def test_spx_cell_walk(self):
        spx, name, _ = data.load(T.data("SPX.vtu"))
        prop = scene.standard_property(spx, "five-point", name=name)
        check("SPXCellWalk.png", scene.cellwalk(spx, prop, scene.standard_camera(spx.GetBounds()), array=name)[0])

    def test_blunt_fin_cell_walk(self):
        fin, name, _ = data.load(T.data("bluntfinxyz.bin"))
        prop = scene.standard_property(fin, "two-point", name=name)
        check("BluntFinCellWalk.png",
              scene.cellwalk(fin, prop, scene.standard_camera(fin.GetBounds(), 0, 0, True), array=name)[0])


if __name__ == "__main__":
    T.main()
