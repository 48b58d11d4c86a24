"""uvr-interaction-bench: a moving camera, then a still frame, for UVR's mapper beside VTK's.

Per dataset and mapper, in one process and one off-screen 512 x 512 window: a still frame first (the
set-up: adjacency, split, caches), then a scripted orbit of --frames frames (10 degrees of azimuth
each) with the render window's DesiredUpdateRate at --rate (VTK's interactive budget, as a
vtkRenderWindowInteractor sets it while the mouse drags), then still frames (DesiredUpdateRate
0.0001, as the interactor sets on release) at every sixth camera of the orbit, and three still
frames after new values of the array (time steps: the same cells), each beside a plain still frame. Prints the median interactive frame
time, the still frame time, the time step's frame, and the interactive frames' PSNR against the
still frame of the same camera and mapper (over the pixels the still frame covers). Each mapper runs
with its own interactive settings: UVR's mapper and VTK's ray caster with AutoAdjustSampleDistances
on (their default), VTK's projected tetrahedra as they are (they have none).
"""
import argparse
import statistics
import sys

from uvr.tools import default_data_dir

STILL_RATE = 0.0001  # vtkRenderWindowInteractor's StillUpdateRate


def parse(argv):
    parser = argparse.ArgumentParser(prog="uvr-interaction-bench", description=__doc__.split("\n\n")[0])
    parser.add_argument("--datasets", nargs="+", default=["wavelet60", "combustor", "bluntfin"],
                        help="as uvr-bench: spx, bluntfin, combustor, tornadoN, waveletN, or file paths")
    parser.add_argument("--mappers", nargs="+", default=["uvr", "pt", "raycast"],
                        help="uvr (UVR's mapper, automatic backend), pt, raycast")
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--frames", type=int, default=36)
    parser.add_argument("--rate", type=float, default=10.0,
                        help="DesiredUpdateRate while the camera moves (frames a second)")
    parser.add_argument("--data", default=default_data_dir(),
                        help="folder of UVR's datasets (default: $UVR_DATA, which the launchers set)")
    return parser.parse_args(argv)


def covered_psnr(still, image, background):
    """PSNR of image against still over the pixels where still is not the background."""
    from uvr import vtkVolumeImageComparison
    from vtkmodules.vtkCommonCore import vtkFloatArray
    rgb = still.GetPointData().GetScalars()
    mask = vtkFloatArray()
    mask.SetNumberOfTuples(rgb.GetNumberOfTuples())
    bg = [round(255 * c) for c in background]
    for p in range(rgb.GetNumberOfTuples()):
        mask.SetValue(p, 0.0 if [rgb.GetComponent(p, k) for k in range(3)] == bg else 1.0)
    return vtkVolumeImageComparison.ComputePSNR(still, image, mask)


def run(label, grid, name, association, mapper_name, args):
    from uvr import scene
    prop = scene.standard_property(grid, name=name)
    mapper = scene.make_mapper(mapper_name)
    window = scene.Window(grid, mapper, prop, size=(args.size, args.size), array=name, association=association)
    bounds = grid.GetBounds()
    cameras = [scene.standard_camera(bounds, azimuth=30.0 + 10.0 * k) for k in range(args.frames)]
    window.window.SetDesiredUpdateRate(STILL_RATE)
    first = window.render(cameras[0])
    window.window.SetDesiredUpdateRate(args.rate)
    times, images = [], {}
    for k, camera in enumerate(cameras):
        times.append(window.render(camera))
        if k % 6 == 0:
            images[k] = window.image()
    window.window.SetDesiredUpdateRate(STILL_RATE)
    still_times, psnrs = [], []
    for k, image in images.items():
        still_times.append(window.render(cameras[k]))
        psnrs.append(covered_psnr(window.image(), image, (1.0, 1.0, 1.0)))
    # Time steps: new values of the array on the same cells (as a reader's next step gives), three
    # of them, each against a still frame of the same camera just before it.
    attributes = grid.GetPointData() if association == "point" else grid.GetCellData()
    old = attributes.GetArray(name)
    ratios, step_times = [], []
    for k in range(3):
        plain = window.render(cameras[0])
        step = old.NewInstance()
        step.DeepCopy(old)
        for i in range(step.GetNumberOfTuples()):
            step.SetTuple1(i, (0.9 - 0.05 * k) * old.GetTuple1(i))
        attributes.AddArray(step)
        step_times.append(window.render(cameras[0]))
        ratios.append(step_times[-1] / plain)
    attributes.AddArray(old)
    step_time = statistics.median(step_times)
    step_ratio = statistics.median(ratios)
    distance = mapper.GetImageSampleDistance() if hasattr(mapper, "GetImageSampleDistance") else float("nan")
    window.close()
    finite = [p for p in psnrs if p != float("inf")]
    print("%-12s %9d %-8s %8.3f %10.3f %10.3f %9.3f %6.2f %9.1f %9.1f %8.2f" % (
        label, grid.GetNumberOfCells(), mapper_name, first, statistics.median(times), statistics.median(still_times),
        step_time, step_ratio, min(finite) if finite else float("inf"),
        statistics.median(finite) if finite else float("inf"), distance))
    sys.stdout.flush()


def main(argv=None):
    args = parse(sys.argv[1:] if argv is None else argv)
    from uvr.tools.bench import load_dataset
    from vtkmodules.vtkCommonCore import vtkObject
    vtkObject.GlobalWarningDisplayOff()
    print("window %dx%d; %d orbit frames at DesiredUpdateRate %g (%.0f ms a frame allotted), still frames at %g"
          % (args.size, args.size, args.frames, args.rate, 1000.0 / args.rate, STILL_RATE))
    print("%-12s %9s %-8s %8s %10s %10s %9s %6s %9s %9s %8s" % (
        "dataset", "cells", "mapper", "first s", "moving s", "still s", "step s", "step x", "min dB", "median dB",
        "distance"))
    print("-" * 109)
    for key in args.datasets:
        label, grid, name, association = load_dataset(key, args.data)
        for mapper_name in args.mappers:
            run(label, grid, name, association, mapper_name, args)
    print("moving s: median frame while the camera moves; still s: median still frame; step s: the still frame "
          "after new values of the array on the same cells (a time step; median of 3); step x: its time over the "
          "still frame just before it (median of 3); dB: the moving frames against the still "
          "frame of the same camera (min, median), over the pixels it covers; distance: the image sample distance "
          "the last frame used (AutoAdjustSampleDistances)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
