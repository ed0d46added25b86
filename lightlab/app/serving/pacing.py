"""Colours no faster than the page draws them (browser-drawn view).

The page says which colour revision it has drawn (trigger `view_drawn(rev)`, two animation
frames after applying it: lightlab-view.js). While AHEAD_MAX pushes are not drawn yet, the
next recompute waits (the changes meanwhile coalesce into it, the last value kept) until
the page catches up, or HOLD_S passes without word from it. A slow browser (software
WebGL, an old laptop) then gets the latest colours instead of a queue of stale ones, and
the server shades and sends only what will be seen. A client that never says (a hidden
tab draws no frames; other clients) is paced by HOLD_S alone.
"""
from __future__ import annotations

import math

AHEAD_MAX = 2        # colour pushes in flight (one drawn while the next travels)
HOLD_S = 1.0         # without word from the page, send anyway after this


class DrawnPacing:
    def __init__(self):
        self.drawn_rev = 0
        self.heard_at = -math.inf        # loop time of the page's last word
        self.timer = None

    def drawn(self, rev, sent_rev: int) -> bool:
        """The page drew revision `rev` (anything else is ignored). True if a held
        update may go now."""
        if isinstance(rev, bool) or not isinstance(rev, int) or not 0 <= rev <= sent_rev:
            return False
        self.drawn_rev = max(self.drawn_rev, rev)
        loop = _loop()
        if loop is not None:
            self.heard_at = loop.time()
        return self.release()

    def hold(self, sent_rev: int, on_release) -> bool:
        """Should the next update wait? If so, `on_release()` is called when it may go."""
        loop = _loop()
        if loop is None or sent_rev - self.drawn_rev < AHEAD_MAX \
                or loop.time() - self.heard_at >= HOLD_S:
            return False
        if self.timer is None:
            self.timer = (loop.call_later(HOLD_S, self._expire), on_release)
        return True

    def release(self) -> bool:
        if self.timer is None:
            return False
        handle, on_release = self.timer
        self.timer = None
        handle.cancel()
        on_release()
        return True

    def _expire(self):
        if self.timer is not None:
            self.heard_at = -math.inf        # silent too long: stop waiting for it
            self.release()


def _loop():
    import asyncio
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None
