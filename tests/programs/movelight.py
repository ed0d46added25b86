"""movelight.py -- lightlab's own test program, the PyOpenGL twin of movelight.c: a
point light carried round the y axis by glRotated after gluLookAt, with an unlit
marker drawn where it sits and a sphere lit by it. ANGLE is fixed at 30 degrees (where
a click would have turned it), so the light's eye-space position is
(2 sin 30, 1.5, 2 cos 30 - 6, 1). Module-level GLUT calls, no main guard."""
import sys

from OpenGL.GL import *
from OpenGL.GLU import *
from OpenGL.GLUT import *

ANGLE = 30
LAMP_AT = (0.0, 1.5, 2.0, 1.0)


def init():
    glClearColor(0.0, 0.0, 0.0, 1.0)
    glShadeModel(GL_SMOOTH)
    glEnable(GL_DEPTH_TEST)
    glEnable(GL_LIGHT0)
    glEnable(GL_LIGHTING)


def place_lamp():
    glRotated(ANGLE, 0.0, 1.0, 0.0)
    glLightfv(GL_LIGHT0, GL_POSITION, LAMP_AT)
    glTranslated(LAMP_AT[0], LAMP_AT[1], LAMP_AT[2])
    glDisable(GL_LIGHTING)
    glColor3f(1.0, 0.9, 0.2)
    glutWireSphere(0.08, 8, 6)
    glEnable(GL_LIGHTING)


def display():
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glPushMatrix()
    gluLookAt(0.0, 0.0, 6.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)
    glPushMatrix()
    place_lamp()
    glPopMatrix()
    glutSolidSphere(1.0, 24, 16)
    glPopMatrix()
    glFlush()


def reshape(w, h):
    glViewport(0, 0, w, h)
    glMatrixMode(GL_PROJECTION)
    glLoadIdentity()
    gluPerspective(45.0, w / h, 0.5, 25.0)
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()


def on_click(button, state, x, y):
    global ANGLE
    if state == GLUT_DOWN:
        ANGLE = (ANGLE + (15 if button == GLUT_LEFT_BUTTON else 345)) % 360
        glutPostRedisplay()


glutInit(sys.argv)
glutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH)
glutInitWindowSize(512, 384)
glutCreateWindow(b"orbiting light")
init()
glutReshapeFunc(reshape)
glutDisplayFunc(display)
glutMouseFunc(on_click)
glutMainLoop()
