"""ctypes_lights.py (lightlab's own test program): the PyOpenGL idioms of its demo
collection -- ctypes arrays (GLfloat_4, GLfloat * 4), OpenGL.constants, a numpy
material, glGenTextures, and the program's own argument in sys.argv."""
import sys

import numpy as np
from OpenGL.constants import GLfloat
from OpenGL.GL import *
from OpenGL.GLU import *
from OpenGL.GLUT import *

SHINY = len(sys.argv) > 1 and sys.argv[1] == "shiny"


def init():
    glLightfv(GL_LIGHT0, GL_POSITION, GLfloat_4(1.0, 2.0, 3.0, 0.0))
    glLightfv(GL_LIGHT0, GL_DIFFUSE, (GLfloat * 4)(0.9, 0.8, 0.7, 1.0))
    glLightf(GL_LIGHT0, GL_LINEAR_ATTENUATION, GLfloat(0.5))
    glMaterialfv(GL_FRONT, GL_SPECULAR, np.array([0.5, 0.5, 0.5, 1.0], "f"))
    glMaterialf(GL_FRONT, GL_SHININESS, 100.0 if SHINY else 10.0)
    texture = glGenTextures(1)
    glBindTexture(GL_TEXTURE_2D, texture)
    glEnable(GL_LIGHTING)
    glEnable(GL_LIGHT0)


def reshape(w, h):
    glViewport(0, 0, w, h)
    glMatrixMode(GL_PROJECTION)
    glLoadIdentity()
    gluPerspective(40.0, w / float(h), 1.0, 20.0)
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()
    gluLookAt(0.0, 1.0, 6.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0)


def display():
    glPushMatrix()
    glRotated(-90.0, 1.0, 0.0, 0.0)
    glutSolidCone(1.0, 2.0, 24, 6)
    glPopMatrix()
    glTranslated(0.0, -1.0, 0.0)
    glutSolidCube(0.5)


glutInit(sys.argv)
glutInitWindowSize(320, 240)
glutCreateWindow(b"ctypes_lights")
init()
glutDisplayFunc(display)
glutReshapeFunc(reshape)
glutMainLoop()
