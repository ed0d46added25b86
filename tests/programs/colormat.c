/* colormat.c -- lightlab's own test program: glColorMaterial driving the front diffuse
 * term. setup() gives the front face a grey diffuse, sets a current colour, and only
 * then enables GL_COLOR_MATERIAL, so the enable itself must copy that colour into the
 * tracked term, as the GL spec says. Exercised by the reader: a global GLfloat[4]
 * passed to glColor4fv, glMaterialf with a literal, a tilted torus, and a mouse
 * callback that edits the global and never runs here.
 */
#include <GL/glut.h>
#include <stdlib.h>

GLfloat paint[4] = { 0.2, 0.7, 0.4, 1.0 };

void setup(void)
{
   GLfloat grey[] = { 0.6, 0.6, 0.6, 1.0 };
   GLfloat spec[] = { 0.7, 0.7, 0.7, 1.0 };
   GLfloat lamp_dir[] = { 2.0, 2.0, 3.0, 0.0 };

   glClearColor(0.0, 0.0, 0.0, 1.0);
   glEnable(GL_DEPTH_TEST);
   glMaterialfv(GL_FRONT, GL_DIFFUSE, grey);
   glMaterialfv(GL_FRONT, GL_SPECULAR, spec);
   glMaterialf(GL_FRONT, GL_SHININESS, 35.0);
   glLightfv(GL_LIGHT0, GL_POSITION, lamp_dir);
   glEnable(GL_LIGHT0);
   glEnable(GL_LIGHTING);

   glColor4fv(paint);
   glColorMaterial(GL_FRONT, GL_DIFFUSE);
   glEnable(GL_COLOR_MATERIAL);
}

void draw(void)
{
   glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
   glPushMatrix();
   glRotatef(35.0, 1.0, 0.0, 0.0);
   glutSolidTorus(0.4, 1.0, 24, 32);
   glPopMatrix();
   glFlush();
}

void resize(int w, int h)
{
   glViewport(0, 0, (GLsizei) w, (GLsizei) h);
   glMatrixMode(GL_PROJECTION);
   glLoadIdentity();
   gluPerspective(35.0, (GLfloat) w / (GLfloat) h, 1.0, 15.0);
   glMatrixMode(GL_MODELVIEW);
   glLoadIdentity();
   glTranslatef(0.0, 0.0, -5.0);
}

void click(int button, int state, int x, int y)
{
   if (button == GLUT_LEFT_BUTTON && state == GLUT_DOWN) {
      paint[1] = paint[1] >= 0.95 ? 0.0 : paint[1] + 0.1;   /* cycle the green */
      glColor4fv(paint);
      glutPostRedisplay();
   }
}

int main(int argc, char **argv)
{
   glutInit(&argc, argv);
   glutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH);
   glutInitWindowSize(400, 400);
   glutCreateWindow("colour material");
   setup();
   glutDisplayFunc(draw);
   glutReshapeFunc(resize);
   glutMouseFunc(click);
   glutMainLoop();
   return 0;
}
