"""glShadeModel(GL_FLAT): one colour per primitive, its provoking vertex's lit colour.

GL 1.x (section 2.13.7, "Flatshading"): with GL_FLAT every fragment of a primitive gets the
colour of one vertex, the provoking vertex -- for independent triangles (GL_TRIANGLES,
glDrawElements) the LAST vertex of each triangle, i.e. vertex 3i+3 of triangle i. The
colour is that vertex's lit colour for the face that is drawn: with two-sided lighting a
front-facing triangle takes the vertex's front colour, a back-facing one its back colour
(the facing is the triangle's, in window space). Nothing is re-lit: smooth and flat shade
the same vertex colours, flat only stops the interpolation.
"""
from __future__ import annotations

import numpy as np

PROVOKING = 2          # index within a GL_TRIANGLES triangle: the last vertex


def provoking_vertices(triangles) -> np.ndarray:
    """(M,) the provoking vertex of each of the (M, 3) triangles."""
    tri = np.asarray(triangles)
    if tri.ndim != 2 or tri.shape[1] != 3:
        raise ValueError(f"triangles must have shape (M, 3), got {tri.shape}")
    return tri[:, PROVOKING]


def flat_colors(triangles, front, back=None):
    """(front (M, k), back (M, k) or None): per-triangle colours under GL_FLAT from per-vertex
    lit colours `front` / `back` (N, k). A renderer shows the front one on front-facing
    triangles and the back one on back-facing triangles (two-sided lighting)."""
    idx = provoking_vertices(triangles)
    f = np.asarray(front)[idx]
    return f, (None if back is None else np.asarray(back)[idx])
