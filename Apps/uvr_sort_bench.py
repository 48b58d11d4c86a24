"""Visibility sort benchmark: UVR's MPVO sort (vtkMPVOVisibilitySort) against VTK's
vtkCellCenterDepthSort on tetrahedralised wavelets, in one run.

    PYTHONPATH=build/python /usr/bin/python3 Apps/uvr_sort_bench.py [--sizes 26,56,96]

Per size N (scene.wavelet(N): 5 N^3 tets) it prints: the first-frame cost of each sort
(MPVO: the face adjacency build; VTK: its cell centres), then the per-frame time as the
median over 5 views (3 perspective, 2 parallel), InitTraversal plus draining GetNextCells
in batches of 1000 (as vtkProjectedTetrahedraMapper asks), for both; MPVO's own sort time
(GetLastSortTime, no Python in it); the face violations of each order in the first view;
and the adjacency's memory per tet. vtkSMPTools runs with the backend given (default
STDThread, all cores).
"""
import argparse
import statistics
import sys
import time

import uvr
from uvr import scene
from vtkmodules.vtkCommonCore import vtkIdTypeArray, vtkSMPTools
from vtkmodules.vtkRenderingCore import vtkCellCenterDepthSort

VIEWS = ((30.0, 20.0, False), (120.0, -40.0, False), (-60.0, 70.0, False),
         (200.0, 35.0, True), (-75.0, -15.0, True))
MODES = {"MPVO": 0, "MPVONC": 1, "MPVONC_DEFER_BOUNDARY": 2}


def drain(sort, keep=None):
    """InitTraversal has been called: fetch every batch; append the ids to keep if given."""
    batch = sort.GetNextCells()
    while batch is not None:
        if keep is not None:
            keep.InsertTuples(keep.GetNumberOfTuples(), batch.GetNumberOfTuples(), 0, batch)
        batch = sort.GetNextCells()


def frame(sort, camera, keep=None):
    sort.SetCamera(camera)
    start = time.perf_counter()
    sort.InitTraversal()
    drain(sort, keep)
    return time.perf_counter() - start


def bench(n, mode):
    start = time.perf_counter()
    grid = scene.wavelet(n)
    make = time.perf_counter() - start
    tets = grid.GetNumberOfCells()
    cameras = [scene.standard_camera(grid.GetBounds(), az, el, parallel=par) for az, el, par in VIEWS]

    mpvo = uvr.vtkMPVOVisibilitySort()
    mpvo.SetSortMode(MODES[mode])
    mpvo.SetInput(grid)
    mpvo.SetMaxCellsReturned(1000)
    frame(mpvo, cameras[0])  # builds the adjacency
    build = mpvo.GetAdjacencyBuildTime()
    memory = mpvo.GetAdjacencyMemorySize() / float(tets)
    mpvo_times, mpvo_sort_times, breaks = [], [], 0
    for camera in cameras:
        mpvo_times.append(frame(mpvo, camera))
        mpvo_sort_times.append(mpvo.GetLastSortTime())
        breaks += mpvo.GetNumberOfCycleBreaks()

    ccds = vtkCellCenterDepthSort()
    ccds.SetInput(grid)
    ccds.SetMaxCellsReturned(1000)
    first_ccds = frame(ccds, cameras[0])
    ccds_times = [frame(ccds, camera) for camera in cameras]

    # Face violations of both orders in the first view (one more adjacency build, untimed).
    camera = cameras[0]
    eye = camera.GetPosition()
    orders = []
    for sort in (mpvo, ccds):
        order = vtkIdTypeArray()
        frame(sort, camera, order)
        orders.append(count_violations(grid, order, eye))
    return dict(n=n, tets=tets, make=make, build=build, first_ccds=first_ccds,
                mpvo=statistics.median(mpvo_times), mpvo_sort=statistics.median(mpvo_sort_times),
                ccds=statistics.median(ccds_times), breaks=breaks, memory=memory,
                viol_mpvo=orders[0], viol_ccds=orders[1])


def count_violations(grid, order, eye):
    """Interior faces out of order in a back-to-front order, for a perspective eye."""
    return uvr.vtkMPVOVisibilitySort.CountOrderViolationsOf(grid, order, eye, False)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default="26,56,96", help="wavelet sizes N, comma separated (5 N^3 tets)")
    parser.add_argument("--mode", default="MPVONC", choices=sorted(MODES), help="MPVO sort mode")
    parser.add_argument("--backend", default="STDThread", help="vtkSMPTools backend (Sequential, STDThread, ...)")
    parser.add_argument("--threads", type=int, default=0, help="vtkSMPTools threads (0: all cores)")
    args = parser.parse_args()
    if not vtkSMPTools.SetBackend(args.backend):
        print("vtkSMPTools backend %s is not available" % args.backend, file=sys.stderr)
        return 1
    if args.threads > 0:
        vtkSMPTools.Initialize(args.threads)
    print("vtkSMPTools: %s, %d threads; MPVO mode %s; median of %d views, batches of 1000"
          % (vtkSMPTools.GetBackend(), vtkSMPTools.GetEstimatedNumberOfThreads(), args.mode, len(VIEWS)))
    header = ("%5s %9s %9s %10s %10s %10s %10s %10s %8s %11s %11s %8s"
              % ("N", "tets", "grid s", "adj. ms", "MPVO ms", "(sort ms)", "VTK ms", "VTK 1st ms",
                 "B/tet", "MPVO viol.", "VTK viol.", "breaks"))
    print(header)
    sys.stdout.flush()
    for size in (int(s) for s in args.sizes.split(",") if s):
        r = bench(size, args.mode)
        print("%5d %9d %9.2f %10.1f %10.2f %10.2f %10.2f %10.1f %8.1f %11d %11d %8d"
              % (r["n"], r["tets"], r["make"], 1e3 * r["build"], 1e3 * r["mpvo"], 1e3 * r["mpvo_sort"],
                 1e3 * r["ccds"], 1e3 * r["first_ccds"], r["memory"], r["viol_mpvo"], r["viol_ccds"],
                 r["breaks"]))
        sys.stdout.flush()
    print("adj. ms: MPVO face adjacency build (once per mesh); MPVO ms / VTK ms: per frame, InitTraversal\n"
          "+ draining GetNextCells; (sort ms): MPVO's GetLastSortTime; VTK 1st ms: vtkCellCenterDepthSort's\n"
          "first frame (cell centres); B/tet: adjacency memory per tet; viol.: interior faces out of order in\n"
          "view 1; breaks: MPVO cycle breaks over all views.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
