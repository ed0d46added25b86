"""lightlab: the classic OpenGL lighting model (glLightModel, glLight, glMaterial), exactly."""
from lightlab.display import prefer_egl_without_display

prefer_egl_without_display()       # before anything imports VTK: no X probe, no warning

from lightlab.shading import reference_shade, shade
from lightlab.state import LightingState, StateError

__all__ = ["LightingState", "StateError", "shade", "reference_shade", "show"]
__version__ = "0.1.0"


def __getattr__(name):
    # lightlab.show (Jupyter, lightlab/notebook.py) is loaded on first use, so that
    # `import lightlab` stays numpy-only (pyvista / VTK come in when show() runs).
    if name == "show":
        from lightlab.notebook import show
        return show
    raise AttributeError(f"module 'lightlab' has no attribute {name!r}")
