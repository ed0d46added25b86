"""light.py -- lightlab's own test program: flat shading and two-sided lighting in
PyOpenGL. A coarse sphere (few slices, so the flat facets show) sits above a tilted
fan of two triangles whose back face is turned towards the viewer; GL_BACK has its own
diffuse colour. Exercised by `lightlab run` and the reader alike: glShadeModel(GL_FLAT),
glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE), per-vertex glNormal3f inside
glBegin/glEnd, glRotatef/glTranslatef under push/pop, and the main guard."""
import sys

from OpenGL.GL import *
from OpenGL.GLU import *
from OpenGL.GLUT import *

FRONT_SPECULAR = [0.8, 0.8, 0.8, 1.0]
BACK_DIFFUSE = (0.9, 0.5, 0.1, 1.0)
LAMP = [-1.0, 1.0, 2.0, 0.0]


def init():
    glClearColor(0.0, 0.2, 0.4, 1.0)
    glShadeModel(GL_FLAT)
    glMaterialfv(GL_FRONT, GL_SPECULAR, FRONT_SPECULAR)
    glMaterialf(GL_FRONT, GL_SHININESS, 30.0)
    glMaterialfv(GL_BACK, GL_DIFFUSE, BACK_DIFFUSE)
    glLightfv(GL_LIGHT0, GL_POSITION, LAMP)
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE)
    glEnable(GL_LIGHT0)
    glEnable(GL_LIGHTING)
    glEnable(GL_DEPTH_TEST)


def fan():
    """Two triangles sharing an edge, wound so the +z side is the front."""
    glBegin(GL_TRIANGLES)
    glNormal3f(0.0, 0.0, 1.0)
    glVertex3f(-1.2, 0.0, 0.0)
    glVertex3f(0.0, -0.4, 0.0)
    glVertex3f(0.0, 0.4, 0.0)
    glNormal3f(0.2, -0.2, 0.95)
    glVertex3f(0.0, -0.4, 0.0)
    glVertex3f(1.2, 0.0, 0.0)
    glVertex3f(0.0, 0.4, 0.0)
    glEnd()


def display():
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)
    glutSolidSphere(0.9, 12, 8)
    glPushMatrix()
    glTranslatef(0.0, -1.3, 0.2)
    glRotatef(110.0, 1.0, 0.0, 0.0)
    fan()
    glPopMatrix()
    glFlush()


def reshape(w, h):
    glViewport(0, 0, w, h)
    glMatrixMode(GL_PROJECTION)
    glLoadIdentity()
    aspect = w / h
    if aspect >= 1.0:
        glOrtho(-1.6 * aspect, 1.6 * aspect, -1.6, 1.6, -5.0, 5.0)
    else:
        glOrtho(-1.6, 1.6, -1.6 / aspect, 1.6 / aspect, -5.0, 5.0)
    glMatrixMode(GL_MODELVIEW)
    glLoadIdentity()


if __name__ == "__main__":
    glutInit(sys.argv)
    glutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH)
    glutInitWindowSize(420, 420)
    glutCreateWindow(b"flat and two-sided")
    init()
    glutReshapeFunc(reshape)
    glutDisplayFunc(display)
    glutMainLoop()
