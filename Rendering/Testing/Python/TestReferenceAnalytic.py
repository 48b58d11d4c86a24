"""The marched reference against closed forms: a uniform box of tetrahedra.

Constant scalar, constant opacity o, unit distance u: tau = o / u. Seen along an
axis with a parallel camera, every ray through the box crosses its full depth L,
so alpha = 1 - exp(-tau L) exactly and, with colour c over a white background,
RGB = c alpha + (1 - alpha). Several L and tau, and a perspective view whose
chord lengths come from a ray-box intersection per pixel.
"""
import math

import uvrtesting as T
from uvr import scene
import uvr
from vtkmodules.vtkCommonCore import vtkFloatArray
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkCommonMath import vtkMatrix4x4
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty


def box(length_z, resolution=4):
    """A tornado-source mesh (conforming tets) scaled to 1 x 1 x length_z, scalar constant 1."""
    source = uvr.vtkTornadoSource()
    source.SetResolution(resolution)
    source.Update()
    grid = source.GetOutput()
    points = grid.GetPoints()
    for i in range(points.GetNumberOfPoints()):
        x, y, z = points.GetPoint(i)
        points.SetPoint(i, x, y, z * length_z)
    scalars = vtkFloatArray()
    scalars.SetName("one")
    scalars.SetNumberOfTuples(points.GetNumberOfPoints())
    scalars.Fill(1.0)
    grid.GetPointData().SetScalars(scalars)
    return grid


def uniform_property(opacity, unit_distance, color=(0.2, 0.5, 0.9)):
    ctf = vtkColorTransferFunction()
    ctf.AddRGBPoint(0.0, *color)
    ctf.AddRGBPoint(2.0, *color)
    otf = vtkPiecewiseFunction()
    otf.AddPoint(0.0, opacity)
    otf.AddPoint(2.0, opacity)
    prop = vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetScalarOpacityUnitDistance(unit_distance)
    return prop


def axis_view(grid, parallel=True):
    camera = scene.standard_camera(grid.GetBounds(), 0.0, 0.0, parallel)
    camera.SetParallelScale(0.45)  # every pixel inside the 1 x 1 face
    return camera


class TestReferenceAnalytic(T.TestCase):
    def test_axis_aligned_boxes(self):
        worst = 0.0
        color = (0.2, 0.5, 0.9)
        for length in (0.5, 1.0, 3.0):
            grid = box(length)
            for opacity, unit in ((0.05, 1.0), (0.5, 1.0), (1.0, 0.25)):
                tau = opacity / unit
                expected = 1.0 - math.exp(-tau * length)
                camera = axis_view(grid)
                image = scene.reference(grid, uniform_property(opacity, unit, color), camera, (32, 32), 200)
                alpha = image.GetPointData().GetArray("Alpha")
                rgb = image.GetPointData().GetScalars()
                error = 0.0
                for p in range(alpha.GetNumberOfTuples()):
                    error = max(error, abs(alpha.GetValue(p) - expected))
                    for c in range(3):
                        error = max(error, abs(rgb.GetComponent(p, c) - (color[c] * expected + 1.0 - expected)))
                worst = max(worst, error)
                T.check(error < 2e-6, "box L=%g tau=%g: alpha %.6f, max |error| %.2e < 2e-6" % (
                    length, tau, expected, error))

    def test_perspective_box(self):
        # Every ray has its own chord; compare with the slab intersection.
        grid = box(2.0)
        camera = scene.standard_camera(grid.GetBounds(), 35.0, 25.0, False)
        tau = 0.7
        image = scene.reference(grid, uniform_property(0.7, 1.0), camera, (48, 48), 4000)
        matrix = vtkMatrix4x4()
        matrix.DeepCopy(camera.GetCompositeProjectionTransformMatrix(1.0, -1.0, 1.0))
        matrix.Invert()

        def unproject(x, y, z):
            h = matrix.MultiplyPoint((x, y, z, 1.0))
            return [h[i] / h[3] for i in range(3)]

        bounds = grid.GetBounds()
        alpha = image.GetPointData().GetArray("Alpha")
        error = 0.0
        tested = 0
        for j in range(48):
            for i in range(48):
                x, y = 2.0 * (i + 0.5) / 48 - 1.0, 2.0 * (j + 0.5) / 48 - 1.0
                near, far = unproject(x, y, -1.0), unproject(x, y, 1.0)
                d = [far[a] - near[a] for a in range(3)]
                n = math.sqrt(sum(v * v for v in d))
                d = [v / n for v in d]
                t0, t1 = 0.0, n
                for a in range(3):
                    if abs(d[a]) < 1e-15:
                        continue
                    ta, tb = sorted(((bounds[2 * a] - near[a]) / d[a], (bounds[2 * a + 1] - near[a]) / d[a]))
                    t0, t1 = max(t0, ta), min(t1, tb)
                chord = max(0.0, t1 - t0)
                if chord < 0.05:
                    continue  # grazing rays: the midpoint rule's sample can fall on either side of an edge
                tested += 1
                error = max(error, abs(alpha.GetValue(i + 48 * j) - (1.0 - math.exp(-tau * chord))))
        T.figure("perspective box: max |alpha error| over %d rays" % tested, error)
        T.check(tested > 500 and error < 1e-4,
                "perspective box: alpha = 1 - exp(-tau * chord) within 1e-4 (%.2e)" % error)


if __name__ == "__main__":
    T.main()
