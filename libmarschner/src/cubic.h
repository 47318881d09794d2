/* Real roots of the depressed cubic a3 x^3 + a1 x + a0 = 0 in closed form.
 * Internal. */
#ifndef MARSCHNER_CUBIC_H
#define MARSCHNER_CUBIC_H

/* Writes the real roots (up to 3, in no particular order) into roots and returns
 * their count. a3 = 0 is solved as the linear equation (a1 != 0 required). Three
 * real roots come from the trigonometric form, one from the hyperbolic (Cardano)
 * form; each root is then polished by one Newton step kept only if it lowers the
 * residual. */
int cubic_solve_depressed(double a3, double a1, double a0, double roots[3]);

#endif /* MARSCHNER_CUBIC_H */
