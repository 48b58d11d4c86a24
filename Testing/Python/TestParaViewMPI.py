"""The UVR plugin under pvbatch with MPI: the 2-rank picture must match the 1-rank picture.

Run (driver, in /usr/bin/python3 with uvr on PYTHONPATH, under with-xvfb.sh): it starts
    mpiexec --allow-run-as-root --oversubscribe -n N pvbatch --force-offscreen-rendering \\
        ParaViewMPVORender.py PREFIX
for N = 1 and 2 (UVR_MPIEXEC, UVR_PVBATCH name the programs; PV_PLUGIN_PATH the plugin's folder,
so every rank loads it at start-up). ParaViewMPVORender.py renders ParaView's Wavelet source
through Tetrahedralize (40,000 tets) and the partitioned blood_vessels/T0000000500.pvtu (4 pieces,
39,353 voxels, through Crack-Free Tetrahedralize: 235,927 tets) with "MPVO Volume", 256 x 256.
ParaView redistributes the tets for ordered compositing and IceT blends the ranks' images.
Checks: every run exits with status 0; PSNR of the 2-rank against the 1-rank picture over the
covered pixels >= 40 dB for both datasets.

The driver must not be an MPI process itself: pvpython is (an Open MPI singleton), and an
mpiexec started from it exits with status 1 and no message. Open MPI as root needs --allow-run-as-root and OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM); the shared-memory
transport is told not to use single-copy (CMA) transfers, which containers often forbid.
"""
import os
import subprocess
import sys
import tempfile

import uvrparaview as P
import uvrtesting as T

OUT = os.environ.get("UVR_TEST_OUTPUT", tempfile.mkdtemp())
os.makedirs(OUT, exist_ok=True)
HERE = os.path.dirname(os.path.abspath(__file__))
MPIEXEC = os.environ.get("UVR_MPIEXEC", "mpiexec")
PVBATCH = os.environ.get("UVR_PVBATCH", "pvbatch")
RUNS = int(os.environ.get("UVR_MPI_RUNS", "1"))  # 2-rank runs; raise it to hunt for flaky exits

env = dict(os.environ)
env.update({"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
            "OMPI_MCA_rmaps_base_oversubscribe": "1",
            "OMPI_MCA_btl_vader_single_copy_mechanism": "none"})
if "PV_PLUGIN_PATH" not in env:
    env["PV_PLUGIN_PATH"] = os.path.dirname(P.plugin_path())


def run(ranks, prefix):
    command = [MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-n", str(ranks),
               PVBATCH, "--force-offscreen-rendering", os.path.join(HERE, "ParaViewMPVORender.py"), prefix]
    result = subprocess.run(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            universal_newlines=True, timeout=600)
    lines = [line for line in result.stdout.splitlines() if line.startswith("rendered")]
    for line in lines:
        print("  " + line)
    ok = result.returncode == 0 and len(lines) == 2
    T.check(ok, "pvbatch on %d rank(s) rendered both datasets and exited with status 0 (status %d)"
            % (ranks, result.returncode))
    if not ok:
        print(result.stdout[-6000:])
    return ok


one = os.path.join(OUT, "ParaViewMPI-1rank")
two = os.path.join(OUT, "ParaViewMPI-2ranks")
if run(1, one):
    for attempt in range(RUNS):
        if not run(2, two):
            continue
        for name in ("wavelet", "vessels"):
            a, b = P.read_png("%s-%s.png" % (one, name)), P.read_png("%s-%s.png" % (two, name))
            value, pixels = P.psnr(a, b)
            T.figure("%s: 2 ranks vs 1 rank, PSNR over %d covered pixels" % (name, pixels), value, "dB")
            T.check(pixels > 2000, "%s covers %d pixels" % (name, pixels))
            T.check(value >= 40.0, "%s: the 2-rank picture matches the 1-rank one (%.2f dB >= 40 dB)"
                    % (name, value))
T.finish()
