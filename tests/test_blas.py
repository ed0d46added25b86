"""lightlab's own processes run numpy's BLAS on one thread (lightlab/blas.py): checked in
fresh interpreters, where numpy's OpenBLAS starts with a thread per core."""
import subprocess
import sys

import pytest

pytest.importorskip("threadpoolctl")

THREADS = ("import threadpoolctl; print(max([i['num_threads'] for i in "
           "threadpoolctl.threadpool_info() if i['user_api'] == 'blas'] or [0]))")


def blas_threads(code: str) -> int:
    out = subprocess.run([sys.executable, "-c", code + "\n" + THREADS], capture_output=True,
                         text=True, timeout=120, check=True).stdout
    return int(out.strip().splitlines()[-1])


def test_the_console_script_runs_blas_on_one_thread():
    import os
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one core: BLAS has one thread anyway")
    assert blas_threads("import numpy") >= 2                 # what numpy does by itself
    assert blas_threads("import contextlib, io\nfrom lightlab.cli import main\n"
                        "with contextlib.redirect_stdout(io.StringIO()):\n"
                        "    main(['table'])") == 1


def test_importing_lightlab_leaves_a_users_blas_alone():
    import os
    if (os.cpu_count() or 1) < 2:
        pytest.skip("one core")
    assert blas_threads("import lightlab, lightlab.shading") >= 2
