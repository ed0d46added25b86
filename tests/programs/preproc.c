/* preproc.c (lightlab's own test program): the C that real lighting programs are
 * written in beyond plain calls -- #define constants, a calling-convention macro,
 * ?:, an assignment inside a condition, zero-initialised globals, a 3-value array
 * where GL reads 4, a switch in a callback that never runs. */
#include <GL/glut.h>
#include "helpers.h"

#define NLIGHTS   2
#define SHINE     (0.25 * 128.0)
#define RED       1.0, 0.2, 0.1
#define LIGHTNUM(i) (GL_LIGHT0 + (i))

static GLfloat spin;                  /* zero at start, as C's file-scope variables */
static int wire = 0;

void CALLBACK on_error(GLenum code)
{
    (void) code;
}

void init(void)
{
    GLfloat red[] = { RED, 1.0 };
    GLfloat dim[3] = { 0.1, 0.1, 0.1 };   /* GL_AMBIENT reads 4 floats from it */
    GLfloat where[] = { 0.0, 2.0, 2.0, 1.0 };
    GLenum error;
    int i;

    glMaterialfv(GL_FRONT, GL_DIFFUSE, red);
    glMaterialf(GL_FRONT, GL_SHININESS, SHINE);
    glMaterialfv(GL_FRONT, GL_AMBIENT, dim);
    for (i = 0; i < NLIGHTS; i++) {
        glLightfv(GL_LIGHT0 + i, GL_POSITION, where);
        glLightf(GL_LIGHT0 + i, GL_SPOT_CUTOFF, i == 0 ? 180.0 : 30.0);
        glEnable(GL_LIGHT0 + i);
    }
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, NLIGHTS > 1 ? GL_TRUE : GL_FALSE);
    glEnable(GL_LIGHTING);
    while ((error = glGetError()) != GL_NO_ERROR)
        on_error(error);
}

void display(void)
{
    glPushMatrix();
    glRotatef(spin, 0.0, 1.0, 0.0);
    if (wire) glutWireCone(1.0, 2.0, 16, 4); else glutSolidCone(1.0, 2.0, 16, 4);
    glPopMatrix();
}

void keyboard(unsigned char key, int x, int y)
{
    switch (key) {
    case 'w': wire = !wire; break;
    case 27: exit(0);
    }
}

int main(int argc, char **argv)
{
    glutInit(&argc, argv);
    glutCreateWindow(argv[0]);
    init();
    glutDisplayFunc(display);
    glutKeyboardFunc(keyboard);
    glutMainLoop();
    return 0;
}
