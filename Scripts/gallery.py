"""The README's picture gallery: the bundled tornado, SPX, Blunt Fin and Combustor, each drawn by
UVR's mapper, VTK's projected tetrahedra, VTK's ray caster and the marched reference, one row per
dataset, and the table of each picture's PSNR against the reference (over the covered pixels).

    PYTHONPATH=build/python Testing/with-xvfb.sh /usr/bin/python3 Scripts/gallery.py [OUT.png]

Writes OUT.png (default docs/gallery.png) and prints the Markdown table. Standard scene: two-point
opacity, ResetCamera with azimuth 30 and elevation 20, 192 x 192 a picture. With --modes it writes
docs/modes.png instead: SPX and Combustor by UVR's cell walk, composite, shaded, maximum intensity,
additive and absorption (five-point opacity).
"""
import os
import sys

import numpy as np
import uvr
from uvr import data, scene
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkObject
from vtkmodules.vtkCommonDataModel import vtkImageData

SIZE = (192, 192)
HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "Testing", "Data")
COLUMNS = (("UVR", "uvr"), ("VTK PT", "pt"), ("VTK ray cast", "raycast"))


def rgb8(image):
    """An image's RGB as rows of bytes, row 0 at the top."""
    values = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(SIZE[1], SIZE[0], -1)[:, :, :3]
    if values.dtype != np.uint8:
        values = np.clip(np.rint(255.0 * values), 0, 255).astype(np.uint8)
    return values[::-1]


def datasets():
    source = uvr.vtkTornadoSource()
    source.SetResolution(12)
    source.Update()
    grid = source.GetOutput()
    yield "tornado", grid, data.pick_array(grid)[0]
    for label, name in (("SPX", "SPX.vtu"), ("Blunt Fin", "bluntfinxyz.bin"), ("Combustor", "combxyz.bin")):
        grid, array, _ = data.load(os.path.join(DATA, name))
        yield label, grid, array


def write_picture(rows, out):
    picture = np.concatenate(rows, axis=0)
    image = vtkImageData()
    image.SetDimensions(picture.shape[1], picture.shape[0], 1)
    image.GetPointData().SetScalars(numpy_to_vtk(picture[::-1].reshape(-1, 3).copy()))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    scene.write_png(image, out)
    print("wrote %s" % os.path.abspath(out), file=sys.stderr)


def modes():
    rows = []
    for label, name in (("SPX", "SPX.vtu"), ("Combustor", "combxyz.bin")):
        grid, array, _ = data.load(os.path.join(DATA, name))
        camera = scene.standard_camera(grid.GetBounds())
        tiles = []
        for mode in ("composite", "shaded", "maximum", "additive", "absorption"):
            prop = scene.standard_property(grid, "five-point", name=array)
            if mode == "shaded":
                prop.ShadeOn()
                prop.SetAmbient(0.3)
                prop.SetDiffuse(0.7)
                prop.SetSpecular(0.3)
                prop.SetSpecularPower(20.0)
            blend = mode if mode not in ("composite", "shaded") else "composite"
            tiles.append(rgb8(scene.cellwalk(grid, prop, camera, SIZE, array=array, blend=blend)[0]))
        rows.append(np.concatenate(tiles, axis=1))
    write_picture(rows, os.path.join(HERE, "..", "docs", "modes.png"))
    return 0


def main(argv):
    if "--modes" in argv:
        return modes()
    out = argv[1] if len(argv) > 1 else os.path.join(HERE, "..", "docs", "gallery.png")
    vtkObject.GlobalWarningDisplayOff()
    rows, table = [], []
    for label, grid, name in datasets():
        prop = scene.standard_property(grid, "two-point", name=name)
        camera = scene.standard_camera(grid.GetBounds())
        reference = scene.reference(grid, prop, camera, SIZE, array=name)
        tiles, psnrs = [], []
        for title, mapper in COLUMNS:
            image = scene.render_image(grid, scene.make_mapper(mapper), prop, camera, array=name, size=SIZE)
            tiles.append(rgb8(image))
            psnrs.append(scene.psnr(reference, image))
        tiles.append(rgb8(reference))
        rows.append(np.concatenate(tiles, axis=1))
        table.append((label, grid.GetNumberOfCells(), psnrs))
        print("%s done" % label, file=sys.stderr)
    write_picture(rows, out)
    print("| dataset | tets | " + " | ".join(title for title, _ in COLUMNS) + " | reference |")
    print("|---|---|" + "---|" * (len(COLUMNS) + 1))
    for label, cells, psnrs in table:
        print("| %s | %d | %s | - |" % (label, cells, " | ".join("%.1f dB" % p for p in psnrs)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
