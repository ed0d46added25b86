"""Generate lightlab/gl/names.py from PyOpenGL's tables: python tests/gen_gl_names.py (output committed)."""
import os
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
from OpenGL.raw.GL.VERSION import GL_1_0, GL_1_1, GL_1_2, GL_1_3
import OpenGL.raw.GLU as GLU
import OpenGL.GLUT as GLUT
consts, funcs = {}, set()
for m in (GL_1_0, GL_1_1, GL_1_2, GL_1_3):
    for k, v in vars(m).items():
        if k.startswith("GL_") and isinstance(v, int):
            consts[k] = int(v)
        elif k.startswith("gl") and callable(v):
            funcs.add(k)
for k, v in vars(GLU).items():
    if k.startswith("GLU_") and isinstance(v, int):
        consts[k] = int(v)
glu = sorted(k for k, v in vars(GLU).items() if k.startswith("glu") and callable(v))
glut = sorted(k for k, v in vars(GLUT).items() if k.startswith("glut") and callable(v))
for k, v in vars(GLUT).items():
    if k.startswith("GLUT_") and isinstance(v, int) and not isinstance(v, bool):
        consts[k] = int(v)
def wrap(names):
    out, line = [], "   "
    for n in names:
        s = f' "{n}",'
        if len(line) + len(s) > 99:
            out.append(line); line = "   "
        line += s
    out.append(line)
    return "\n".join(out)
OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "lightlab", "gl", "names.py")
with open(OUT, "w") as f:
    f.write('"""Every GL 1.0-1.3, GLU and GLUT function name and enumerant, for reading real programs.\n\n'
            'Generated from PyOpenGL 3.1.10 (OpenGL.raw.GL.VERSION.GL_1_0..GL_1_3, OpenGL.raw.GLU,\n'
            'OpenGL.GLUT) by tests/gen_gl_names.py; the values are those of gl.h / glu.h / freeglut.h.\n'
            'Only names: lightlab models the lighting ones (lightlab.gl.context) and lists the rest\n'
            'as ignored when a program calls them.\n"""\n\n')
    f.write("GL_FUNCTIONS = frozenset((\n" + wrap(sorted(funcs)) + "\n))\n\n")
    f.write("GLU_FUNCTIONS = frozenset((\n" + wrap(glu) + "\n))\n\n")
    f.write("GLUT_FUNCTIONS = frozenset((\n" + wrap(glut) + "\n))\n\n")
    f.write("ENUMS = {\n")
    for k in sorted(consts):
        f.write(f"    {k!r}: 0x{consts[k]:04X},\n")
    f.write("}\n")
print(len(consts), len(funcs), len(glu), len(glut))
