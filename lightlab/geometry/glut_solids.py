"""GLUT's and GLU's solids as meshes, in their own conventions (numpy only).

Sizes, axes and tessellation follow what freeglut and GLU draw (read from their
documentation and geometry, our own construction):
- glutSolidSphere(radius, slices, stacks) / gluSphere: centred, poles on z, `slices`
  around z, `stacks` from +z to -z; normal = position / radius.
- glutSolidCone(base, height, slices, stacks): base circle of radius `base` at z = 0
  (closed by a disk facing -z), apex at z = height; side normal
  (cos a * h, sin a * h, base) / sqrt(h^2 + base^2), the same all along a slice.
- glutSolidCylinder(radius, height, slices, stacks): z = 0 .. height, both ends closed.
- glutSolidTorus(inner, outer, sides, rings): around z, tube radius `inner` at distance
  `outer`; `rings` around z, `sides` around the tube.
- gluCylinder(base, top, height, slices, stacks): z = 0 (radius base) .. height (radius
  top), open (no caps), normals outward (GLU_OUTSIDE, GLU_SMOOTH).
- gluDisk(inner, outer, slices, loops): in z = 0, normal +z. gluPartialDisk(..., start,
  sweep): angles in degrees from +y, clockwise (x = r sin a, y = r cos a).
- Platonic solids (flat faces, one normal per face): tetrahedron, octahedron and
  icosahedron of circumradius 1, dodecahedron of circumradius sqrt(3) (its 8 cube
  corners at (+-1, +-1, +-1)), rhombic dodecahedron with vertices at (0, 0, +-1); freeglut's
  orientation (the tetrahedron's and icosahedron's first vertex on +x).
Every mesh is wound counter-clockwise seen from outside (outward normals); a wire form
(glutWire*) gets the same surface: `lightlab run --render` draws it solid.
"""
from __future__ import annotations

import math

import numpy as np

from .mesh import Mesh

MAX_DIVISIONS = 512        # slices, stacks, rings... read from a program: bounded


def _n(v, least):
    return int(min(max(int(v), least), MAX_DIVISIONS))


def _surface(ring_points, ring_normals, name):
    """A mesh of quads between consecutive rings: ring_points[k] (slices, 3), each ring
    closed around; quads wound so that increasing angle x increasing k faces outward.
    Degenerate triangles (two equal corners: a pole or an apex) are dropped."""
    P = np.asarray(ring_points, dtype=np.float64)
    N = np.asarray(ring_normals, dtype=np.float64)
    rings, slices = P.shape[:2]
    idx = np.arange(rings * slices).reshape(rings, slices)
    a, b = idx[:-1], np.roll(idx[:-1], -1, axis=1)
    c, d = np.roll(idx[1:], -1, axis=1), idx[1:]
    tri = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                          np.stack([a, c, d], -1).reshape(-1, 3)])
    pts, nrm = P.reshape(-1, 3), N.reshape(-1, 3)
    t = pts[tri]
    keep = ~(np.all(np.isclose(t[:, 0], t[:, 1]), 1) | np.all(np.isclose(t[:, 1], t[:, 2]), 1)
             | np.all(np.isclose(t[:, 0], t[:, 2]), 1))
    return pts, nrm, tri[keep]


def _join(parts, name):
    pts, nrm, tri, base = [], [], [], 0
    for p, n, t in parts:
        pts.append(p)
        nrm.append(n)
        tri.append(t + base)
        base += len(p)
    return Mesh(np.concatenate(pts), np.concatenate(nrm), np.concatenate(tri), name)


def _angles(slices):
    a = 2.0 * math.pi * np.arange(slices) / slices
    return np.cos(a), np.sin(a)


def _disk(r_in, r_out, z, slices, loops, up, start=0.0, sweep=None):
    """An annulus (or disk) in the plane z, facing +z (up) or -z. With `sweep` (degrees)
    a GLU partial disk: angle from +y clockwise."""
    if sweep is None:
        c, s = _angles(slices)
        closed = True
    else:
        a = np.radians(start + sweep * np.arange(slices + 1) / slices)
        c, s = np.sin(a), np.cos(a)       # GLU: x = r sin a, y = r cos a
        closed = False
    radii = np.linspace(r_out, r_in, loops + 1)
    P = np.stack([np.stack([r * c, r * s, np.full_like(c, z)], -1) for r in radii])
    N = np.broadcast_to(np.array([0.0, 0.0, 1.0 if up else -1.0]), P.shape)
    if closed:
        pts, nrm, tri = _surface(P, N, "")
    else:
        pts, nrm, tri = _open_surface(P, N)
    # outer -> inner with the angle increasing counter-clockwise faces +z for the closed
    # disk; GLU's clockwise partial disk the other way round
    faces_up = closed
    if faces_up != up:
        tri = tri[:, [0, 2, 1]]
    return pts, nrm, tri


