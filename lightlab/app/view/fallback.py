"""Pictures for a page without WebGL: the browser-drawn lab's view, drawn on the server.

A browser that cannot draw WebGL (old hardware, WebGL switched off by policy) would show
no view at all. Its page (static/lightlab-fallback.js) asks instead, with the trigger
`view_frame(width, height)`, whenever the colours, the camera or the view's look change,
and shows the answer: PNG bytes of the lab's *current colours* (the core's, the term view's)
drawn by VTK offscreen at that size from the lab's camera — the picture `lightlab render`
draws. Nothing is made until a page asks: no EGL context for pages that draw themselves.
One such view per session, remade when the size changes.
"""
from __future__ import annotations

import io
import logging

import numpy as np

log = logging.getLogger("lightlab.fallback")
SIDE = (16, 2048)                  # pixels per side a page may ask for


class FallbackFrames:
    def __init__(self, lab):
        self.lab = lab
        self.view = None
        self.size = None
        self.frames = 0

    def frame(self, width=None, height=None, *_):
        """PNG bytes of the view at width x height, or None (the bad size reported)."""
        size = []
        for name, v in (("width", width), ("height", height)):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) \
                    or not SIDE[0] <= v <= SIDE[1]:
                self.lab._emit({}, f"View picture: {name} {str(v)[:40]!r} must be a number of "
                                   f"pixels in [{SIDE[0]}, {SIDE[1]}]; nothing drawn", "error")
                return None
            size.append(int(v))
        try:
            return self._draw(tuple(size))
        except Exception:                  # never let a picture kill the session
            log.exception("view picture")
            return None

    def _draw(self, size):
        from PIL import Image
        from lightlab.app.view.plotter import LabView
        lab = self.lab
        if self.view is None or self.size != size:
            self.close()
            self.view, self.size = LabView(lab.mesh, size=size), size
        elif self.view.mesh is not lab.mesh:
            self.view.set_mesh(lab.mesh)
        lab.flush()
        bv = lab.view
        self.view.set_camera(lab.scene.camera)
        self.view.show_colors(lab.scene, bv.front, bv.back, bv.two_side)
        buf = io.BytesIO()
        Image.fromarray(self.view.screenshot()).save(buf, format="PNG", compress_level=1)
        self.frames += 1
        return buf.getvalue()

    def close(self):
        if self.view is not None:
            self.view.close()
            self.view = None


def attach(server, lab) -> FallbackFrames:
    frames = FallbackFrames(lab)
    server.controller.trigger("view_frame")(frames.frame)
    return frames
