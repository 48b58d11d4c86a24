"""Shared helpers of UVR's Python tests: data paths, checks that count failures, figure lines,
and the unittest harness.

A test file holds unittest cases (TestCase below) whose methods make their checks with check():
every check of a method runs and prints its line, and the method fails, listing those that
failed, when any did. main() runs them: `python3 TestX.py` runs all, `python3 TestX.py
TestX.test_name` one (with PYTHONPATH, UVR_TEST_DATA and UVR_TEST_OUTPUT as ctest sets them).
"""
import os
import sys
import unittest

from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonCore import vtkCommand

DATA = os.environ.get("UVR_TEST_DATA", os.path.join(os.path.dirname(__file__), "..", "Data"))
failures = []


def data(name):
    return os.path.join(DATA, name)


class Messages:
    """Collects the error and warning messages an object sends, instead of printing them."""

    def __init__(self, obj):
        self.errors, self.warnings = [], []
        obj.AddObserver(vtkCommand.ErrorEvent, self._error)
        obj.AddObserver(vtkCommand.WarningEvent, self._warning)

    # vtkCommand passes the text only to callbacks marked with its type.
    @calldata_type(VTK_STRING)
    def _error(self, caller, event, message=None):
        self.errors.append(str(message))

    @calldata_type(VTK_STRING)
    def _warning(self, caller, event, message=None):
        self.warnings.append(str(message))


def standard_datasets():
    """(label, tetrahedral grid, array) of SPX, Blunt Fin, Combustor and a 20^3 wavelet: the
    datasets every mode and option is checked on."""
    from uvr import data as uvrdata, scene
    for label, path in (("SPX", "SPX.vtu"), ("Blunt Fin", "bluntfinxyz.bin"), ("Combustor", "combxyz.bin")):
        grid, name, _ = uvrdata.load(data(path))
        yield label, grid, name
    yield "wavelet", scene.wavelet(20), "RTData"


def figure(label, value, unit=""):
    print("FIGURE %-60s %10.4f %s" % (label, value, unit))
    sys.stdout.flush()


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    sys.stdout.flush()
    if not condition:
        failures.append(message)


def vtk_defect(still_there, message, claim):
    """A check that a defect of VTK's own mappers, which the README states, still holds. When it
    fails, VTK has improved (a newer VTK): the message says which claim to update."""
    check(still_there, message if still_there else
          "VTK changed: %s no longer holds (%s); update the README's claim and this check" % (claim, message))


def check_baseline(name, png, output, threshold=0.05):
    """Compare a PNG with Testing/Data/Baseline/<name> by VTK's own vtkTesting image difference.

    With UVR_UPDATE_BASELINES=1 nothing is compared (and the test fails): the PNG is left in the
    output folder for review, never copied over the baseline.
    """
    from vtkmodules.vtkTestingRendering import vtkTesting
    if os.environ.get("UVR_UPDATE_BASELINES"):
        check(False, "wrote %s for review: nothing compared" % png)
        return
    testing = vtkTesting()
    for argument in ("-D", os.path.abspath(DATA), "-T", output, "-V", os.path.join("Baseline", name)):
        testing.AddArgument(argument)
    result = testing.RegressionTest(png, threshold)
    figure("%s: vtkTesting image difference" % name, testing.GetImageDifference())
    check(result == vtkTesting.PASSED, "%s matches its baseline (difference %.4f <= %.2f)"
          % (name, testing.GetImageDifference(), threshold))


class TestCase(unittest.TestCase):
    """A unittest case whose methods check with check(), vtk_defect() and check_baseline()."""

    def setUp(self):
        self._first_failure = len(failures)

    def tearDown(self):
        failed = failures[self._first_failure:]
        if failed:
            self.fail("%d check(s) failed:\n  %s" % (len(failed), "\n  ".join(failed)))


def main():
    """Runs the test file's cases (or those named on the command line); exits non-zero on a failure."""
    unittest.main(verbosity=2)


def finish():
    if failures:
        print("%d check(s) failed:" % len(failures))
        for message in failures:
            print("  " + message)
        sys.exit(1)
    print("all checks passed")
    sys.exit(0)