def _open_surface(P, N):
    rings, cols = P.shape[:2]
    idx = np.arange(rings * cols).reshape(rings, cols)
    a, b = idx[:-1, :-1], idx[:-1, 1:]
    c, d = idx[1:, 1:], idx[1:, :-1]
    tri = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3),
                          np.stack([a, c, d], -1).reshape(-1, 3)])
    pts = P.reshape(-1, 3)
    t = pts[tri]
    area = np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
    return pts, np.asarray(N).reshape(-1, 3), tri[area > 1e-300]


def sphere(radius, slices, stacks, name="glutSolidSphere"):
    slices, stacks = _n(slices, 3), _n(stacks, 2)
    c, s = _angles(slices)
    phi = math.pi * np.arange(stacks + 1) / stacks          # 0 at +z
    N = np.stack([np.stack([np.sin(p) * c, np.sin(p) * s, np.full_like(c, math.cos(p))], -1)
                  for p in phi])
    # rings from +z down: increasing angle x going down faces outward when wound (a, c, b)
    pts, nrm, tri = _surface(N * radius, N, name)
    return Mesh(pts, nrm, tri[:, [0, 2, 1]], name)


def cone(base, height, slices, stacks, name="glutSolidCone"):
    slices, stacks = _n(slices, 3), _n(stacks, 1)
    c, s = _angles(slices)
    L = math.hypot(height, base) or 1.0
    n = np.stack([c * height / L, s * height / L, np.full_like(c, base / L)], -1)
    zs = height * np.arange(stacks + 1) / stacks
    P = np.stack([np.stack([(base * (1 - z / height) if height else 0) * c,
                            (base * (1 - z / height) if height else 0) * s,
                            np.full_like(c, z)], -1) for z in zs])
    side = _surface(P, np.broadcast_to(n, P.shape), name)
    return _join([side, _disk(0.0, base, 0.0, slices, 1, up=False)], name)


def cylinder(radius, height, slices, stacks, name="glutSolidCylinder", top=None, caps=True):
    """glutSolidCylinder; with `top` (and caps=False) GLU's gluCylinder(base, top, ...)."""
    slices, stacks = _n(slices, 3), _n(stacks, 1)
    top = radius if top is None else top
    c, s = _angles(slices)
    L = math.hypot(height, radius - top) or 1.0
    n = np.stack([c * height / L, s * height / L, np.full_like(c, (radius - top) / L)], -1)
    zs = height * np.arange(stacks + 1) / stacks
    rs = radius + (top - radius) * np.arange(stacks + 1) / stacks
    P = np.stack([np.stack([r * c, r * s, np.full_like(c, z)], -1) for r, z in zip(rs, zs)])
    parts = [_surface(P, np.broadcast_to(n, P.shape), name)]
    if height < 0:                      # GLU with a negative height: the tube turns inside out
        parts[0] = (parts[0][0], -parts[0][1], parts[0][2][:, [0, 2, 1]])
    if caps:
        parts += [_disk(0.0, radius, 0.0, slices, 1, up=False),
                  _disk(0.0, top, height, slices, 1, up=True)]
    return _join(parts, name)


def torus(inner, outer, sides, rings, name="glutSolidTorus"):
    sides, rings = _n(sides, 3), _n(rings, 3)
    u = 2.0 * math.pi * np.arange(rings) / rings             # around z
    v = 2.0 * math.pi * np.arange(sides) / sides             # around the tube
    cu, su = np.cos(u)[:, None], np.sin(u)[:, None]
    cv, sv = np.cos(v)[None, :], np.sin(v)[None, :]
    N = np.stack([cu * cv + 0 * sv, su * cv + 0 * sv, np.broadcast_to(sv, (rings, sides))], -1)
    P = np.stack([(outer + inner * cv) * cu, (outer + inner * cv) * su,
                  np.broadcast_to(inner * sv, (rings, sides))], -1)
    # ring k (angle u) around the tube; close the rings around z by repeating the first
    P, N = np.concatenate([P, P[:1]]), np.concatenate([N, N[:1]])
    pts, nrm, tri = _surface(P, N, name)
    return Mesh(pts, nrm, tri[:, [0, 2, 1]], name)


def disk(inner, outer, slices, loops, name="gluDisk"):
    p, n, t = _disk(inner, outer, 0.0, _n(slices, 3), _n(loops, 1), up=True)
    return Mesh(p, n, t, name)


