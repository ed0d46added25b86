"""The browser-drawn view in the page: vue-vtk-js components bound to trame state.

State (written by serve.py from browser_view.BrowserView): `lab_mesh` (points, triangles
and the colours then; once per mesh), `lab_front` / `lab_back` (uint8 RGB per vertex:
applied by lightlab-view.js straight to the vtk.js arrays, not through the template, so a
colour change re-renders nothing of the page), `lab_two_side`,
`lab_scale`, `lab_gizmos` (light spheres), `lab_arrows` (the probe's arrows),
`lab_camera` (the camera the server set), `lab_context` / `lab_context_front` /
`lab_context_back` (a run program's other draw calls, `lightlab run --serve`).
lightlab-view.js does the camera, the clicks and the gizmo drags. Everything the page loads comes from lightlab itself (offline).
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

from trame.widgets import html, vtk as vtk_widgets

from lightlab.app.view.plotter import BACKGROUND, GIZMO_RADIUS
from lightlab.state import MAX_LIGHTS

STATIC = Path(str(resources.files("lightlab.app.view") / "static"))   # package data (pyproject)
SCRIPT = "__lightlab/lightlab-view.js"
LINKS_SCRIPT = "__lightlab/lightlab-links.js"       # links and demos (app/links_ui.py)
FALLBACK_SCRIPT = "__lightlab/lightlab-fallback.js" # no WebGL: the server's pictures (fallback.py)
# VTK's trackball camera: left rotates, shift+left pans, ctrl+left rolls,
# ctrl+shift+left and the right button zoom, the middle button pans, the wheel zooms.
INTERACTION = [{"button": 1, "action": "Rotate"}, {"button": 2, "action": "Pan"},
               {"button": 3, "action": "Zoom", "scrollEnabled": True},
               {"button": 1, "action": "Pan", "shift": True},
               {"button": 1, "action": "Roll", "control": True},
               {"button": 1, "action": "Zoom", "control": True, "shift": True},
               {"button": 1, "action": "Pan", "alt": True}]
UNLIT = "lighting: false, interpolation: 1, ambient: 0, diffuse: 1"
NO_WEBGL = ("This browser cannot draw WebGL: the server draws the view's pictures instead "
            "(slower; dragging does not turn the model, the view's keys do). A lab drawn by "
            "the server from the start: lightlab serve --server-render.")


def module() -> dict:
    """The trame module serving lightlab-view.js (also used by the classroom launcher)."""
    return {"serve": {"__lightlab": str(STATIC)}, "scripts": [SCRIPT, LINKS_SCRIPT, FALLBACK_SCRIPT]}


def stable(key, literal):
    """A template prop expression whose object stays the same while its contents do
    (lightlab-view.js `stable`: a layout re-render must not re-render the view)."""
    return (f"utils.lightlab.stable({key!r}, {literal})",)


def _mesh(face):
    """One of the two representations of the mesh (same points, own colours)."""
    culling = "backfaceCulling: lab_two_side" if face == "front" else "frontfaceCulling: true"
    visible = "true" if face == "front" else "lab_two_side"
    with vtk_widgets.VtkGeometryRepresentation(
            id=f"mesh-{face}", v_if="lab_mesh",
            actor=stable(f"{face}-actor", f"{{scale: lab_scale, visibility: {visible}, pickable: false}}"),
            mapper=stable("unlit-mapper", "{scalarVisibility: true, colorMode: 0}"),
            property=stable(f"{face}-property", f"{{{UNLIT}, {culling}}}")):
        with vtk_widgets.VtkPolyData(f"lab_{face}_poly",
                                     points=("utils.lightlab.f32(lab_mesh.points)",),
                                     polys=("utils.lightlab.u32(lab_mesh.polys)",)):
            with vtk_widgets.VtkPointData():
                vtk_widgets.VtkDataArray(registration="setScalars", name=f"{face}_rgb",
                                         type="Uint8Array", number_of_components=("3",),
                                         values=(f"utils.lightlab.u8(lab_mesh.{face})",))


def _context(face):
    """The other draw calls of a run program (`lightlab run --serve`, program_panel.py):
    front faces with their front colours, back faces with their back colours."""
    culling = "backfaceCulling: true" if face == "front" else "frontfaceCulling: true"
    colors = ("lab_context_front" if face == "front"
              else "(lab_context_back || lab_context_front)")
    with vtk_widgets.VtkGeometryRepresentation(
            id=f"context-{face}", v_if="lab_context && lab_context_front && program_show_context",
            actor=stable("unpickable", "{pickable: false}"),
            mapper=stable("unlit-mapper", "{scalarVisibility: true, colorMode: 0}"),
            property=stable(f"context-{face}-property", f"{{{UNLIT}, {culling}}}")):
        with vtk_widgets.VtkPolyData(f"lab_context_{face}_poly",
                                     points=("utils.lightlab.f32(lab_context.points)",),
                                     polys=("utils.lightlab.u32(lab_context.polys)",)):
            with vtk_widgets.VtkPointData():
                vtk_widgets.VtkDataArray(registration="setScalars", name=f"context_{face}_rgb",
                                         type="Uint8Array", number_of_components=("3",),
                                         values=(f"utils.lightlab.u8({colors})",))


def view(server):
    """The VtkView with the mesh, the light spheres and the probe's arrows."""
    server.state.lab_gizmo_radius = GIZMO_RADIUS
    for key in ("lab_context", "lab_context_front", "lab_context_back"):
        server.state.setdefault(key, None)
    server.state.setdefault("program_show_context", False)
    html.Div(NO_WEBGL, v_if="utils.lightlab && !utils.lightlab.webgl", id="lightlab-no-webgl",
             style="position: absolute; top: 0; left: 0; right: 0; padding: 6px 12px; z-index: 2;"
                   " color: #eee; background: rgba(0, 0, 0, 0.65); font: 14px/1.4 sans-serif;")
    with vtk_widgets.VtkView(ref="view", background=("lab_background", list(BACKGROUND)),
                             interactor_settings=("lab_interaction", INTERACTION),
                             interactor_events=("lab_events", [])) as v:
        _mesh("front")
        _mesh("back")
        for face in ("front", "back"):
            _context(face)
        for i in range(MAX_LIGHTS):
            g = f"lab_gizmos[{i}]"
            with vtk_widgets.VtkGeometryRepresentation(
                    id=f"gizmo-{i}", v_if=f"lab_gizmos && {g}",
                    actor=stable(f"gizmo-{i}-actor", f"{{position: {g}.c, pickable: false}}"),
                    property=stable(f"gizmo-{i}-property",
                                    f"{{color: {g}.rgb, ambient: 0.6, diffuse: 0.4}}")):
                vtk_widgets.VtkAlgorithm(vtk_class="vtkSphereSource",
                                         state=stable("gizmo-sphere", "{radius: lab_gizmo_radius, "
                                                      "thetaResolution: 16, phiResolution: 8}"))
        with vtk_widgets.VtkGeometryRepresentation(id="probe-arrows", v_if="lab_arrows",
                                                   actor=stable("unpickable", "{pickable: false}"),
                                                   property=stable("arrows-property", f"{{{UNLIT}}}")):
            with vtk_widgets.VtkPolyData("lab_arrows_poly",
                                         points=("utils.lightlab.f32(lab_arrows.points)",),
                                         polys=("utils.lightlab.u32(lab_arrows.polys)",)):
                with vtk_widgets.VtkPointData():
                    vtk_widgets.VtkDataArray(registration="setScalars", name="arrow_rgb",
                                             type="Uint8Array", number_of_components=("3",),
                                             values=("utils.lightlab.u8(lab_arrows.colors)",))
    return v
