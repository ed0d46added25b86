"""light.py: the OpenGL Programming Guide's light.c in PyOpenGL, with a flat-shaded,
two-sided immediate-mode quad strip beside the sphere."""
import sys

from OpenGL.GL import *
from OpenGL.GLU import *
from OpenGL.GLUT import *


def init():
    mat_specular = [1.0, 1.0, 1.0, 1.0]
    mat_shininess = [50.0]
    light_position = [1.0, 1.0, 1.0, 0.0]
    glClearColor(0.1, 0.1, 0.2, 0.0)
    glShadeModel(GL_FLAT)
    glMaterialfv(GL_FRONT, GL_SPECULAR, mat_specular)
    glMaterialfv(GL_FRONT, GL_SHININESS, mat_shininess)
    glMaterialfv(GL_BACK, GL_DIFFUSE, (0.2, 0.6, 0.9, 1.0))
    glLightfv(GL_LIGHT0, GL_POSITION, light_position)
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE)
    glEnable(GL_LIGHTING)
    glEnable(GL_LIGHT0)
    glEnable(GL_DEPTH_TEST)


def display():
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glutSolidSphere(1.0, 20, 16)
    glPushMatrix()
    glTranslatef(0.0, -1.2, 0.0)
    glRotatef(-60.0, 1.0, 0.0, 0.0)
    glBegin(GL_TRIANGLES)
    glNormal3f(0.0, 0.0, 1.0)
    glVertex3f(-1.0, -0.3, 0.0)
    glVertex3f(1.0, -0.3, 0.0)
    glNormal3f(0.3, 0.3, 0.9)
    glVertex3f(0.0, 0.5, 0.0)
    glEnd()
    glPopMatrix()
    glFlush()


def reshape(w, h):
    glViewport(0, 0, w, h)
    glMatrixMode(GL_PROJECTION)
    glLoadIdentity()
    if w <= h:
        glOrtho(-1.5, 1.5, -1.5 * h / w, 1.5 * h / w, -10.0, 10.0)
    else:
        glOrtho(-1.5 * w / h, 1.5 * w / h, -1.5, 1.5, -10.0, 10.0)
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()


if __name__ == "__main__":
    glutInit(sys.argv)
    glutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH)
    glutInitWindowSize(500, 500)
    glutCreateWindow(b"light")
    init()
    glutDisplayFunc(display)
    glutReshapeFunc(reshape)
    glutMainLoop()
