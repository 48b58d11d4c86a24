"""Visibility sort benchmark: UVR's MPVO sort (vtkMPVOVisibilitySort) in each of its modes
against VTK's vtkCellCenterDepthSort on tetrahedralised wavelets, in one run.

    build/bin/uvr-sort-bench [--sizes 27 60 100]

Per size N (scene.wavelet(N): 5 N^3 tets; the defaults give 98k, 1.08M and 5M tets) it
prints the face adjacency's build time (once per mesh) and memory per tet, then one row per
sort: the per-frame time as the median over 5 views (3 perspective, 2 parallel; for the MPVO
sorts over --repeats passes over them, 3 by default, against the machine's noise),
InitTraversal plus draining GetNextCells in batches of 1000 (as vtkProjectedTetrahedraMapper
asks); the sort's own time (MPVO: GetLastSortTime, no Python in it); the first frame (VTK:
its cell centres); the interior faces out of order in view 1 (perspective); and the cycle
breaks over all views. IMAGE_SPACE_EXACT samples a --samples grid (default 512x512).
A second table gives the adjacency's build time for the same mesh cut at x = 0 into two blocks
whose shared points are duplicated (a seam glued without merging, which the build joins by
coordinates: FaceAdjacency builds twice, the second time on the joined ids), beside the merged
mesh's, and the seam faces it joined.
vtkSMPTools runs with the backend given (default STDThread, all cores).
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
MODES = {name: getattr(uvr.vtkMPVOVisibilitySort, name)  # the class's own values and names
         for name in ("MPVO", "MPVONC", "MPVONC_DEFER_BOUNDARY", "IMAGE_SPACE_EXACT")}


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


def bench(n, modes, samples, repeats):
    start = time.perf_counter()
    grid = scene.wavelet(n)
    make = time.perf_counter() - start
    tets = grid.GetNumberOfCells()
    cameras = [scene.standard_camera(grid.GetBounds(), az, el, parallel=par) for az, el, par in VIEWS]
    rows = []
    mesh = None
    for mode in modes:
        mpvo = uvr.vtkMPVOVisibilitySort()
        mpvo.SetSortMode(MODES[mode])
        mpvo.SetSampleResolution(*samples)
        mpvo.SetInput(grid)
        mpvo.SetMaxCellsReturned(1000)
        first = frame(mpvo, cameras[0])  # builds the adjacency
        if mesh is None:
            mesh = dict(build=mpvo.GetAdjacencyBuildTime(), memory=mpvo.GetAdjacencyMemorySize() / float(tets))
        times, sort_times, breaks = [], [], 0
        for rep in range(repeats):
            for camera in cameras:
                times.append(frame(mpvo, camera))
                sort_times.append(mpvo.GetLastSortTime())
                breaks += mpvo.GetNumberOfCycleBreaks() if rep == 0 else 0
        frame(mpvo, cameras[0])
        rows.append(dict(name=mode, frame=statistics.median(times), sort=statistics.median(sort_times),
                         first=first, violations=mpvo.CountOrderViolations(), breaks=breaks))
        del mpvo

    ccds = vtkCellCenterDepthSort()
    ccds.SetInput(grid)
    ccds.SetMaxCellsReturned(1000)
    first = frame(ccds, cameras[0])
    times = [frame(ccds, camera) for camera in cameras]  # one pass: it takes seconds a frame at 5M
    order = vtkIdTypeArray()
    frame(ccds, cameras[0], order)
    # One more adjacency build, untimed.
    violations = uvr.vtkMPVOVisibilitySort.CountOrderViolationsOf(grid, order, cameras[0].GetPosition(), False)
    rows.append(dict(name="vtkCellCenterDepthSort", frame=statistics.median(times), sort=float("nan"),
                     first=first, violations=violations, breaks=0))
    return dict(n=n, tets=tets, make=make, rows=rows, **mesh)


def seamed(grid):
    """The tets with the points shared by tets on both sides of x = 0 duplicated for the x > 0 side."""
    import numpy
    from vtkmodules.util import numpy_support as ns
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkUnstructuredGrid
    from vtkmodules.util.vtkConstants import VTK_TETRA
    points = ns.vtk_to_numpy(grid.GetPoints().GetData()).astype(numpy.float64)
    tets = ns.vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4).astype(numpy.int64)
    scalars = ns.vtk_to_numpy(grid.GetPointData().GetScalars())
    right = points[tets].mean(axis=1)[:, 0] > 0.0
    used_left = numpy.zeros(len(points), bool)
    used_left[tets[~right].ravel()] = True
    used_right = numpy.zeros(len(points), bool)
    used_right[tets[right].ravel()] = True
    shared = numpy.nonzero(used_left & used_right)[0]
    copy_of = numpy.arange(len(points))
    copy_of[shared] = len(points) + numpy.arange(len(shared))
    tets[right] = copy_of[tets[right]]
    all_points = numpy.vstack([points, points[shared]])
    out = vtkUnstructuredGrid()
    vtk_points = vtkPoints()
    vtk_points.SetData(ns.numpy_to_vtk(all_points, deep=True))
    out.SetPoints(vtk_points)
    cells = vtkCellArray()
    cells.SetData(ns.numpy_to_vtk(numpy.arange(0, 4 * len(tets) + 1, 4, dtype=numpy.int64), deep=True),
                  ns.numpy_to_vtk(tets.ravel(), deep=True))
    out.SetCells(VTK_TETRA, cells)
    values = ns.numpy_to_vtk(numpy.concatenate([scalars, scalars[shared]]), deep=True)
    values.SetName("RTData")
    out.GetPointData().SetScalars(values)
    return out, len(shared)


def seam_row(n):
    grid = scene.wavelet(n)
    cut, duplicated = seamed(grid)
    camera = scene.standard_camera(grid.GetBounds())
    row = dict(n=n, tets=grid.GetNumberOfCells(), duplicated=duplicated)
    for key, mesh in (("merged", grid), ("seam", cut)):
        sort = uvr.vtkMPVOVisibilitySort()
        sort.SetInput(mesh)
        frame(sort, camera)
        row[key] = sort.GetAdjacencyBuildTime()
        row[key + "_faces"] = sort.GetNumberOfDuplicateBoundaryFaces()
        row[key + "_violations"] = sort.CountOrderViolations()
    return row


def main(argv=None):
    parser = argparse.ArgumentParser(prog="uvr-sort-bench", description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", nargs="+", default=["27", "60", "100"],
                        help="wavelet sizes N (5 N^3 tets)")
    parser.add_argument("--modes", nargs="+", default=["MPVO", "MPVONC", "MPVONC_DEFER_BOUNDARY", "IMAGE_SPACE_EXACT"],
                        help="MPVO sort modes (%s)" % ", ".join(sorted(MODES)))
    parser.add_argument("--samples", default="512x512", help="IMAGE_SPACE_EXACT sample grid, WxH")
    parser.add_argument("--backend", default="STDThread", help="vtkSMPTools backend (Sequential, STDThread, ...)")
    parser.add_argument("--threads", type=int, default=0, help="vtkSMPTools threads (0: all cores)")
    parser.add_argument("--repeats", type=int, default=3,
                        help="passes over the views for the MPVO sorts (their median over all frames)")
    args = parser.parse_args(argv)
    # Lists as the other tools take them (--sizes 27 60), or comma separated as before.
    modes = [m for item in args.modes for m in item.split(",") if m]
    for mode in modes:
        if mode not in MODES:
            print("unknown mode %s" % mode, file=sys.stderr)
            return 1
    samples = tuple(int(v) for v in args.samples.lower().split("x"))
    if not vtkSMPTools.SetBackend(args.backend):
        print("vtkSMPTools backend %s is not available" % args.backend, file=sys.stderr)
        return 1
    if args.threads > 0:
        vtkSMPTools.Initialize(args.threads)
    print("vtkSMPTools: %s, %d threads; median of %d views (MPVO: of %d passes over them), batches of 1000; "
          "exact mode on %dx%d samples"
          % ((vtkSMPTools.GetBackend(), vtkSMPTools.GetEstimatedNumberOfThreads(), len(VIEWS), args.repeats)
             + samples))
    print("%5s %9s %8s %9s %7s  %-24s %9s %9s %9s %10s %7s"
          % ("N", "tets", "grid s", "adj. ms", "B/tet", "sort", "frame ms", "(sort ms)", "1st ms",
             "face viol.", "breaks"))
    sys.stdout.flush()
    for size in (int(s) for item in args.sizes for s in item.split(",") if s):
        r = bench(size, modes, samples, max(1, args.repeats))
        for i, row in enumerate(r["rows"]):
            lead = ("%5d %9d %8.2f %9.1f %7.1f" % (r["n"], r["tets"], r["make"], 1e3 * r["build"], r["memory"])
                    if i == 0 else " " * 42)
            print("%s  %-24s %9.2f %9.2f %9.1f %10d %7d"
                  % (lead, row["name"], 1e3 * row["frame"], 1e3 * row["sort"], 1e3 * row["first"],
                     row["violations"], row["breaks"]))
        sys.stdout.flush()
    print()
    print("%5s %9s %11s %14s %13s %12s %12s" % ("N", "tets", "dup. points", "adj. ms merged", "adj. ms seam",
                                                 "seam faces", "face viol."))
    for size in (int(s) for item in args.sizes for s in item.split(",") if s):
        r = seam_row(size)
        print("%5d %9d %11d %14.1f %13.1f %12d %12d" % (r["n"], r["tets"], r["duplicated"], 1e3 * r["merged"],
                                                       1e3 * r["seam"], r["seam_faces"], r["seam_violations"]))
        sys.stdout.flush()
    print("adj. ms: MPVO face adjacency build (once per mesh); B/tet: its memory per tet; frame ms: per frame,\n"
          "InitTraversal + draining GetNextCells; (sort ms): MPVO's GetLastSortTime; 1st ms: the first frame\n"
          "(MPVO: with the adjacency build; VTK: with its cell centres); face viol.: interior faces out of\n"
          "order in view 1; breaks: MPVO cycle breaks over all views.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
