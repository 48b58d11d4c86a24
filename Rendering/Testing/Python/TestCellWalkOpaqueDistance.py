"""vtkCellWalkRayCaster stops each ray at its OpaqueDistance, exactly as the marched reference does.

Scene: a 20^3 wavelet (tets), two-point and five-point opacity, perspective and parallel, 128x128.
OpaqueDistance (distance along each ray from its near-plane start, as for vtkMarchedVolumeReference)
is a field that cuts the volume at depths varying from 10 to 110 percent of the near-plane-to-focal-
point distance; 16 columns have no limit (+inf) and 8 rows are stopped at the near plane (0).
Checks: PSNR >= 50 dB over the covered pixels against the marched reference given the same
distances; the distances matter (the unstopped image is more than 20 dB further from that
reference); rows stopped at 0 have zero opacity; columns at +inf match the unstopped image.
"""
import functools
import math

import uvrtesting as T
import uvr
from uvr import scene
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkObject
from vtkmodules.vtkCommonDataModel import vtkImageData

vtkObject.GlobalWarningDisplayOff()
THRESHOLD = 50.0
SIZE = (128, 128)
FREE_COLUMNS = 16
STOPPED_ROWS = 8


def distance_field(camera):
    near = camera.GetClippingRange()[0]
    span = camera.GetDistance() - near
    values = vtkDoubleArray()
    values.SetNumberOfTuples(SIZE[0] * SIZE[1])
    for j in range(SIZE[1]):
        for i in range(SIZE[0]):
            if i < FREE_COLUMNS:
                d = math.inf
            elif j < STOPPED_ROWS:
                d = 0.0
            else:
                d = span * (0.6 + 0.5 * math.sin(i / 7.0) * math.cos(j / 11.0))
            values.SetValue(j * SIZE[0] + i, d)
    image = vtkImageData()
    image.SetDimensions(SIZE[0], SIZE[1], 1)
    image.GetPointData().SetScalars(values)
    return image


def render(renderer_class, grid, prop, camera, distances):
    renderer = renderer_class()
    renderer.SetInputData(grid)
    renderer.SetVolumeProperty(prop)
    renderer.SetCamera(camera)
    renderer.SetSize(*SIZE)
    renderer.SetOpaqueDistance(distances)
    T.check(renderer.Render(), "%s renders with OpaqueDistance" % renderer.GetClassName())
    out = vtkImageData()
    out.DeepCopy(renderer.GetOutput())
    return out


def alpha_of(image, i, j):
    return image.GetPointData().GetArray("Alpha").GetValue(j * SIZE[0] + i)


@functools.lru_cache(maxsize=None)
def wavelet():
    return scene.wavelet(20)


def check_stopped(opacity, parallel):
    grid = wavelet()
    label = "%s, %s" % (opacity, "parallel" if parallel else "perspective")
    prop = scene.standard_property(grid, opacity)
    camera = scene.standard_camera(grid.GetBounds(), parallel=parallel)
    distances = distance_field(camera)
    reference = render(uvr.vtkMarchedVolumeReference, grid, prop, camera, distances)
    image = render(uvr.vtkCellWalkRayCaster, grid, prop, camera, distances)
    unstopped = render(uvr.vtkCellWalkRayCaster, grid, prop, camera, None)

    psnr = scene.psnr(reference, image)
    T.figure("%s: cell walk vs reference, both stopped (dB)" % label, psnr)
    T.check(psnr >= THRESHOLD, "%s: %.1f dB >= %.0f" % (label, psnr, THRESHOLD))
    ignored = scene.psnr(reference, unstopped)
    T.figure("%s: unstopped cell walk vs stopped reference (dB)" % label, ignored)
    T.check(ignored < psnr - 20.0, "%s: the distances matter (%.1f dB without them)" % (label, ignored))

    stopped = max(alpha_of(image, i, j) for j in range(STOPPED_ROWS) for i in range(FREE_COLUMNS, SIZE[0]))
    T.check(stopped == 0.0, "%s: rays stopped at the near plane stay empty (max alpha %g)" % (label, stopped))
    free = max(abs(alpha_of(image, i, j) - alpha_of(unstopped, i, j))
               for j in range(SIZE[1]) for i in range(FREE_COLUMNS))
    T.check(free < 1e-6, "%s: rays without a limit match the unstopped image (%g)" % (label, free))


class TestCellWalkOpaqueDistance(T.TestCase):
    def test_two_point_perspective(self):
        check_stopped("two-point", False)

    def test_two_point_parallel(self):
        check_stopped("two-point", True)

    def test_five_point_perspective(self):
        check_stopped("five-point", False)

    def test_five_point_parallel(self):
        check_stopped("five-point", True)


if __name__ == "__main__":
    T.main()
