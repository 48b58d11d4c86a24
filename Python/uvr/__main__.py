"""python3 -m uvr <tool> [options]: runs one of UVR's command-line programs (uvr.tools)."""
import importlib
import sys

from uvr.tools import TOOLS


def usage(stream):
    print("usage: python3 -m uvr <tool> [options]   (or uvr-<tool> [options])\n\ntools:", file=stream)
    for name, (_, summary) in TOOLS.items():
        print("  %-18s %s" % (name, summary), file=stream)
    print("\n'python3 -m uvr <tool> --help' describes a tool's options.", file=stream)


def main(argv):
    if not argv or argv[0] in ("-h", "--help"):
        usage(sys.stdout if argv else sys.stderr)
        return 0 if argv else 2
    name = argv[0]
    if name not in TOOLS:
        print("uvr: error: unknown tool '%s'" % name, file=sys.stderr)
        usage(sys.stderr)
        return 2
    module = importlib.import_module(TOOLS[name][0])
    return module.main(argv[1:])


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
