"""Opaque geometry inside the volume: vtkMPVOProjectedTetrahedraMapper stops every ray at it.

Scene: a 20^3 wavelet (tets), two-point opacity, the standard camera, 128x128, white background,
and an opaque sphere (vtkSphereSource, 256 x 256 facets, radius 5 = 0.25 of the volume's side,
off the centre) with a flat colour (ambient 1, diffuse 0). Reference: vtkMarchedVolumeReference
with OpaqueDistance = the distance from each ray's near-plane start to the analytic sphere (ray-
sphere intersection through the reference's own unprojection), over a white background; its
premultiplied volume colour is RGB - (1 - Alpha) * white, composited over the sphere's colour where
the ray hits the sphere and over white elsewhere. PSNR over the pixels the volume covers:
- the CPU backend (per-pixel far limits of the cell-walk ray caster from the depth buffer) and the
  OpenGL backend (each fragment's segment cut at the opaque depth), with either ProjectionMethod,
  must reach 40 dB;
- VTK's vtkProjectedTetrahedraMapper (depth test per tet) is stated for the record, and both
  backends must beat it by 5 dB;
- the same in a window with 8 samples a pixel (pyvista's windows are multisampled): its depth is
  resolved into a single-sample buffer and read;
- the test can fail: the sphere must cover many pixels and take opacity off the reference's rays;
  the whole volume composited over the sphere (what a mapper that ignores the depth buffer
  draws, made from the reference without the sphere) must stay below the bar; each backend must
  be 15 dB closer to the reference with the sphere than to the one without it.
"""
import math
import os

import uvrtesting as T
import uvr
from uvr import scene
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkFloatArray, vtkObject
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper

vtkObject.GlobalWarningDisplayOff()
BAR = 40.0
SIZE = (128, 128)
CENTER = (0.5, -0.5, 0.25)
RADIUS = 5.0
COLOR = (0.9, 0.8, 0.1)
OUT = os.environ.get("UVR_TEST_OUTPUT")


def sphere_actor():
    source = vtkSphereSource()
    source.SetCenter(*CENTER)
    source.SetRadius(RADIUS)
    source.SetThetaResolution(256)
    source.SetPhiResolution(256)
    mapper = vtkPolyDataMapper()
    mapper.SetInputConnection(source.GetOutputPort())
    actor = vtkActor()
    actor.SetMapper(mapper)
    p = actor.GetProperty()
    p.SetColor(*COLOR)
    p.SetAmbient(1.0)
    p.SetDiffuse(0.0)
    p.SetSpecular(0.0)
    return actor


def opaque_distances(camera, size):
    """Per pixel: distance from the ray's near-plane start to the sphere (VTK_DOUBLE_MAX: missed),
    with the reference's unprojection (the composite projection matrix, NDC z = -1 and 1)."""
    width, height = size
    from vtkmodules.vtkCommonMath import vtkMatrix4x4
    m = vtkMatrix4x4()
    m.DeepCopy(camera.GetCompositeProjectionTransformMatrix(width / height, -1.0, 1.0))
    m.Invert()

    def unproject(x, y, z):
        h = m.MultiplyPoint((x, y, z, 1.0))
        return [h[k] / h[3] for k in range(3)]

    values = vtkDoubleArray()
    values.SetNumberOfTuples(width * height)
    hits = []
    for j in range(height):
        for i in range(width):
            x = 2.0 * (i + 0.5) / width - 1.0
            y = 2.0 * (j + 0.5) / height - 1.0
            near = unproject(x, y, -1.0)
            far = unproject(x, y, 1.0)
            d = [far[k] - near[k] for k in range(3)]
            n = math.sqrt(sum(c * c for c in d))
            d = [c / n for c in d]
            oc = [near[k] - CENTER[k] for k in range(3)]
            b = sum(oc[k] * d[k] for k in range(3))
            c = sum(v * v for v in oc) - RADIUS * RADIUS
            disc = b * b - c
            t = 1.7976931348623157e308
            if disc >= 0.0 and -b - math.sqrt(disc) >= 0.0:
                t = -b - math.sqrt(disc)
            values.SetValue(j * width + i, t)
            hits.append(t < 1e300)
    image = vtkImageData()
    image.SetDimensions(width, height, 1)
    image.GetPointData().SetScalars(values)
    return image, hits


