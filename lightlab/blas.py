"""One BLAS thread in lightlab's own processes (the console script, classroom sessions).

numpy's matrix products go to OpenBLAS, which starts a thread per core and, after each
call, lets those threads spin for a while waiting for the next one. lightlab's products
are small (N x 3 by 3 x 3, a block's rows by its factors), so the spin is all they buy:
on two cores it takes the core the shading kernels and the other sessions need (a camera
change on the 101k sphere cost 23-29 ms of CPU with two BLAS threads, 14 ms with one).
OPENBLAS_NUM_THREADS cannot do this: numpy is loaded before any lightlab code runs.
"""
from __future__ import annotations


def one_thread() -> bool:
    """Limit the loaded BLAS libraries to one thread (threadpoolctl); False if it is missing."""
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return False
    threadpool_limits(1, user_api="blas")
    return True
