"""Shared helpers of UVR's Python tests: data paths, checks that count failures, figure lines."""
import os
import sys

DATA = os.environ.get("UVR_TEST_DATA", os.path.join(os.path.dirname(__file__), "..", "Data"))
failures = []


def data(name):
    return os.path.join(DATA, name)


def figure(label, value, unit=""):
    print("FIGURE %-60s %10.4f %s" % (label, value, unit))
    sys.stdout.flush()


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    sys.stdout.flush()
    if not condition:
        failures.append(message)


def finish():
    if failures:
        print("%d check(s) failed:" % len(failures))
        for message in failures:
            print("  " + message)
        sys.exit(1)
    print("all checks passed")
    sys.exit(0)
