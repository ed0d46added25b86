"""Is there a screen, and which VTK window to use when there is none.

numpy-free and VTK-free: `import lightlab` calls `prefer_egl_without_display()` so that every
path that later imports VTK (`lightlab`, `lightlab render`, `lightlab.show`, the tests) opens
VTK's EGL window directly on a machine without a display. Without it VTK first tries X and
logs "vtkXOpenGLRenderWindow ... bad X server connection. DISPLAY=", which reads like a failure
although the render then works through EGL.
"""
from __future__ import annotations

import os
import sys

VTK_WINDOW_VARIABLE = "VTK_DEFAULT_OPENGL_WINDOW"
EGL_WINDOW = "vtkEGLRenderWindow"


def has_display() -> bool:
    """True when a window can be shown: macOS, Windows, or an X11 / Wayland session."""
    if sys.platform in ("darwin", "win32"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def prefer_egl_without_display() -> None:
    """Set VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow when there is no display and the user
    has not chosen a window class. Has an effect only before VTK is first imported."""
    if not has_display() and not os.environ.get(VTK_WINDOW_VARIABLE):
        os.environ[VTK_WINDOW_VARIABLE] = EGL_WINDOW
