"""The view in words (its text alternative, WCAG 1.1.1): what the mesh looks like now,
computed from the uint8 colours the server already has (pure numpy, no VTK).

- the mesh, GL_LIGHTING, the lights that are on (directional / positional, spot);
- the side facing the camera: the vertices whose eye-space normal points at the eye
  (n · −p > 0; hidden ones behind others are counted too: no depth test), split in a
  3 × 3 grid over their extent on screen ("upper left" ... "lower right");
- brightness = Rec. 709 luma of the drawn colour, 0.2126 R + 0.7152 G + 0.0722 B
  (0..255 read as 0..1): the mean, the brightest and darkest grid cell (mean of its
  vertices) and the brightest / darkest vertex with its colour;
- two-sided lighting: the mean brightness of the back-facing vertices (back colours);
- what changed since the last description (the caller names the controls moved).
One pass over the vertices: O(n), a few ms for 100k vertices.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

LUMA = np.array([0.2126, 0.7152, 0.0722])
ROWS = ("upper", "middle", "lower")
COLS = ("left", "centre", "right")
MIN_CELL = 3                    # a grid cell needs this many vertices to count
SAME = 0.02                     # mean brightness moved by less: "about the same"
TIE = 0.005                     # grid cells this close to the brightest / darkest: named too


@dataclass
class Facts:
    mesh: str
    n_vertices: int
    lighting: bool
    lights: list                 # [(i, "directional" | "positional" | "spot")]
    term: str                    # the term view shown ("" = the lit colour)
    n_facing: int
    mean: float                  # mean brightness of the facing vertices, 0..1
    bright_cell: str = ""        # the grid cell(s) within TIE of the brightest mean
    bright_cell_mean: float = 0.0
    dark_cell: str = ""
    dark_cell_mean: float = 0.0
    brightest: tuple = ()        # (vertex, (r, g, b) in 0..1)
    darkest: tuple = ()
    cells: dict = field(default_factory=dict)   # {"upper left": mean, ...}
    back_mean: float | None = None   # two-sided: mean brightness of the back-facing vertices


def cell_name(r: int, c: int) -> str:
    return "centre" if (r, c) == (1, 1) else f"{ROWS[r]} {COLS[c]}".replace("middle ", "")


def light_kinds(state) -> list:
    out = []
    for i, L in state.enabled_lights():
        kind = "directional" if L.position[3] == 0.0 else (
            "positional" if L.spot_cutoff == 180.0 else "spot")
        out.append((i, kind))
    return out


def facts(mesh, scene, view, front, back=None, two_side=False, term="", eye=None) -> Facts:
    """The Facts of `mesh` drawn with uint8 RGB `front` (and `back` on back-facing
    vertices when `two_side`) for `scene` seen with view matrix `view`. `eye`: the
    eye-space (points, normals) for that view if the caller has them (the shading's)."""
    p, n = eye if eye is not None else scene.eye_geometry(mesh.points, mesh.normals, view)
    facing = _dot_rows(n, -p) > 0
    ahead = p[:, 2] < 0                          # in front of the eye
    seen = facing & ahead
    st = scene.state
    f = Facts(mesh=mesh.name, n_vertices=int(mesh.n_vertices), lighting=bool(st.lighting),
              lights=light_kinds(st) if st.lighting else [], term=term or "",
              n_facing=int(seen.sum()), mean=0.0)
    inside = ~facing & ahead
    if two_side and back is not None and inside.any():    # back faces: the back colours
        f.back_mean = float(_luma(back)[inside].mean())
    if not seen.any():
        return f
    idx = np.nonzero(seen)[0]
    front = np.asarray(front)
    y = _luma(front)[idx]
    f.mean = float(y.mean())
    hi, lo = int(idx[np.argmax(y)]), int(idx[np.argmin(y)])
    f.brightest = (hi, tuple(round(float(v) / 255.0, 2) for v in front[hi]))
    f.darkest = (lo, tuple(round(float(v) / 255.0, 2) for v in front[lo]))
    z = -np.asarray(p[idx, 2], dtype=np.float64)
    sx, sy = p[idx, 0] / z, p[idx, 1] / z                      # perspective screen position
    cell = 3 * (2 - _third(sy)) + _third(sx)                    # screen y grows upwards
    count = np.bincount(cell, minlength=9)
    total = np.bincount(cell, weights=y, minlength=9)
    cells = {cell_name(r, k): float(total[3 * r + k] / count[3 * r + k])
             for r in range(3) for k in range(3) if count[3 * r + k] >= MIN_CELL}
    f.cells = cells
    if cells:
        hi_m, lo_m = max(cells.values()), min(cells.values())
        f.bright_cell = _names([k for k, m in cells.items() if m >= hi_m - TIE])
        f.dark_cell = _names([k for k, m in cells.items() if m <= lo_m + TIE])
        f.bright_cell_mean, f.dark_cell_mean = hi_m, lo_m
    return f


def _dot_rows(a, b):
    """Row-wise a · b (float32 rows: cheaper than np.einsum's strided loop)."""
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def _luma(u8):
    """Rec. 709 luma of every uint8 RGB row, 0..1 (float64; a masked (N, 3) array costs
    more than this whole pass, and the product 8x less than three column passes)."""
    return (np.asarray(u8).astype(np.float64) @ LUMA) / 255.0


def _names(cells) -> str:
    """"upper left", "upper left and left", "upper left, left and lower left"."""
    return cells[0] if len(cells) == 1 else ", ".join(cells[:-1]) + " and " + cells[-1]


def _third(v):
    lo, hi = float(v.min()), float(v.max())
    if not hi > lo:
        return np.ones(len(v), dtype=int)
    return np.minimum((3 * (v - lo) / (hi - lo)).astype(int), 2)


def pct(x: float) -> str:
    return f"{100 * x:.0f}%"


def rgb(c) -> str:
    return ", ".join(f"{v:.2f}" for v in c)


def text(f: Facts) -> str:
    """The description of Facts `f` in sentences."""
    lights = ("no light is on" if not f.lights else
              "lit by " + ", ".join(f"light {i} ({k})" for i, k in f.lights))
    out = [f"{f.mesh}, {f.n_vertices:,} vertices, "
           + ("lighting off: every vertex has the current colour" if not f.lighting else lights)
           + (f"; showing the term {f.term}" if f.term else "") + "."]
    if not f.n_facing:
        out.append("No part of the mesh faces the camera.")
        return " ".join(out)
    out.append(f"Facing you: {f.n_facing:,} vertices, mean brightness {pct(f.mean)}.")
    if f.bright_cell and f.bright_cell != f.dark_cell:
        out.append(f"Brightest region: {f.bright_cell} ({pct(f.bright_cell_mean)}); "
                   f"darkest region: {f.dark_cell} ({pct(f.dark_cell_mean)}).")
    else:
        out.append("Evenly bright.")
    out.append(f"Brightest vertex {f.brightest[0]}: colour {rgb(f.brightest[1])}; "
               f"darkest vertex {f.darkest[0]}: colour {rgb(f.darkest[1])}.")
    if f.back_mean is not None:
        out.append(f"Back faces (two-sided, where you see inside): mean brightness "
                   f"{pct(f.back_mean)}.")
    return " ".join(out)


def summary(f: Facts) -> str:
    """One sentence for the live region: the brightness where it changed most."""
    if not f.n_facing:
        return "No part of the mesh faces the camera."
    where = (f"; brightest region {f.bright_cell}, darkest {f.dark_cell}"
             if f.bright_cell and f.bright_cell != f.dark_cell else "")
    return f"Now: mean brightness {pct(f.mean)}{where}."


def changes(old: Facts | None, new: Facts, moved=()) -> str:
    """What changed from `old` to `new`, starting with the controls `moved`
    ([(name, value)]); "" when nothing did."""
    said = [f"{name} {_value(v)}" for name, v in moved]
    if old is not None:
        if (old.mesh, old.n_vertices) != (new.mesh, new.n_vertices):
            said.append(f"mesh now {new.mesh}")
        if old.lights != new.lights or old.lighting != new.lighting:
            said.append("lights now " + (", ".join(str(i) for i, _ in new.lights) or "none")
                        if new.lighting else "lighting off")
        d = new.mean - old.mean
        if abs(d) >= SAME:
            said.append(f"{'brighter' if d > 0 else 'darker'} overall "
                        f"({pct(old.mean)} to {pct(new.mean)})")
        if new.bright_cell and old.bright_cell and new.bright_cell != old.bright_cell:
            said.append(f"brightest region moved from {old.bright_cell} to {new.bright_cell}")
    return ("Changed: " + "; ".join(said) + ".") if said else ""


def _value(v) -> str:
    if isinstance(v, bool):
        return "on" if v else "off"
    if isinstance(v, float):
        return f"now {v:.4g}"
    return f"now {v}"
