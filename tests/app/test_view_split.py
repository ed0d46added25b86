"""Two-sided lighting hands each actor only the triangles facing its way
(LabView._split_by_facing). That must change no pixel: compare against the same view
with both actors holding every triangle (GPU culling alone deciding), for open, closed
and non-orientable meshes and cameras all around."""
import numpy as np
import pytest

pytest.importorskip("pyvista")

from lightlab.app import render, scenes
from lightlab.app.scene_model import orbit
from lightlab.app.view import LabView

CAMERAS = [(0, 0), (70, 20), (150, -35), (230, 60), (300, -80)]


def _shot(scene, split, monkeypatch):
    with monkeypatch.context() as m:
        if not split:
            m.setattr(LabView, "_split_by_facing", lambda self, two, key: None)
        return render.render_scene(scene, size=(240, 180))


@pytest.mark.parametrize("mesh", ["open_cylinder", "mobius", "teapot", "torus"])
def test_split_by_facing_changes_no_pixel(mesh, monkeypatch):
    base = scenes.build("two-side")
    assert base.state.model.two_side
    base.mesh, base.resolution = mesh, 24
    for az, el in CAMERAS:
        sc = base.copy()
        sc.camera = orbit(sc.camera, az, el)
        a, b = _shot(sc, True, monkeypatch), _shot(sc, False, monkeypatch)
        assert (a != 0).any()
        diff = np.abs(a.astype(int) - b.astype(int)).max(axis=2)
        assert int((diff > 0).sum()) == 0, (mesh, az, el, int((diff > 0).sum()))


def test_split_follows_the_camera_and_one_sided_keeps_all():
    from lightlab.app import meshes
    sc = scenes.build("two-side")
    sc.mesh, sc.resolution = "sphere", 24
    view = LabView(meshes.builtin("sphere", 24), size=(200, 150))
    try:
        view.set_camera(sc.camera)
        view.update(sc)
        front, back = view._polys
        n = view.mesh.n_triangles
        # seen from outside, less than half of a sphere faces the eye; every triangle is
        # in at least one actor
        assert 0 < front.n_cells < n / 2 < back.n_cells and front.n_cells + back.n_cells >= n
        first = front.n_cells
        sc2 = sc.copy()
        sc2.camera = orbit(sc.camera, 0, 0, 12.0)       # farther: nearer half the sphere
        view.set_camera(sc2.camera)
        view.update_facing(sc2, view.view_matrix())
        assert view._polys[0].n_cells > first
        one = sc.copy()
        one.state.model.two_side = False
        view.update(one)
        assert view._polys[0].n_cells == n
    finally:
        view.close()


def test_picking_maps_split_cells_back_to_mesh_triangles():
    """The probe's picker reports a cell of whichever actor it hit; with the split that
    is an index into that actor's subset, mapped back to the mesh triangle under the
    pixel (the picked point lies on that triangle, front and back actors alike)."""
    from vtkmodules.vtkRenderingCore import vtkCellPicker

    from lightlab.app import meshes
    from lightlab.app.probe_view import pick
    sc = scenes.build("two-side")
    sc.mesh, sc.resolution = "open_cylinder", 24
    mesh = meshes.builtin("open_cylinder", 24)
    view = LabView(mesh, size=(200, 150))
    try:
        view.set_camera(orbit(sc.camera, 30, 35))
        view.update(sc)
        view.plotter.render()
        seen = set()
        for x in range(20, 200, 12):
            for y in range(15, 150, 12):
                got = pick(view, mesh, sc.scale, x, y)
                if got is None:
                    continue
                vertex, tri = got
                assert vertex in mesh.triangles[tri]
                picker = vtkCellPicker()
                picker.SetTolerance(0.0005)
                picker.Pick(float(x), float(y), 0.0, view.renderer)
                seen.add(view._actors.index(picker.GetActor()))
                P = np.asarray(mesh.points[mesh.triangles[tri]], float) * np.asarray(sc.scale)
                nrm = np.cross(P[1] - P[0], P[2] - P[0])
                hit = np.asarray(picker.GetPickPosition())
                assert abs(np.dot(hit - P[0], nrm / np.linalg.norm(nrm))) < 1e-3, (x, y, tri)
        assert seen == {0, 1}                  # outside (front) and inside (back) both hit
    finally:
        view.close()
