/* material.c -- lightlab's own test program: a 3 x 4 grid of spheres that share one
 * diffuse colour and differ in the other glMaterial terms. Rows: no ambient
 * reflection, grey ambient, blue-tinted ambient. Columns: matte, broad highlight,
 * tight highlight, emissive. Exercised by the reader: a 2-D static array whose rows are
 * passed to a helper taking GLfloat pointers, a for loop in display(), push/pop around
 * glTranslatef, glLightModelfv with a one-value array, and a reshape() that keeps the
 * aspect with a local GLfloat.
 */
#include <stdlib.h>
#include <GL/glut.h>

static GLfloat clay[] = { 0.8, 0.3, 0.2, 1.0 };
static GLfloat none[] = { 0.0, 0.0, 0.0, 1.0 };
static GLfloat shine_colour[] = { 0.9, 0.9, 0.9, 1.0 };
static GLfloat glow[] = { 0.1, 0.25, 0.1, 0.0 };
static GLfloat row_ambient[3][4] = {
   { 0.0, 0.0, 0.0, 1.0 },
   { 0.5, 0.5, 0.5, 1.0 },
   { 0.2, 0.4, 0.7, 1.0 }
};

void init(void)
{
   GLfloat lamp_ambient[] = { 0.0, 0.0, 0.0, 1.0 };
   GLfloat lamp_colour[] = { 1.0, 1.0, 1.0, 1.0 };
   GLfloat lamp_dir[] = { 1.0, 4.0, 3.0, 0.0 };
   GLfloat scene_ambient[] = { 0.3, 0.3, 0.3, 1.0 };
   GLfloat infinite_viewer[] = { 0.0 };

   glClearColor(0.1, 0.1, 0.15, 0.0);
   glEnable(GL_DEPTH_TEST);
   glShadeModel(GL_SMOOTH);
   glLightfv(GL_LIGHT0, GL_AMBIENT, lamp_ambient);
   glLightfv(GL_LIGHT0, GL_DIFFUSE, lamp_colour);
   glLightfv(GL_LIGHT0, GL_SPECULAR, lamp_colour);
   glLightfv(GL_LIGHT0, GL_POSITION, lamp_dir);
   glLightModelfv(GL_LIGHT_MODEL_AMBIENT, scene_ambient);
   glLightModelfv(GL_LIGHT_MODEL_LOCAL_VIEWER, infinite_viewer);
   glEnable(GL_LIGHTING);
   glEnable(GL_LIGHT0);
}

void ball(GLfloat x, GLfloat y, GLfloat *ambient, GLfloat *specular, GLfloat shine,
          GLfloat *emission)
{
   glPushMatrix();
   glTranslatef(x, y, 0.0);
   glMaterialfv(GL_FRONT, GL_AMBIENT, ambient);
   glMaterialfv(GL_FRONT, GL_DIFFUSE, clay);
   glMaterialfv(GL_FRONT, GL_SPECULAR, specular);
   glMaterialf(GL_FRONT, GL_SHININESS, shine);
   glMaterialfv(GL_FRONT, GL_EMISSION, emission);
   glutSolidSphere(1.2, 20, 20);
   glPopMatrix();
}

void display(void)
{
   int row;
   GLfloat y;

   glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
   for (row = 0; row < 3; row++) {
      y = 3.0 * (1 - row);
      ball(-4.5, y, row_ambient[row], none, 0.0, none);
      ball(-1.5, y, row_ambient[row], shine_colour, 12.0, none);
      ball(1.5, y, row_ambient[row], shine_colour, 90.0, none);
      ball(4.5, y, row_ambient[row], none, 0.0, glow);
   }
   glFlush();
}

void reshape(int w, int h)
{
   GLfloat aspect = (GLfloat) w / (GLfloat) h;

   glViewport(0, 0, w, h);
   glMatrixMode(GL_PROJECTION);
   glLoadIdentity();
   if (aspect >= 2.0)
      glOrtho(-4.0 * aspect, 4.0 * aspect, -4.0, 4.0, -10.0, 10.0);
   else
      glOrtho(-8.0, 8.0, -8.0 / aspect, 8.0 / aspect, -10.0, 10.0);
   glMatrixMode(GL_MODELVIEW);
   glLoadIdentity();
}

int main(int argc, char **argv)
{
   glutInit(&argc, argv);
   glutInitDisplayMode(GLUT_SINGLE | GLUT_RGB | GLUT_DEPTH);
   glutInitWindowSize(640, 400);
   glutCreateWindow("material grid");
   init();
   glutDisplayFunc(display);
   glutReshapeFunc(reshape);
   glutMainLoop();
   return 0;
}
