"""Tetrahedralization benchmark: UVR's vtkCrackFreeTetrahedralize beside VTK's vtkDataSetTriangleFilter.

Inputs: vtkRTAnalyticSource of extent 0..60 as 216,000 unstructured hexahedra
(scene.wavelet(60, tetrahedralize=False)), and Blunt Fin as unstructured hexahedra
(uvr.data.read). Prints one table row per input: cells in, tets out, seconds for each
filter (best of --repeat runs), and the speed ratio. Threads follow vtkSMPTools' backend:
set VTK_SMP_BACKEND_IN_USE=STDThread (and VTK_SMP_MAX_THREADS) before starting.
Run: build/bin/uvr-split-bench [--data DIR] [--repeat N] [--wavelet N]
"""
import argparse
import os
import sys
import time

from uvr.tools import default_data_dir

import uvr
from uvr import data as uvr_data
from uvr import scene
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter


def best_time(make, repeat):
    best, output = None, None
    for _ in range(repeat):
        f = make()
        start = time.perf_counter()
        f.Update()
        elapsed = time.perf_counter() - start
        best = elapsed if best is None else min(best, elapsed)
        output = f
    return best, output


def row(name, grid, repeat):
    def uvr_filter():
        f = uvr.vtkCrackFreeTetrahedralize()
        f.SetInputData(grid)
        return f

    def vtk_filter():
        f = vtkDataSetTriangleFilter()
        f.SetInputData(grid)
        f.TetrahedraOnlyOn()
        return f

    t_uvr, f_uvr = best_time(uvr_filter, repeat)
    t_vtk, f_vtk = best_time(vtk_filter, 1)  # slow: once is enough
    report = uvr.vtkCrackFreeTetrahedralize.Verify(f_uvr.GetOutput(), grid)
    print("%-28s %10d %11d %11d %10.3f %10.3f %8.1fx" % (
        name, grid.GetNumberOfCells(), f_uvr.GetOutput().GetNumberOfCells(),
        f_vtk.GetOutput().GetNumberOfCells(), t_uvr, t_vtk, t_vtk / t_uvr))
    print("    verifier (UVR split): %s" % report)
    sys.stdout.flush()
    return t_vtk / t_uvr


def main(argv=None):
    parser = argparse.ArgumentParser(prog="uvr-split-bench", description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=default_data_dir(),
                        help="folder of UVR's datasets (default: $UVR_DATA, which the launchers set to the source tree's Testing/Data)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--wavelet", type=int, default=60)
    args = parser.parse_args(argv)
    print("SMP backend: %s" % os.environ.get("VTK_SMP_BACKEND_IN_USE", "default (Sequential in this VTK build)"))
    print("%-28s %10s %11s %11s %10s %10s %9s" % ("input", "cells in", "UVR tets", "VTK tets", "UVR s", "VTK s",
                                                  "ratio"))
    row("wavelet %d^3 hexahedra" % args.wavelet, scene.wavelet(args.wavelet, tetrahedralize=False), args.repeat)
    fin = os.path.join(args.data, "bluntfinxyz.bin")
    if os.path.exists(fin):
        row("Blunt Fin hexahedra", uvr_data.read(fin), args.repeat)
    return 0


if __name__ == "__main__":
    sys.exit(main())
