"""The UVR plugin under pvbatch with MPI: the 2-rank picture must match the 1-rank picture.

Run (driver, in /usr/bin/python3 with uvr on PYTHONPATH, under with-xvfb.sh): it starts
    mpiexec --allow-run-as-root --oversubscribe -n N pvbatch --force-offscreen-rendering \\
        ParaViewMPVORender.py PREFIX
for N = 1 and 2 (UVR_MPIEXEC, UVR_PVBATCH name the programs; PV_PLUGIN_PATH the plugin's folder,
so every rank loads it at start-up), with --disable-xdisplay-test (see uvrparaview.mpi_command: the
cause of the hangs). ParaViewMPVORender.py renders ParaView's Wavelet source through Tetrahedralize
(40,000 tets), the partitioned blood_vessels/T0000000500.pvtu (4 pieces, 39,353 voxels, through
Crack-Free Tetrahedralize: 235,927 tets) and the wavelet's voxels as they are (the representation
hands them to UVR's mapper unsplit) with "MPVO Volume", 256 x 256. ParaView redistributes the
cells for ordered compositing and IceT blends the ranks' images.
Checks, for N = 1, 2 and 4: every run exits with status 0 within UVR_MPI_TIMEOUT seconds (300; a
run still going is reported as a hang and killed), no rank finds remote rendering unavailable;
PSNR of the 2-rank picture against the 1-rank one over the covered pixels >= 40 dB for the three
datasets, of the 4-rank picture for the wavelet and the hexahedra (the vessels' pieces carry different
values at their shared points, so their merged field depends on the partition).

The driver must not be an MPI process itself: pvpython is (an Open MPI singleton), and an
mpiexec started from it exits with status 1 and no message. Open MPI as root needs --allow-run-as-root and OMPI_ALLOW_RUN_AS_ROOT(_CONFIRM); the shared-memory
transport is told not to use single-copy (CMA) transfers, which containers often forbid.
"""
import functools
import os
import tempfile

import uvrparaview as P
import uvrtesting as T

OUT = os.environ.get("UVR_TEST_OUTPUT", tempfile.mkdtemp())
os.makedirs(OUT, exist_ok=True)
HERE = os.path.dirname(os.path.abspath(__file__))
MPIEXEC = os.environ.get("UVR_MPIEXEC", "mpiexec")
PVBATCH = os.environ.get("UVR_PVBATCH", "pvbatch")
RUNS = int(os.environ.get("UVR_MPI_RUNS", "1"))  # 2-rank runs; raise it to hunt for flaky exits

TIMEOUT = int(os.environ.get("UVR_MPI_TIMEOUT", "300"))  # seconds: a run still going is a hang
NAMES = ("wavelet", "vessels", "hexahedra")

env = dict(os.environ)
env.update(P.MPI_ENV)
if "PV_PLUGIN_PATH" not in env:
    env["PV_PLUGIN_PATH"] = os.path.dirname(P.plugin_path())


def launch(ranks, prefix):
    """Runs pvbatch on `ranks` ranks: (ok, status, exit code, output)."""
    command = P.mpi_command(ranks, os.path.join(HERE, "ParaViewMPVORender.py"), prefix,
                            mpiexec=MPIEXEC, pvbatch=PVBATCH)
    status, code, output = P.run_mpi(command, env, TIMEOUT)
    lines = [line for line in output.splitlines() if line.startswith("rendered")]
    for line in lines:
        print("  " + line)
    return status == "ok" and len(lines) == len(NAMES), status, code, output


def check_launch(ranks, launched):
    ok, status, code, output = launched
    T.check(ok, "pvbatch on %d rank(s) rendered the %d datasets and exited with status 0 (%s, status %s, "
            "limit %d s)" % (ranks, len(NAMES), status, code, TIMEOUT))
    T.check("require remote rendering" not in output,
            "pvbatch on %d rank(s): every rank agrees that remote rendering is available" % ranks)
    if not ok:
        print(output[-6000:])
    return ok


def run(ranks, prefix):
    return check_launch(ranks, launch(ranks, prefix))


ONE = os.path.join(OUT, "ParaViewMPI-1rank")


@functools.lru_cache(maxsize=None)
def one_rank():
    """The 1-rank run, once: its pictures are what the 2- and 4-rank runs are compared with."""
    return launch(1, ONE)


def compare(reference, prefix, label, names=NAMES):
    for name in names:
        a, b = P.read_png("%s-%s.png" % (reference, name)), P.read_png("%s-%s.png" % (prefix, name))
        value, pixels = P.psnr(a, b)
        T.figure("%s: %s vs 1 rank, PSNR over %d covered pixels" % (name, label, pixels), value, "dB")
        T.check(pixels > 2000, "%s covers %d pixels" % (name, pixels))
        T.check(value >= 40.0, "%s: the %s picture matches the 1-rank one (%.2f dB >= 40 dB)"
                % (name, label, value))


class TestParaViewMPI(T.TestCase):
    def need_one_rank(self):
        if not one_rank()[0]:
            self.fail("the 1-rank run failed (see test_one_rank): no picture to compare with")

    def test_one_rank(self):
        check_launch(1, one_rank())

    def test_two_ranks(self):
        self.need_one_rank()
        for attempt in range(RUNS):
            two = os.path.join(OUT, "ParaViewMPI-2ranks")
            if run(2, two):
                compare(ONE, two, "2-rank")

    def test_four_ranks(self):
        self.need_one_rank()
        four = os.path.join(OUT, "ParaViewMPI-4ranks")
        if run(4, four):
            # Not the vessels: their 4 pieces carry different values at the points they share (all 1,382
            # of them), so the field after Crack-Free Tetrahedralize with MergePoints, which merges only
            # within a rank, depends on how the pieces fall on the ranks.
            compare(ONE, four, "4-rank", names=("wavelet", "hexahedra"))


if __name__ == "__main__":
    T.main()