def composite_reference(reference, hits):
    """The reference's volume over the sphere's colour where hit, over white elsewhere."""
    rgb = reference.GetPointData().GetArray("RGB")
    alpha = reference.GetPointData().GetArray("Alpha")
    out = vtkFloatArray()
    out.SetName("RGB")
    out.SetNumberOfComponents(3)
    out.SetNumberOfTuples(rgb.GetNumberOfTuples())
    for p in range(rgb.GetNumberOfTuples()):
        a = alpha.GetValue(p)
        for c in range(3):
            volume = rgb.GetComponent(p, c) - (1.0 - a) * 1.0
            surface = COLOR[c] if hits[p] else 1.0
            out.SetComponent(p, c, volume + (1.0 - a) * surface)
    image = vtkImageData()
    image.SetDimensions(reference.GetDimensions())
    image.GetPointData().SetScalars(out)
    image.GetPointData().AddArray(reference.GetPointData().GetArray("Coverage"))
    image.GetPointData().AddArray(alpha)
    return image


def over_sphere(reference, hits):
    """The whole (unstopped) volume of a reference without the sphere, over the sphere's colour."""
    return composite_reference(reference, hits)


def render(grid, mapper, prop, camera, with_sphere=True, multisamples=0):
    window = scene.Window(grid, mapper, prop, size=SIZE)
    window.window.SetMultiSamples(multisamples)
    if with_sphere:
        window.renderer.AddActor(sphere_actor())
    window.render(camera)
    image = window.image()
    framebuffer = window.window.GetRenderFramebuffer()
    SAMPLES[0] = framebuffer.GetMultiSamples() if framebuffer else 0
    window.close()
    return image


SAMPLES = [0]  # the samples a pixel of the last render's framebuffer


