/* The reference sampler of baked tables (docs/tables-baked.md): S from textures
 * of N_p over (|phi|, |theta_d|) and M_p over theta_h, sampled the way a shader
 * samples them, bilinearly between texels that sit on the grid's nodes. Plain
 * C99 and libm, so a shader author can read it line by line. */
#ifndef MARSCHNER_BAKE_SAMPLER_H
#define MARSCHNER_BAKE_SAMPLER_H

#ifdef __cplusplus
extern "C" {
#endif

/* A texture whose texel (x, y) holds the function at x_min + (x_max - x_min) x /
 * (width - 1) and y_min + (y_max - y_min) y / (height - 1) (one row: y unused). */
typedef struct bake_texture {
    int width, height, channels;
    double x_min, x_max, y_min, y_max;
    const float *texels; /* [(y * width + x) * channels + c] */
} bake_texture;

/* A baked fiber: N_R (1 channel), N_TT and N_TRT (3 channels: R, G, B) over
 * x = |phi| in [0, pi], y = |theta_d|, each NULL when not baked, and M_R, M_TT,
 * M_TRT as the 3 channels of one row over x = theta_h. */
typedef struct bake_set {
    const bake_texture *n[3];
    const bake_texture *m;
} bake_set;

/* The texture's channel c at (x, y), bilinear, clamped to its range. */
double bake_texture_sample(const bake_texture *t, double x, double y, int c);

/* S per channel into rgb and each lobe's share into lobes[3 p + c] (or NULL):
 * sum over baked lobes of M_p(theta_h) N_p(|phi|, |theta_d|) / cos^2 theta_d. */
void bake_eval(const bake_set *s, double theta_i, double phi_i, double theta_r, double phi_r,
               double rgb[3], double lobes[9]);

#ifdef __cplusplus
}
#endif

#endif /* MARSCHNER_BAKE_SAMPLER_H */
