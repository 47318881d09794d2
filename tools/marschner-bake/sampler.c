/* The reference sampler (sampler.h). */
#include <math.h>

#include "sampler.h"

#define PI 3.14159265358979323846

/* The fractional texel of x on an axis of `count` texels over [lo, hi]. */
static double texel_coordinate(double x, double lo, double hi, int count)
{
    double u = (x - lo) * (double)(count - 1) / (hi - lo);
    if (u < 0.0) u = 0.0;
    if (u > (double)(count - 1)) u = (double)(count - 1);
    return u;
}

double bake_texture_sample(const bake_texture *t, double x, double y, int c)
{
    double u = texel_coordinate(x, t->x_min, t->x_max, t->width);
    int i = (int)u;
    if (i > t->width - 2) i = t->width - 2;
    double fu = u - (double)i;
    if (t->height == 1) {
        const float *a = t->texels + (long)i * t->channels + c;
        return (double)a[0] + fu * ((double)a[t->channels] - (double)a[0]);
    }
    double v = texel_coordinate(y, t->y_min, t->y_max, t->height);
    int j = (int)v;
    if (j > t->height - 2) j = t->height - 2;
    double fv = v - (double)j;
    const float *a = t->texels + ((long)j * t->width + i) * t->channels + c;
    const float *b = a + (long)t->width * t->channels;
    double top = (double)a[0] + fu * ((double)a[t->channels] - (double)a[0]);
    double bottom = (double)b[0] + fu * ((double)b[t->channels] - (double)b[0]);
    return top + fv * (bottom - top);
}

void bake_eval(const bake_set *s, double theta_i, double phi_i, double theta_r, double phi_r,
               double rgb[3], double lobes[9])
{
    double theta_h = 0.5 * (theta_i + theta_r), theta_d = 0.5 * (theta_r - theta_i);
    /* |phi_r - phi_i| wrapped to [0, pi]: N of a circular fiber is even in phi. */
    double phi = fabs(remainder(phi_r - phi_i, 2.0 * PI));
    double cos_td = cos(theta_d), inv_cos2 = 1.0 / (cos_td * cos_td);
    rgb[0] = rgb[1] = rgb[2] = 0.0;
    if (lobes)
        for (int k = 0; k < 9; ++k) lobes[k] = 0.0;
    for (int p = 0; p < 3; ++p) {
        if (!s->n[p]) continue;
        double mp = bake_texture_sample(s->m, theta_h, 0.0, p) * inv_cos2;
        for (int c = 0; c < 3; ++c) {
            int channel = s->n[p]->channels == 1 ? 0 : c; /* N_R is colourless */
            double v = mp * bake_texture_sample(s->n[p], phi, fabs(theta_d), channel);
            rgb[c] += v;
            if (lobes) lobes[3 * p + c] = v;
        }
    }
}