class TestOpaqueGeometry(T.TestCase):
    @classmethod
    def setUpClass(cls):
        # The scene and both references, shared by every case.
        cls.grid = grid = scene.wavelet(20)
        cls.prop = prop = scene.standard_property(grid, "two-point")
        cls.camera = camera = scene.standard_camera(grid.GetBounds())
        distances, cls.hits = opaque_distances(camera, SIZE)
        marcher = uvr.vtkMarchedVolumeReference()
        marcher.SetInputData(grid)
        marcher.SetVolumeProperty(prop)
        marcher.SetCamera(camera)
        marcher.SetSize(*SIZE)
        marcher.SetOpaqueDistance(distances)
        cls.rendered = marcher.Render()
        cls.reference = composite_reference(marcher.GetOutput(), cls.hits)
        cls.plain_reference = scene.reference(grid, prop, camera, size=SIZE)
        if OUT:
            scene.write_png(cls.reference, os.path.join(OUT, "OpaqueGeometry reference.png"))
        cls.results = {}

    def test_the_scene_can_fail(self):
        reference, plain_reference, hits = self.reference, self.plain_reference, self.hits
        T.check(self.rendered, "the marched reference with OpaqueDistance renders")
        sphere_pixels = sum(hits)
        covered = uvr.vtkVolumeImageComparison.CountMaskedPixels(reference, scene.coverage(reference))
        T.figure("pixels the sphere covers", sphere_pixels)
        T.figure("pixels the volume covers", covered)
        T.check(sphere_pixels > 800 and covered > 5000, "the sphere covers %d pixels, the volume %d"
                % (sphere_pixels, covered))
        # Where the sphere is hit, the reference stops the rays: less opacity than without it.
        alpha = reference.GetPointData().GetArray("Alpha")
        plain_alpha = plain_reference.GetPointData().GetArray("Alpha")
        cut = sum(plain_alpha.GetValue(p) - alpha.GetValue(p) for p in range(len(hits)) if hits[p]) / sphere_pixels
        T.figure("mean opacity the sphere takes off the rays it stops", cut)
        T.check(cut > 0.05, "the opaque distance shortens the reference's rays (mean opacity %.3f less)" % cut)

        ignored = scene.psnr(reference, over_sphere(plain_reference, hits))
        T.figure("whole volume over the sphere (depth ignored): PSNR (dB)", ignored)
        T.check(ignored < BAR, "ignoring the opaque depth fails the bar (%.1f dB < %.0f)" % (ignored, BAR))

    def rendered_by(self, label):
        """(PSNR, mapper, image) of the scene with the sphere drawn by one mapper, rendered once a run (each
        backend is compared with VTK PT)."""
        if label in self.results:
            return self.results[label]
        mapper = scene.make_vtk_mapper("pt") if label == "VTK PT" else uvr.vtkMPVOProjectedTetrahedraMapper()
        if label.startswith("CPU backend"):
            mapper.SetBackendToCPU()
        elif label.startswith("OpenGL backend"):
            mapper.SetBackendToOpenGL()
            if label.endswith("Shirley-Tuchman"):
                mapper.SetProjectionMethodToShirleyTuchman()
        image = render(self.grid, mapper, self.prop, self.camera,
                       multisamples=8 if label.endswith("multisampled") else 0)
        if OUT:
            scene.write_png(image, os.path.join(OUT, "OpaqueGeometry %s.png" % label))
        value = scene.psnr(self.reference, image)
        self.results[label] = (value, mapper, image)
        T.figure("wavelet 20^3 two-point with an opaque sphere, %s: PSNR (dB)" % label, value)
        return self.results[label]

    def check_backend(self, label):
        vtk_pt = self.rendered_by("VTK PT")[0]
        value, mapper, image = self.rendered_by(label)
        T.check(mapper.GetLastFrameUsedOpaqueDepth(), "%s: found the opaque geometry in the depth buffer" % label)
        T.check(value >= BAR, "%s: %.1f dB >= %.0f against the reference stopped at the sphere" % (label, value, BAR))
        T.vtk_defect(value > vtk_pt + 5.0, "%s beats VTK PT (depth test per tet) by 5 dB (%.1f, %.1f dB)"
                     % (label, value, vtk_pt), "VTK PT cuts tets at opaque surfaces per tet, not per ray")
        without = scene.psnr(self.plain_reference, image)
        T.figure("%s against the reference without the sphere: PSNR (dB)" % label, without)
        T.check(value - without > 15.0, "%s: the sphere matters (%.1f dB with it, %.1f dB without)"
                % (label, value, without))

    def test_cpu_backend(self):
        self.check_backend("CPU backend")

    def test_opengl_backend(self):
        self.check_backend("OpenGL backend")

    def test_opengl_backend_shirley_tuchman(self):
        self.check_backend("OpenGL backend, Shirley-Tuchman")

    def test_multisampled_window(self):
        # A multisampled window (pyvista's default): its depth is resolved by a blit and read.
        for label in ("CPU backend, multisampled", "OpenGL backend, multisampled"):
            self.results.pop(label, None)
            self.check_backend(label)
            T.check(SAMPLES[0] > 1, "%s: the window's framebuffer has %d samples a pixel" % (label, SAMPLES[0]))

    def test_without_opaque_geometry(self):
        # Without opaque geometry nothing is read as opaque.
        mapper = uvr.vtkMPVOProjectedTetrahedraMapper()
        render(self.grid, mapper, self.prop, self.camera, with_sphere=False)
        T.check(not mapper.GetLastFrameUsedOpaqueDepth(), "no opaque props: no opaque depth used")


if __name__ == "__main__":
    T.main()
