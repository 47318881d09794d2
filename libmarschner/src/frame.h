/* The fiber frame of a direction pair: from world vectors to the model's angles
 * and back (eval.h: u along the fiber, v the major axis, w = u x v). Internal. */
#ifndef MARSCHNER_FRAME_H
#define MARSCHNER_FRAME_H

typedef struct frame {
    double u[3], v[3], w[3]; /* orthonormal: u along the fiber, w = u x v */
} frame;

/* Builds the frame; returns 0 if the tangent or v cannot make one. With v NULL
 * (circular fibers only) v is any fixed perpendicular. */
int frame_make(const double *tangent, const double *v, frame *f);

/* Whether d is finite and not of zero length. */
int direction_ok(const double *d);

/* theta from the normal plane towards u, phi from v towards w, of a direction that
 * direction_ok accepts. */
void frame_to_angles(const frame *f, const double *d, double *theta, double *phi);

/* The unit direction of (theta, phi). */
void frame_from_angles(const frame *f, double theta, double phi, double d[3]);

#endif /* MARSCHNER_FRAME_H */
