"""A moving camera in ParaView (pvpython): "MPVO Volume" keeps drawing the volume, with fewer
rays, and the still render after it is the exact image.

ParaView renders interactively (vtkSMRenderViewProxy::InteractiveRender, what a mouse drag in
the GUI calls) at the view's interactive update rate, and there swaps a volume above the view's
LOD threshold for its LOD (an outline). "MPVO Volume" keeps UVR's mapper instead, whose
AutoAdjustSampleDistances casts fewer rays for the time allotted. Checked on a tetrahedralized
wavelet with the LOD threshold at 0 (so every interactive render asks for the LOD):
1. interactive renders draw the volume (not an outline): within 25 dB of the still render of the
   same camera, over the pixels the still render covers;
2. the still render that follows is the same image, bit for bit, as a still render of that
   camera before any interaction (one ray per pixel: distance 1);
3. the interactive and still render times, read from the view's mapper, as figures.
"""
import uvrparaview as P
import uvrtesting as T

SIZE = (256, 256)


class TestParaViewInteraction(T.TestCase):
    def test_moving_camera(self):
        from paraview import simple as pv
        import uvr  # noqa: F401  (wraps the mapper's class for Python)
        P.load_plugin()
        wavelet = pv.Wavelet(WholeExtent=[-16, 16, -16, 16, -16, 16])
        tets = pv.Tetrahedralize(Input=wavelet)
        view = P.make_view(SIZE)
        view.LODThreshold = 0.0
        display = P.show(tets, view, "RTData")
        P.set_standard_camera(view, P.bounds(tets))
        pv.Render(view)
        representation = display.SMProxy.GetClientSideObject().GetActiveRepresentation()
        mapper = representation.GetActiveVolumeMapper()
        T.check(mapper.GetClassName() == "vtkMPVOProjectedTetrahedraMapper", "the view draws UVR's mapper")
        still_before = P.grab(view)
        T.check(mapper.GetLastImageSampleDistance() == 1.0, "still render: one ray per pixel")
        worst, times, distance, renderer_times = P.interact(view, mapper)
        T.figure("interactive render: mapper time, median (s)", sorted(times)[len(times) // 2])
        T.figure("interactive render: renderer time, median (s)", sorted(renderer_times)[len(renderer_times) // 2])
        T.figure("interactive render: largest image sample distance", distance)
        T.figure("interactive render against the still render, worst (dB)", worst)
        T.check(worst >= 25.0, "interactive renders draw the volume: %.1f dB >= 25 against the still "
                "render of the same camera (an outline would not)" % worst)

        pv.Render(view)
        T.figure("still render: mapper time (s)", mapper.GetTimeToDraw())
        T.check(mapper.GetLastImageSampleDistance() == 1.0 and (P.grab(view) == still_before).all(),
                "the still render after interaction is the exact still image, bit for bit")


if __name__ == "__main__":
    T.main()
