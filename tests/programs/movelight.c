/* movelight.c -- lightlab's own test program: a point light carried round the y axis
 * by a modelling rotation while the camera stays put. The light's GL_POSITION is given
 * inside display(), after gluLookAt and glRotated, so its eye-space position depends on
 * both; a small unlit marker is drawn where it sits. Exercised by the reader: a static
 * int angle used through a (GLdouble) cast, nested push/pop, glDisable/glEnable of
 * lighting between two draws, glutWireSphere and glutSolidTorus, and a mouse callback
 * (never run) that steps the angle.
 */
#include <GL/glut.h>
#include <stdlib.h>

static int angle = 0;
static GLfloat lamp_at[] = { 0.0, 1.5, 2.0, 1.0 };

void init(void)
{
   glClearColor(0.0, 0.0, 0.0, 1.0);
   glShadeModel(GL_SMOOTH);
   glEnable(GL_DEPTH_TEST);
   glEnable(GL_LIGHT0);
   glEnable(GL_LIGHTING);
}

void lamp_marker(void)
{
   glPushMatrix();
   glTranslatef(lamp_at[0], lamp_at[1], lamp_at[2]);
   glDisable(GL_LIGHTING);
   glColor3f(1.0, 0.9, 0.2);
   glutWireSphere(0.08, 8, 6);
   glEnable(GL_LIGHTING);
   glPopMatrix();
}

void display(void)
{
   glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
   glPushMatrix();
   gluLookAt(0.0, 0.0, 6.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);

   glPushMatrix();
   glRotated((GLdouble) angle, 0.0, 1.0, 0.0);
   glLightfv(GL_LIGHT0, GL_POSITION, lamp_at);
   lamp_marker();
   glPopMatrix();

   glutSolidTorus(0.3, 1.0, 12, 24);
   glPopMatrix();
   glFlush();
}

void reshape(int w, int h)
{
   glViewport(0, 0, (GLsizei) w, (GLsizei) h);
   glMatrixMode(GL_PROJECTION);
   glLoadIdentity();
   gluPerspective(45.0, (GLfloat) w / (GLfloat) h, 0.5, 25.0);
   glMatrixMode(GL_MODELVIEW);
   glLoadIdentity();
}

void mouse(int button, int state, int x, int y)
{
   if (state != GLUT_DOWN)
      return;
   if (button == GLUT_LEFT_BUTTON)
      angle = (angle + 15) % 360;
   else if (button == GLUT_RIGHT_BUTTON)
      angle = (angle + 345) % 360;
   glutPostRedisplay();
}

int main(int argc, char **argv)
{
   glutInit(&argc, argv);
   glutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH);
   glutInitWindowSize(512, 512);
   glutCreateWindow("orbiting light");
   init();
   glutDisplayFunc(display);
   glutReshapeFunc(reshape);
   glutMouseFunc(mouse);
   glutMainLoop();
   return 0;
}
