"""Render an unstructured volume with UVR's mapper, in a plain VTK pipeline.

    PYTHONPATH=build/python /usr/bin/python3 Examples/render_volume.py [FILE] [-o out.png]

FILE defaults to the bundled SPX dataset (Testing/Data/SPX.vtu); any file uvr.data reads works
(hexahedral and mixed meshes are split into tetrahedra by vtkCrackFreeTetrahedralize). Needs an
X display (run it under Testing/with-xvfb.sh on a headless machine).
"""
import argparse
import os
import sys

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume,
                                         vtkVolumeProperty, vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import uvr
from uvr import data

HERE = os.path.dirname(os.path.abspath(__file__))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("file", nargs="?", default=os.path.join(HERE, "..", "Testing", "Data", "SPX.vtu"))
    parser.add_argument("-o", "--output", default="render_volume.png")
    parser.add_argument("--size", type=int, default=512)
    args = parser.parse_args(argv)

    grid, name, association = data.load(args.file)  # tetrahedra, the scalar array chosen
    lo, hi = grid.GetPointData().GetArray(name).GetRange() if association == "point" else \
        grid.GetCellData().GetArray(name).GetRange()

    color = vtkColorTransferFunction()
    color.AddRGBPoint(lo, 0.23, 0.30, 0.75)
    color.AddRGBPoint(0.5 * (lo + hi), 0.87, 0.87, 0.87)
    color.AddRGBPoint(hi, 0.71, 0.02, 0.15)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(lo, 0.0)
    opacity.AddPoint(hi, 0.3)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    bounds = grid.GetBounds()
    diagonal = sum((bounds[2 * a + 1] - bounds[2 * a]) ** 2 for a in range(3)) ** 0.5
    prop.SetScalarOpacityUnitDistance(diagonal / 50)

    mapper = uvr.vtkMPVOProjectedTetrahedraMapper()  # Backend AUTO: the CPU cell walk under llvmpipe
    mapper.SetInputData(grid)
    mapper.SelectScalarArray(name)
    if association == "cell":
        mapper.SetScalarModeToUseCellFieldData()
    else:
        mapper.SetScalarModeToUsePointFieldData()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtkRenderer()
    renderer.SetBackground(1, 1, 1)
    renderer.AddVolume(volume)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Azimuth(30)
    renderer.GetActiveCamera().Elevation(20)
    renderer.GetActiveCamera().OrthogonalizeViewUp()
    renderer.ResetCameraClippingRange()
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)  # the mapper reads the depth buffer, which a multisampled one hides
    window.SetSize(args.size, args.size)
    window.AddRenderer(renderer)
    window.Render()

    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    writer = vtkPNGWriter()
    writer.SetInputConnection(grab.GetOutputPort())
    writer.SetFileName(args.output)
    writer.Write()
    print("render_volume: %s (%d tets, '%s'), backend %s -> %s"
          % (args.file, grid.GetNumberOfCells(), name, "CPU" if mapper.GetLastBackend() == mapper.CPU else "OpenGL",
             os.path.abspath(args.output)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