def partial_disk(inner, outer, slices, loops, start, sweep, name="gluPartialDisk"):
    sweep = max(min(float(sweep), 360.0), -360.0)
    p, n, t = _disk(inner, outer, 0.0, _n(slices, 1), _n(loops, 1), up=True,
                    start=float(start), sweep=sweep)
    if sweep < 0:
        t = t[:, [0, 2, 1]]
    return Mesh(p, n, t, name)


# ---- polyhedra -----------------------------------------------------------------------------
def _hull_faces(V):
    """Faces of the convex polyhedron with vertices V: [(outward unit normal, [vertex
    indices counter-clockwise seen from outside])]."""
    faces, seen = [], []
    n = len(V)
    scale = np.abs(V).max()
    for i in range(n):
        for j in range(i + 1, n):
            for k in range(j + 1, n):
                nrm = np.cross(V[j] - V[i], V[k] - V[i])
                if np.linalg.norm(nrm) < 1e-9 * scale * scale:
                    continue
                nrm = nrm / np.linalg.norm(nrm)
                d = V @ nrm - V[i] @ nrm
                if d.max() > 1e-9 * scale:
                    nrm, d = -nrm, -d
                if d.max() > 1e-9 * scale:
                    continue                               # not a supporting plane
                if any(np.allclose(nrm, m) for m in seen):
                    continue
                seen.append(nrm)
                on = np.flatnonzero(np.abs(d) < 1e-9 * scale)
                centre = V[on].mean(axis=0)
                u = V[on[0]] - centre
                u = u / np.linalg.norm(u)
                w = np.cross(nrm, u)
                ang = np.arctan2((V[on] - centre) @ w, (V[on] - centre) @ u)
                faces.append((nrm, list(on[np.argsort(ang)])))
    return faces


def _polyhedron(V, name):
    V = np.asarray(V, dtype=np.float64)
    pts, nrm, tri = [], [], []
    for normal, ring in _hull_faces(V):
        base = len(pts)
        pts += [V[i] for i in ring]
        nrm += [normal] * len(ring)
        tri += [(base, base + m, base + m + 1) for m in range(1, len(ring) - 1)]
    return Mesh(np.array(pts), np.array(nrm), np.array(tri, dtype=np.int64), name)


def _signs(*axes):
    import itertools
    return [np.array(p, dtype=np.float64) for p in itertools.product(*axes)]


def tetrahedron(name="glutSolidTetrahedron"):
    r2, r6 = math.sqrt(2.0), math.sqrt(6.0)
    return _polyhedron([(1.0, 0.0, 0.0), (-1 / 3, 2 * r2 / 3, 0.0), (-1 / 3, -r2 / 3, r6 / 3),
                        (-1 / 3, -r2 / 3, -r6 / 3)], name)


def octahedron(name="glutSolidOctahedron"):
    return _polyhedron([s * e for e in np.eye(3) for s in (1.0, -1.0)], name)


def icosahedron(name="glutSolidIcosahedron"):
    h, r = 1 / math.sqrt(5.0), 2 / math.sqrt(5.0)
    V = [(1.0, 0.0, 0.0), (-1.0, 0.0, 0.0)]
    for k in range(5):
        a, b = math.radians(72 * k), math.radians(36 + 72 * k)
        V += [(h, r * math.cos(a), r * math.sin(a)), (-h, r * math.cos(b), r * math.sin(b))]
    return _polyhedron(V, name)


def dodecahedron(name="glutSolidDodecahedron"):
    x, z = (math.sqrt(5.0) - 1) / 2, (math.sqrt(5.0) + 1) / 2
    pm = (1.0, -1.0)
    V = [p for p in _signs(pm, pm, pm)]
    V += [np.array([a * x, 0.0, b * z]) for a in pm for b in pm]
    V += [np.array([0.0, a * z, b * x]) for a in pm for b in pm]
    V += [np.array([a * z, b * x, 0.0]) for a in pm for b in pm]
    return _polyhedron(V, name)


def rhombic_dodecahedron(name="glutSolidRhombicDodecahedron"):
    q = math.sqrt(0.5)
    V = [(0.0, 0.0, 1.0), (0.0, 0.0, -1.0)]
    V += [(q, 0.0, 0.5 * s) for s in (1, -1)] + [(-q, 0.0, 0.5 * s) for s in (1, -1)]
    V += [(0.0, q, 0.5 * s) for s in (1, -1)] + [(0.0, -q, 0.5 * s) for s in (1, -1)]
    V += [(a * q, b * q, 0.0) for a in (1, -1) for b in (1, -1)]
    return _polyhedron(V, name)
