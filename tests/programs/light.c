/* light.c -- lightlab's own test program: one glossy sphere under one directional
 * light, in the classic GLUT style. Exercised by the reader: file-scope GLfloat
 * arrays and a GLfloat scalar, a static helper called from init(), glMaterialf with
 * a variable, (GLfloat) casts in an aspect-keeping glOrtho, a keyboard callback that
 * never runs, and main()'s GLUT calls (listed as ignored) up to glutMainLoop, which
 * calls reshape(480, 360) and then display().
 */
#include <GL/glut.h>
#include <stdlib.h>

static GLfloat highlight[] = { 0.9, 0.9, 0.8, 1.0 };    /* warm white specular */
static GLfloat sun_dir[] = { -0.5, 2.0, 1.5, 0.0 };     /* w = 0: a direction */
static GLfloat gloss = 40.0;

static void setup_lighting(void)
{
   glMaterialfv(GL_FRONT, GL_SPECULAR, highlight);
   glMaterialf(GL_FRONT, GL_SHININESS, gloss);
   glLightfv(GL_LIGHT0, GL_POSITION, sun_dir);   /* modelview is still the identity */
   glEnable(GL_LIGHT0);
   glEnable(GL_LIGHTING);
}

void init(void)
{
   glClearColor(0.05, 0.05, 0.1, 1.0);
   glShadeModel(GL_SMOOTH);
   glEnable(GL_DEPTH_TEST);
   setup_lighting();
}

void display(void)
{
   glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
   glutSolidSphere(1.25, 24, 18);
   glFlush();
}

void reshape(int width, int height)
{
   GLfloat half = 2.0;

   glViewport(0, 0, (GLsizei) width, (GLsizei) height);
   glMatrixMode(GL_PROJECTION);
   glLoadIdentity();
   if (width > height)
      glOrtho(-half * (GLfloat) width / (GLfloat) height, half * (GLfloat) width / (GLfloat) height,
              -half, half, -8.0, 8.0);
   else
      glOrtho(-half, half, -half * (GLfloat) height / (GLfloat) width,
              half * (GLfloat) height / (GLfloat) width, -8.0, 8.0);
   glMatrixMode(GL_MODELVIEW);
   glLoadIdentity();
}

void keyboard(unsigned char key, int x, int y)
{
   if (key == 27 || key == 'q')
      exit(0);
}

int main(int argc, char **argv)
{
   glutInit(&argc, argv);
   glutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH);
   glutInitWindowSize(480, 360);
   glutCreateWindow("one light");
   init();
   glutReshapeFunc(reshape);
   glutDisplayFunc(display);
   glutKeyboardFunc(keyboard);
   glutMainLoop();
   return 0;
}
