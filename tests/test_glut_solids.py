"""GLUT's solids and GLU's quadrics as meshes (lightlab.geometry.glut_solids): their sizes,
axes and facing as GLUT / GLU draw them; volumes against the closed forms."""
import math

import numpy as np
import pytest

from lightlab.geometry import glut_solids as S
from lightlab.geometry.glut import glut_mesh
from lightlab.gl.program import GLU_SOLIDS, GLUT_SOLIDS

PHI = (1 + math.sqrt(5)) / 2


def facing(m):
    """Per triangle: the winding's normal (unnormalised) and the mean vertex normal."""
    t = m.points[m.triangles]
    return np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), m.normals[m.triangles].mean(axis=1)


def volume(m):
    t = m.points[m.triangles]
    return np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6.0


def check_surface(m, interior=None):
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-12)
    w, n = facing(m)
    assert (np.einsum("ij,ij->i", w, n) > 0).all(), m.name      # CCW seen from outside
    if interior is not None:                                     # convex: normals outward
        centres = m.points[m.triangles].mean(axis=1)
        assert (np.einsum("ij,ij->i", centres - interior, n) > 0).all(), m.name


def test_sphere_poles_on_z_and_its_volume():
    m = S.sphere(2.0, 20, 10)
    check_surface(m, np.zeros(3))
    np.testing.assert_allclose(np.linalg.norm(m.points, axis=1), 2.0)
    np.testing.assert_allclose(m.normals, m.points / 2.0, atol=1e-12)
    assert m.points[:, 2].max() == pytest.approx(2.0)            # a vertex at each pole
    assert m.points[:, 2].min() == pytest.approx(-2.0)
    fine = S.sphere(1.0, 200, 100)
    assert volume(fine) == pytest.approx(4 / 3 * math.pi, rel=1e-3)


def test_cone_base_at_zero_apex_at_height():
    base, h, n = 1.0, 2.0, 16
    m = S.cone(base, h, n, 3)
    check_surface(m, np.array([0.0, 0.0, h / 4]))
    lo, hi = m.points.min(0), m.points.max(0)
    np.testing.assert_allclose([lo[2], hi[2]], [0.0, h])
    np.testing.assert_allclose([lo[0], hi[0]], [-base, base])
    side = m.normals[:, 2] > -0.5
    np.testing.assert_allclose(m.normals[side, 2], base / math.hypot(h, base))   # GLUT's slope
    polygon = n / 2 * math.sin(2 * math.pi / n) * base ** 2
    assert volume(m) == pytest.approx(polygon * h / 3, rel=1e-12)


def test_glut_cylinder_closed_glu_cylinder_open_tapered():
    r, h, n = 0.5, 3.0, 12
    m = S.cylinder(r, h, n, 4)
    check_surface(m, np.array([0.0, 0.0, h / 2]))
    np.testing.assert_allclose(m.points.min(0), [-r, -r, 0.0], atol=1e-12)   # 12 slices:
    np.testing.assert_allclose(m.points.max(0), [r, r, h], atol=1e-12)        # 0, 30, ... deg
    assert volume(m) == pytest.approx(n / 2 * math.sin(2 * math.pi / n) * r * r * h, rel=1e-12)
    glu = glut_mesh("gluCylinder", {"base": 1.0, "top": 0.0, "height": 2.0, "slices": 8,
                                    "stacks": 2})[0]
    check_surface(glu, np.array([0.0, 0.0, 0.5]))
    assert not (glu.normals[:, 2] < -0.9).any()                  # no caps in GLU
    np.testing.assert_allclose(glu.normals[:, 2], 1.0 / math.hypot(2.0, 1.0))
    np.testing.assert_allclose([glu.points[:, 2].min(), glu.points[:, 2].max()], [0.0, 2.0])


def test_torus_around_z():
    m = S.torus(0.25, 1.0, 12, 24)
    lo, hi = m.points.min(0), m.points.max(0)
    np.testing.assert_allclose([lo[2], hi[0], hi[2]], [-0.25, 1.25, 0.25])    # axis z
    check_surface(m)
    xy = m.points[:, :2]
    tube = np.hstack([xy / np.linalg.norm(xy, axis=1, keepdims=True), np.zeros((len(xy), 1))])
    np.testing.assert_allclose(m.normals, (m.points - tube) / 0.25, atol=1e-12)   # outward


def test_disks_face_plus_z_and_partial_disk_from_plus_y_clockwise():
    d = S.disk(0.5, 1.0, 16, 3)
    check_surface(d)
    assert (d.normals == [0, 0, 1]).all() and (d.points[:, 2] == 0).all()
    r = np.linalg.norm(d.points[:, :2], axis=1)
    np.testing.assert_allclose([r.min(), r.max()], [0.5, 1.0])
    p = S.partial_disk(0.0, 1.0, 8, 1, 0.0, 90.0)                # +y, clockwise to +x
    check_surface(p)
    assert (p.points[:, 0] > -1e-12).all() and (p.points[:, 1] > -1e-12).all()
    assert volume(p) == 0.0 and facing(p)[0][:, 2].sum() / 2 == pytest.approx(
        8 / 2 * math.sin(math.pi / 16), rel=1e-12)              # 8 slices of a quarter disk


@pytest.mark.parametrize("make, radius, n_faces, exact", [
    (S.tetrahedron, 1.0, 4, 8 * math.sqrt(3) / 27),
    (S.octahedron, 1.0, 8, 4 / 3),
    (S.icosahedron, 1.0, 20, 5 / 12 * (3 + math.sqrt(5)) / math.sin(2 * math.pi / 5) ** 3),
    (S.dodecahedron, math.sqrt(3), 12, (15 + 7 * math.sqrt(5)) / 4 * (2 / PHI) ** 3),
    (S.rhombic_dodecahedron, 1.0, 12, None),
])
def test_platonic_solids(make, radius, n_faces, exact):
    m = make()
    check_surface(m, np.zeros(3))
    assert len({tuple(np.round(n, 9)) for n in m.normals}) == n_faces       # flat faces
    if make is not S.rhombic_dodecahedron:
        np.testing.assert_allclose(np.linalg.norm(m.points, axis=1), radius)
    else:
        np.testing.assert_allclose(np.abs(m.points).max(0), [math.sqrt(0.5)] * 2 + [1.0])
    if exact is not None:
        assert volume(m) == pytest.approx(exact, rel=1e-12)
    assert volume(m) > 0


def test_every_solid_a_program_can_draw_has_a_mesh():
    sizes = {"size": 1.0, "radius": 1.0, "slices": 8, "stacks": 4, "inner_radius": 0.3,
             "outer_radius": 1.0, "sides": 6, "rings": 8, "base": 1.0, "height": 2.0,
             "top": 0.5, "inner": 0.2, "outer": 1.0, "loops": 2, "start": 0.0, "sweep": 180.0}
    names = [f"glut{form}{k}" for k in GLUT_SOLIDS for form in ("Solid", "Wire")]
    for name in names + list(GLU_SOLIDS):
        args = GLUT_SOLIDS.get(name.replace("glutSolid", "").replace("glutWire", ""),
                               GLU_SOLIDS.get(name))
        got = glut_mesh(name, {k: sizes[k] for k in args})
        assert got is not None and got[0].n_triangles > 0, name
    assert glut_mesh("glutSolidCone", {"base": "x", "height": 1, "slices": 3, "stacks": 1}) is None
    huge = glut_mesh("glutSolidSphere", {"radius": 1.0, "slices": 10 ** 9, "stacks": 10 ** 9})
    assert huge[0].n_vertices <= (S.MAX_DIVISIONS + 1) ** 2
