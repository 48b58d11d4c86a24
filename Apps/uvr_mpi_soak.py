"""Soak benchmark of UVR's multi-rank ParaView path: consecutive pvbatch runs under MPI, counting
hangs and aborts (goal: 0 of 20), and the 4-rank picture against the 1-rank one.

    PV_PLUGIN_PATH=build/lib/paraview-5.11/plugins/UVR UVR_BINARY_DIR=build \\
    PYTHONPATH=Testing/Python Testing/with-xvfb.sh /usr/bin/python3 Apps/uvr_mpi_soak.py [--runs 20]

Each run is the documented command (uvrparaview.mpi_command: mpiexec -n RANKS pvbatch
--force-offscreen-rendering --disable-xdisplay-test) on Testing/Python/ParaViewMPVORender.py
(three datasets through "MPVO Volume"). A run still going after --timeout seconds is a hang and is
killed; a non-zero exit status is an abort. --without-fix drops --disable-xdisplay-test, to count
the hangs of ParaView's default start-up beside it. The driver must not be an MPI process itself:
run it with /usr/bin/python3, not pvpython.
"""
import argparse
import os
import sys
import tempfile
import time

import uvrparaview as P

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "Testing", "Python", "ParaViewMPVORender.py")

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--runs", type=int, default=20)
parser.add_argument("--ranks", type=int, default=2)
parser.add_argument("--timeout", type=int, default=300)
parser.add_argument("--without-fix", action="store_true")
parser.add_argument("--mpiexec", default="mpiexec")
parser.add_argument("--pvbatch", default="pvbatch")
args = parser.parse_args()
if args.without_fix:
    P.PVBATCH_FLAGS[:] = [f for f in P.PVBATCH_FLAGS if f != "--disable-xdisplay-test"]

env = dict(os.environ)
env.update(P.MPI_ENV)
if "PV_PLUGIN_PATH" not in env:
    env["PV_PLUGIN_PATH"] = os.path.dirname(P.plugin_path())
out = tempfile.mkdtemp(prefix="uvr-soak-")
counts = {"ok": 0, "abort": 0, "hang": 0}
seconds = []
for run in range(args.runs):
    start = time.perf_counter()
    status, code, output = P.run_mpi(P.mpi_command(args.ranks, SCRIPT, os.path.join(out, "run"),
                                                   mpiexec=args.mpiexec, pvbatch=args.pvbatch),
                                     env, args.timeout)
    seconds.append(time.perf_counter() - start)
    counts[status] += 1
    warned = "require remote rendering" in output
    print("run %2d/%d, %d ranks: %-5s (status %s) %6.1f s%s" % (
        run + 1, args.runs, args.ranks, status, code, seconds[-1], ", remote rendering refused" if warned else ""))
    sys.stdout.flush()

one, four = os.path.join(out, "one"), os.path.join(out, "four")
pictures = []
for ranks, prefix in ((1, one), (4, four)):
    status, code, output = P.run_mpi(P.mpi_command(ranks, SCRIPT, prefix, mpiexec=args.mpiexec,
                                                   pvbatch=args.pvbatch), env, args.timeout)
    pictures.append(status)
print()
print("%-28s %s" % ("flags", " ".join(P.PVBATCH_FLAGS)))
print("%-28s %d ok, %d aborts, %d hangs of %d (median %.1f s a run)" % (
    "%d-rank runs" % args.ranks, counts["ok"], counts["abort"], counts["hang"], args.runs,
    sorted(seconds)[len(seconds) // 2] if seconds else 0.0))
if pictures == ["ok", "ok"]:
    for name in ("wavelet", "vessels", "hexahedra"):
        value, pixels = P.psnr(P.read_png("%s-%s.png" % (one, name)), P.read_png("%s-%s.png" % (four, name)))
        print("%-28s %.2f dB over %d covered pixels" % ("4 ranks vs 1, " + name, value, pixels))
else:
    print("4 ranks vs 1: the runs ended %s" % pictures)
sys.exit(0 if counts["ok"] == args.runs and pictures == ["ok", "ok"] else 1)
