"""`lightlab ...` as a real subprocess, and the check that it failed with one clear line
(shared by tests/test_cli_errors.py and tests/app/test_cli_app_errors.py)."""
import os
import subprocess
import sys

ENV = {**os.environ, "PYTHONUNBUFFERED": "1"}
ENV.pop("DISPLAY", None)


def lightlab(*args, env=None, timeout=60):
    return subprocess.run([sys.executable, "-m", "lightlab.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, env=env or ENV)


def one_line(r, *needles, rc=2):
    """The run failed with exit `rc` and one stderr line holding every needle."""
    assert r.returncode == rc, (r.returncode, r.stderr)
    assert "Traceback" not in r.stderr, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    for n in needles:
        assert n in lines[0], lines[0]
    return lines[0]
