"""The UVR plugin in the paraview GUI: run as a test script of the real application,

    with-xvfb.sh paraview --dr --script=TestParaViewGUI.py --exit

with PV_PLUGIN_PATH naming the plugin's folder (the GUI loads it at start-up). It opens SPX.vtu,
checks that "MPVO Volume" is offered for it, selects it (as the Representation combo box does),
renders in the GUI's own render view, checks that the Properties panel's groups show the opacity map
and unit distance (which change the picture), the blend mode, backend and mapper under "MPVO Volume",
and compares a 256 x 256 screenshot of that view with
"Volume" / "Bunyk ray cast" in the same view (PSNR over covered pixels >= 35 dB). A drag (interactive
renders driven from the script) keeps the volume on screen and the still render after it exact. Prints
"UVR GUI TEST PASSED" at the end: ctest looks for it, because the GUI's exit status does not
say whether a --script failed. PYTHONPATH must hold Testing/Python (__file__ is not set here).
"""
import os
import sys
import unittest

import uvrparaview as P  # noqa: E402
import uvrtesting as T  # noqa: E402
from paraview import simple as pv  # noqa: E402
from vtkmodules.vtkCommonCore import vtkSMPTools  # noqa: E402

OUT = os.environ.get("UVR_TEST_OUTPUT", "/tmp")


class TestParaViewGUI(T.TestCase):
    @classmethod
    def setUpClass(cls):
        P.load_plugin()

    def test_plugin_loaded(self):
        T.check(hasattr(pv, "CrackFreeTetrahedralize"), "the GUI loaded the plugin (Crack-Free Tetrahedralize exists)")

    def test_mpvo_volume_in_the_gui_view(self):
        # One scenario in the GUI's one view: MPVO Volume, then Bunyk beside it, then MPVO Volume left on screen.
        view = pv.GetActiveViewOrCreate("RenderView")  # the GUI's own view
        view.OrientationAxesVisibility = 0
        if hasattr(view, "UseColorPaletteForBackground"):
            view.UseColorPaletteForBackground = 0
        view.Background = [1.0, 1.0, 1.0]
        spx = pv.XMLUnstructuredGridReader(FileName=[T.data("SPX.vtu")])
        spx.PointArrayStatus = ["density"]
        P.set_standard_camera(view, P.bounds(spx))

        display = P.show(spx, view, "density", "MPVO Volume")
        T.check("MPVO Volume" in display.Representation.Available, "'MPVO Volume' is offered for SPX in the GUI")
        T.check(display.Representation == "MPVO Volume", "the representation is 'MPVO Volume'")
        mpvo_png = os.path.join(OUT, "ParaViewGUIMPVOVolumeSPX.png")
        pv.Render(view)
        pv.SaveScreenshot(mpvo_png, view, ImageResolution=[256, 256], TransparentBackground=0)
        mpvo = P.read_png(mpvo_png)
        # All cores by default in the GUI too, the GUI's own SMP backend left as it was.
        mapper = display.SMProxy.GetClientSideObject().GetActiveRepresentation().GetActiveVolumeMapper()
        cores = os.cpu_count() or 1
        T.check(mapper.GetLastNumberOfThreads() == cores or "VTK_SMP_BACKEND_IN_USE" in os.environ,
                "GUI: the mapper ran on %d threads (cores: %d)" % (mapper.GetLastNumberOfThreads(), cores))
        T.check(vtkSMPTools.GetBackend() == os.environ.get("VTK_SMP_BACKEND_IN_USE", "Sequential"),
                "GUI: the GUI's vtkSMPTools backend is still %s" % vtkSMPTools.GetBackend())
        # The Properties panel's groups for MPVO Volume, as the GUI's pqProxyWidget reads them.
        P.check_mpvo_panel(display, view, lambda ok, message: T.check(ok, "GUI: " + message))
        pv.Hide(spx, view)

        P.show(spx, view, "density", "Volume", mapper="Bunyk ray cast")
        bunyk_png = os.path.join(OUT, "ParaViewGUIBunykSPX.png")
        pv.Render(view)
        pv.SaveScreenshot(bunyk_png, view, ImageResolution=[256, 256], TransparentBackground=0)
        bunyk = P.read_png(bunyk_png)
        value, pixels = P.psnr(bunyk, mpvo)
        T.figure("GUI: MPVO Volume vs Bunyk ray cast on SPX, PSNR over %d covered pixels" % pixels, value, "dB")
        T.check(pixels > 5000, "the volume covers %d pixels of the GUI's view" % pixels)
        T.check(value >= 35.0, "GUI: MPVO Volume matches Bunyk ray cast (%.2f dB >= 35 dB)" % value)
        # Leave "MPVO Volume" on screen, as a user would.
        pv.Hide(spx, view)
        pv.Show(spx, view).SetRepresentationType("MPVO Volume")
        pv.Render(view)

    def test_moving_camera_in_the_gui_view(self):
        # A drag in the GUI: interactive renders of the GUI's view (LOD threshold 0, so each asks for
        # the LOD), then the still render on release. "MPVO Volume" keeps the volume, the still
        # render is exact; the interactive and still render times are read from the view.
        import uvr  # noqa: F401  (wraps the mapper's class for Python)
        view = pv.GetActiveViewOrCreate("RenderView")
        view.LODThreshold = 0.0
        wavelet = pv.Wavelet(WholeExtent=[-16, 16, -16, 16, -16, 16])
        tets = pv.Tetrahedralize(Input=wavelet)
        for source in pv.GetSources().values():
            pv.Hide(source, view)
        display = P.show(tets, view, "RTData", "MPVO Volume")
        P.set_standard_camera(view, P.bounds(tets))
        pv.Render(view)
        still_time = view.GetRenderer().GetLastRenderTimeInSeconds()
        mapper = display.SMProxy.GetClientSideObject().GetActiveRepresentation().GetActiveVolumeMapper()
        still = P.grab(view)
        worst, times, distance, renderer_times = P.interact(view, mapper)
        pv.Render(view)
        T.figure("GUI: still render, renderer time (s)", still_time)
        T.figure("GUI: interactive render, renderer time, median (s)", sorted(renderer_times)[len(renderer_times) // 2])
        T.figure("GUI: interactive render, largest image sample distance", distance)
        T.check(worst >= 25.0, "GUI: interactive renders draw the volume (%.1f dB >= 25 against the still render)"
                % worst)
        T.check(mapper.GetLastImageSampleDistance() == 1.0 and (P.grab(view) == still).all(),
                "GUI: the still render after the drag is the exact still image")
        pv.Hide(tets, view)


if __name__ == "__main__":
    # Not T.main(): its sys.exit would end the GUI. The GUI's exit status does not say whether the script
    # failed, so the result is an exception (failed) or the line ctest looks for (passed).
    result = unittest.main(argv=["TestParaViewGUI"], exit=False, verbosity=2).result
    if not result.wasSuccessful():
        raise RuntimeError("UVR GUI test: %d test(s) failed or in error, %d check(s) failed: %s"
                           % (len(result.failures) + len(result.errors), len(T.failures), "; ".join(T.failures)))
    print("UVR GUI TEST PASSED")
    sys.stdout.flush()
