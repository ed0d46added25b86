"""Shared fixtures: `kernel` runs a test once per evaluator of lightlab.shade."""
import pytest

from lightlab.shading import compiled

EVALUATORS = ("numpy", "compiled")


@pytest.fixture(params=EVALUATORS)
def kernel(request, monkeypatch):
    """The evaluator under test, chosen through $LIGHTLAB_KERNEL for every lightlab.shade call
    in the test (modules opt in with pytestmark = pytest.mark.usefixtures("kernel")).
    The compiled one skips without numba, but fails under CI, where it must run."""
    import os
    if request.param == "compiled" and not compiled.available():
        msg = f"numba unavailable: {compiled._STATE.get('why')}"
        if os.environ.get("CI"):
            pytest.fail(msg, pytrace=False)
        pytest.skip(msg)
    monkeypatch.setenv(compiled.ENV, request.param)
    return request.param
