"""UVR's kernels on every core by default, in every host, without changing the host's threading.

Runs ThreadingProbe.py in /usr/bin/python3, pvpython and pvbatch (those found), each with
VTK_SMP_BACKEND_IN_USE and VTK_SMP_MAX_THREADS removed from the environment (Debian's VTK then starts
vtkSMPTools on Sequential, as these hosts do for a user), and checks:
- the host was on Sequential before, and is on it after (UVR's LocalScope restored it);
- vtkCellWalkRayCaster, vtkMPVOVisibilitySort and vtkMPVOProjectedTetrahedraMapper (CPU backend) each
  had every core (os.cpu_count());
- an explicit choice wins: VTK_SMP_BACKEND_IN_USE=Sequential gives 1 thread, VTK_SMP_MAX_THREADS=1
  too (in /usr/bin/python3).
"""
import os
import shutil
import subprocess
import sys

import uvrtesting as T

# The probe is a helper beside uvrtesting (Testing/Python).
PROBE = os.path.join(os.path.dirname(os.path.abspath(T.__file__)), "ThreadingProbe.py")
CORES = os.cpu_count() or 1


def probe(command, **extra):
    env = {k: v for k, v in os.environ.items() if k not in ("VTK_SMP_BACKEND_IN_USE", "VTK_SMP_MAX_THREADS")}
    env.update(extra)
    result = subprocess.run(command + [PROBE], env=env, capture_output=True, text=True, timeout=600)
    line = [l for l in result.stdout.splitlines() if l.startswith("PROBE")]
    if result.returncode != 0 or not line:
        print(result.stdout[-3000:] + result.stderr[-3000:])
        return None
    return dict(item.split("=") for item in line[0].split()[1:])


def find_hosts():
    hosts = [("/usr/bin/python3", [sys.executable])]
    for name, flags in (("pvpython", ["--force-offscreen-rendering"]), ("pvbatch", ["--force-offscreen-rendering"])):
        path = shutil.which(name)
        if path:
            hosts.append((name, [path] + flags))
    return hosts


def check_host(test, host):
    command = dict(find_hosts()).get(host)
    if command is None:
        test.skipTest("%s not found (test_hosts_found fails on it)" % host)
    got = probe(command)
    T.check(got is not None, "%s: the probe ran" % host)
    if got is None:
        return
    T.check(got["before"] == "Sequential" and got["after"] == "Sequential" and got["after_threads"] == "1",
            "%s: the host is on Sequential before and after UVR's calls (%s -> %s, %s thread(s) after)"
            % (host, got["before"], got["after"], got["after_threads"]))
    for part in ("caster", "sort", "mapper"):
        T.check(int(got[part]) == CORES, "%s: %s ran on %s threads (cores: %d)" % (host, part, got[part], CORES))


def check_choice(variable, value):
    got = probe([sys.executable], **{variable: value})
    T.check(got is not None and all(got[p] == "1" for p in ("caster", "sort", "mapper")),
            "%s=%s: the user's choice wins, one thread (%s)" % (variable, value, got))


class TestThreading(T.TestCase):
    def test_hosts_found(self):
        hosts = find_hosts()
        T.check(len(hosts) == 3, "hosts found: %s" % ", ".join(h for h, _ in hosts))

    def test_python3(self):
        check_host(self, "/usr/bin/python3")

    def test_pvpython(self):
        check_host(self, "pvpython")

    def test_pvbatch(self):
        check_host(self, "pvbatch")

    def test_sequential_backend_chosen(self):
        check_choice("VTK_SMP_BACKEND_IN_USE", "Sequential")

    def test_one_thread_chosen(self):
        check_choice("VTK_SMP_MAX_THREADS", "1")


if __name__ == "__main__":
    T.main()
