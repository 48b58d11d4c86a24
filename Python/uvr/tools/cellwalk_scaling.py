"""Scaling of UVR's cell-walk ray caster: tets x window size, one table.

For wavelets of N^3 cells split into tets (N = 26, 56, 96: about 0.1M, 1M, 5M tets) and windows of
256, 512 and 1024 pixels, prints the median frame time over 3 views, the rays cast, the tets walked
(ray-cell crossings) and the time per crossing. Time per crossing staying flat means the cost grows
no faster than rays x cells crossed. Run: build/bin/uvr-cellwalk-scaling (or python3 -m uvr cellwalk-scaling)
"""
import argparse
import statistics
import sys
import time


def main(argv=None):
    parser = argparse.ArgumentParser(prog="uvr-cellwalk-scaling", description="cell-walk ray caster scaling")
    parser.add_argument("--sizes", nargs="+", type=int, default=[26, 56, 96])
    parser.add_argument("--windows", nargs="+", type=int, default=[256, 512, 1024])
    args = parser.parse_args(sys.argv[1:] if argv is None else argv)
    import uvr
    from uvr import scene
    print("%8s %8s %10s %10s %12s %14s %12s" % ("N", "tets", "window", "median s", "rays", "tets walked",
                                                 "ns/crossing"))
    for n in args.sizes:
        grid = scene.wavelet(n)
        prop = scene.standard_property(grid, "two-point")
        views = [scene.standard_camera(grid.GetBounds(), 30 + 120 * k, 20) for k in range(3)]
        caster = uvr.vtkCellWalkRayCaster()
        caster.SetInputData(grid)
        caster.SetVolumeProperty(prop)
        build = time.perf_counter()
        caster.SetSize(8, 8)
        caster.SetCamera(views[0])
        caster.Render()  # builds and caches the face adjacency
        build = time.perf_counter() - build
        print("%8d %8d adjacency build %.2f s" % (n, grid.GetNumberOfCells(), build))
        for window in args.windows:
            caster.SetSize(window, window)
            times, steps, rays = [], [], []
            for view in views:
                caster.SetCamera(view)
                caster.Render()
                times.append(caster.GetLastRenderTime())
                steps.append(caster.GetNumberOfSteps())
                rays.append(caster.GetNumberOfRays())
            t = statistics.median(times)
            s = statistics.median(steps)
            print("%8d %8d %10d %10.3f %12d %14d %12.1f" % (n, grid.GetNumberOfCells(), window, t,
                                                            statistics.median(rays), s, 1e9 * t / max(s, 1)))
            sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
