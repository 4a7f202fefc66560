"""The benchmarks' plots need matplotlib, which Debian's python3-matplotlib gives /usr/bin/python3.
Another python3 first on PATH (pyenv, a virtual environment) does not see it: then the script is
run again under Debian's interpreter, when that one has it (once: VERVE_BENCH_REEXEC)."""
import os
import subprocess
import sys


def reexec_with_debian_python():
    try:
        import matplotlib  # noqa: F401
        return
    except ImportError:
        pass
    debian = "/usr/bin/python3"
    if (os.access(debian, os.X_OK) and os.path.realpath(sys.executable) != os.path.realpath(debian)
            and not os.environ.get("VERVE_BENCH_REEXEC")):
        probe = subprocess.run([debian, "-c", "import matplotlib"], capture_output=True)
        if probe.returncode == 0:
            os.environ["VERVE_BENCH_REEXEC"] = "1"
            os.execv(debian, [debian] + sys.argv)
