/* Small numerical helpers shared by the model's files. Internal. */
#ifndef MARSCHNER_NUMERIC_H
#define MARSCHNER_NUMERIC_H

#include <math.h>

#define MARSCHNER_PI 3.14159265358979323846
#define MARSCHNER_TWO_PI 6.28318530717958647693
#define MARSCHNER_HALF_PI 1.57079632679489661923
#define MARSCHNER_INV_SQRT_TWO_PI 0.39894228040143267794

static inline double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

/* Wraps an angle into (-pi, pi]. Exact for |x| <= 3 pi, which covers every
 * difference the model forms. */
static inline double wrap_angle(double x)
{
    while (x > MARSCHNER_PI) x -= MARSCHNER_TWO_PI;
    while (x <= -MARSCHNER_PI) x += MARSCHNER_TWO_PI;
    return x;
}

/* wrap_angle for |x| <= 3 pi as selects: its loops run at most once each there,
 * the same subtractions in the same order. */
static inline double wrap_once(double x)
{
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    return x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
}

/* wrap_angle for |x| <= 11 pi as selects: the same subtractions, five times each
 * way at most. */
static inline double wrap_five(double x)
{
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x > MARSCHNER_PI ? x - MARSCHNER_TWO_PI : x;
    x = x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
    x = x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
    x = x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
    x = x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
    return x <= -MARSCHNER_PI ? x + MARSCHNER_TWO_PI : x;
}

#endif /* MARSCHNER_NUMERIC_H */
