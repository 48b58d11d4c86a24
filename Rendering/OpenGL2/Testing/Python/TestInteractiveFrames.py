"""Interactive frames of UVR's mapper (CPU backend): fewer rays while the camera moves, the exact
image when it stops.

1. A still frame (the render window's DesiredUpdateRate at the interactor's still value) is the
   same image, bit for bit, with AutoAdjustSampleDistances on (the default) and off.
2. A fixed ImageSampleDistance of 3 casts a ninth of the rays: the frame says so, differs from the
   still frame, and stays within 30 dB of it on a smooth field (bilinear reconstruction).
3. With a budget no frame can meet (DesiredUpdateRate 1000), the distance grows, up to
   MaximumImageSampleDistance; back at the still rate, the next frame is the exact still image again.
4. The same with opaque geometry in the scene (the coarse rays stop at the depth buffer too).
5. The OpenGL backend draws every pixel whatever the settings.
"""
import uvrtesting as T
from uvr import scene
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

STILL_RATE = 0.0001  # vtkRenderWindowInteractor's StillUpdateRate
SIZE = (160, 128)


def wavelet_scene(mapper_name="uvr", sphere=False):
    grid = scene.wavelet(24)
    prop = scene.standard_property(grid, name="RTData")
    mapper = scene.make_mapper(mapper_name)
    window = scene.Window(grid, mapper, prop, size=SIZE, array="RTData")
    if sphere:
        b = grid.GetBounds()
        source = vtkSphereSource()
        source.SetCenter(*[(b[2 * i] + b[2 * i + 1]) / 2 for i in range(3)])
        source.SetRadius(0.15 * scene.diagonal(b))
        polys = vtkPolyDataMapper()
        polys.SetInputConnection(source.GetOutputPort())
        actor = vtkActor()
        actor.SetMapper(polys)
        window.renderer.AddActor(actor)
    return window, mapper, scene.standard_camera(grid.GetBounds())


def pixels(window):
    return vtk_to_numpy(window.image().GetPointData().GetScalars()).copy()


def psnr(a, b):
    import numpy
    mse = numpy.mean((a.astype(float) - b.astype(float)) ** 2) / 255.0 ** 2
    return float("inf") if mse == 0 else 10 * numpy.log10(1.0 / mse)


class TestInteractiveFrames(T.TestCase):
    def still_and_budget(self, sphere):
        window, mapper, camera = wavelet_scene(sphere=sphere)
        window.window.SetDesiredUpdateRate(STILL_RATE)
        window.render(camera)
        still = pixels(window)
        T.check(mapper.GetLastBackend() == mapper.CPU and mapper.GetLastImageSampleDistance() == 1.0,
                "still frame: CPU backend, one ray per pixel (distance %.2f)" % mapper.GetLastImageSampleDistance())
        window.window.SetDesiredUpdateRate(1000.0)
        distances = []
        for k in range(4):
            camera.Azimuth(0.0)  # the same view: only the budget changes
            window.render(camera)
            distances.append(mapper.GetLastImageSampleDistance())
        moving = pixels(window)
        T.figure("sphere %d: distances under a 1 ms budget" % sphere, distances[-1])
        T.check(distances[-1] > 1.0 and distances[-1] <= mapper.GetMaximumImageSampleDistance(),
                "a budget no frame meets: the distance grows (%s), up to the maximum" % distances)
        T.check(not (moving == still).all(), "the coarse frame is not the still frame")
        value = psnr(still, moving)
        T.figure("sphere %d: coarse frame against the still frame (dB)" % sphere, value)
        T.check(value >= 20.0, "the coarse frame is the same picture (%.1f dB >= 20)" % value)
        window.window.SetDesiredUpdateRate(STILL_RATE)
        window.render(camera)
        T.check(mapper.GetLastImageSampleDistance() == 1.0 and (pixels(window) == still).all(),
                "back at the still rate: the exact still image, bit for bit")
        window.close()
        return still

    def test_still_frame_unchanged(self):
        images = []
        for auto in (1, 0):
            window, mapper, camera = wavelet_scene()
            mapper.SetAutoAdjustSampleDistances(auto)
            window.window.SetDesiredUpdateRate(STILL_RATE)
            window.render(camera)
            window.render(camera)  # the second frame adjusts from the first one's time
            images.append(pixels(window))
            window.close()
        T.check((images[0] == images[1]).all(), "still frame: the same with AutoAdjustSampleDistances on and off")

    def test_fixed_distance(self):
        window, mapper, camera = wavelet_scene()
        window.render(camera)
        still = pixels(window)
        mapper.AutoAdjustSampleDistancesOff()
        mapper.SetImageSampleDistance(3.0)
        window.render(camera)
        coarse = pixels(window)
        T.check(mapper.GetLastImageSampleDistance() == 3.0, "ImageSampleDistance 3 is used")
        T.check(not (coarse == still).all(), "fewer rays give another image")
        value = psnr(still, coarse)
        T.figure("distance 3 against the still frame (dB)", value)
        T.check(value >= 30.0, "distance 3, bilinear: %.1f dB >= 30 against the still frame" % value)
        window.close()

    def test_budget(self):
        self.still_and_budget(sphere=False)

    def test_budget_with_opaque_geometry(self):
        self.still_and_budget(sphere=True)

    def test_opengl_backend_draws_every_pixel(self):
        window, mapper, camera = wavelet_scene("uvr-gl")
        mapper.AutoAdjustSampleDistancesOff()
        mapper.SetImageSampleDistance(4.0)
        window.window.SetDesiredUpdateRate(1000.0)
        window.render(camera)
        T.check(mapper.GetLastBackend() == mapper.OPENGL and mapper.GetLastImageSampleDistance() == 1.0,
                "OpenGL backend: every pixel (distance %.2f)" % mapper.GetLastImageSampleDistance())
        window.close()


if __name__ == "__main__":
    T.main()
