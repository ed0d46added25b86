"""No alarming output without a display: lightlab picks VTK's EGL window itself."""
import os
import subprocess
import sys

import pytest

PROBE = ("import os, sys, lightlab; "
         "print(os.environ.get('VTK_DEFAULT_OPENGL_WINDOW', '-')); "
         "print(sorted({m.split('.')[0] for m in sys.modules} & {'vtk', 'vtkmodules', 'pyvista', 'trame'}))")


def _run(code, **env_changes):
    env = {k: v for k, v in os.environ.items()
           if k not in ("DISPLAY", "WAYLAND_DISPLAY", "VTK_DEFAULT_OPENGL_WINDOW")}
    env.update(env_changes)
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                          timeout=120)


@pytest.mark.skipif(sys.platform in ("darwin", "win32"), reason="these always have a display")
def test_import_picks_egl_without_display_and_stays_vtk_free():
    out = _run(PROBE)
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines() == ["vtkEGLRenderWindow", "[]"]


def test_a_users_choice_and_a_display_are_left_alone():
    assert _run(PROBE, VTK_DEFAULT_OPENGL_WINDOW="vtkOSOpenGLRenderWindow").stdout.splitlines()[0] \
        == "vtkOSOpenGLRenderWindow"
    assert _run(PROBE, DISPLAY=":0").stdout.splitlines()[0] == "-"


def test_render_without_display_prints_no_vtk_warning(tmp_path):
    pytest.importorskip("pyvista")
    out_png = tmp_path / "x.png"
    out = _run("import sys; from lightlab.cli import main; "
               f"sys.exit(main(['render', '--size', '64x48', '--out', {str(out_png)!r}]))")
    assert out.returncode == 0, out.stderr
    assert out_png.stat().st_size > 0
    assert "bad X server" not in out.stderr and "WARN" not in out.stderr, out.stderr
