"""`lightlab run`: a PyOpenGL program run on lightlab through the import hook."""
import json
import sys
from pathlib import Path

import pytest

from lightlab.cli import main
from lightlab.gl.code import read_code
from lightlab.gl.runner import ProgramError, run_program
from lightlab.state import LightingState

PROGRAMS = Path(__file__).parent / "programs"


def test_state_out_has_one_state_per_draw_call(tmp_path, capsys):
    out = tmp_path / "teapots.json"
    assert main(["run", str(PROGRAMS / "teapots.py"), "--state-out", str(out)]) == 0
    d = json.loads(out.read_text())
    assert len(d["states"]) == len(d["draws"]) == 24
    states = [LightingState.from_dict(s) for s in d["states"]]          # valid states
    assert states[0].front.shininess == pytest.approx(76.8)
    assert d["draws"][0]["name"] == "glutSolidTeapot" and d["draws"][0]["front_face"] == "cw"
    assert d["window_size"] == [500, 600] and "glutCreateWindow" in d["ignored"]
    text = capsys.readouterr().out
    assert "24 draw calls" in text and "ignored: glutInit" in text


def test_run_and_paste_agree():
    for name in ("teapots.py", "movelight.py", "light.py"):
        ran = run_program(PROGRAMS / name).draws
        pasted = read_code((PROGRAMS / name).read_text()).draws
        assert [d.state.to_dict() for d in ran] == [d.state.to_dict() for d in pasted]
        assert [d.line for d in ran] == [d.line for d in pasted]


def test_the_real_opengl_modules_come_back():
    before = {k: v for k, v in sys.modules.items() if k.startswith("OpenGL")}
    run_program(PROGRAMS / "light.py")
    after = {k: v for k, v in sys.modules.items() if k.startswith("OpenGL")}
    assert after == before


def test_a_program_that_raises(tmp_path, capsys):
    prog = tmp_path / "bad.py"
    prog.write_text("from OpenGL.GL import *\nglEnable(GL_LIGHTING)\n\n"
                    "def display():\n    glLightfv(GL_LIGHT0, GL_POSITION, [1, 2])\n"
                    "display()\nraise RuntimeError('student bug')\n")
    out = tmp_path / "s.json"
    assert main(["run", str(prog), "--state-out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "line 5, in display" in err and "position needs 4 values, got 2" in err
    assert "nothing was written" in err
    prog.write_text("from OpenGL.GLUT import *\nglutSolidTeapot(1.0)\nraise RuntimeError('bug')\n")
    assert main(["run", str(prog), "--state-out", str(out)]) == 1
    assert "line 3" in capsys.readouterr().err
    assert not out.exists() and not list(tmp_path.glob(".lightlab-*"))
    with pytest.raises(ProgramError, match="OpenGL.GL.shaders"):
        prog.write_text("import OpenGL.GL.shaders\n")
        run_program(prog)


def test_gl_errors_are_reported_with_their_line(tmp_path, capsys):
    prog = tmp_path / "enum.py"
    prog.write_text("from OpenGL.GL import *\nfrom OpenGL.GLUT import *\n"
                    "glShadeModel(GL_LIGHT0)\nglutSolidSphere(1.0, 8, 8)\n")
    assert main(["run", str(prog)]) == 0
    assert "line 3: glShadeModel set GL_INVALID_ENUM" in capsys.readouterr().out


def test_render_writes_a_png(tmp_path):
    import numpy as np
    from PIL import Image
    out = tmp_path / "light.png"
    assert main(["run", str(PROGRAMS / "light.py"), "--render", str(out), "--size", "160x160"]) == 0
    img = np.asarray(Image.open(out))
    assert img.shape == (160, 160, 3)
    assert tuple(img[2, 2]) == (26, 26, 51)                  # glClearColor(0.1, 0.1, 0.2)
    assert img[80, 80].mean() > 60                           # the lit sphere in the middle
