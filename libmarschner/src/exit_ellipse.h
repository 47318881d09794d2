/* The exit-angle map of an elliptical cross section, traced exactly in the normal
 * plane (Bravais: the projected ray obeys Snell with eta' at every interface), and
 * its roots (docs/model.md, "Elliptical fibers"). Internal.
 *
 * The ellipse has semi-axes 1/sqrt(a) along v (the major axis) and sqrt(a) along
 * w, the area of the unit circle. The lit side is parameterised by s in
 * [-pi/2, pi/2]: the entry point is P(t0 + s) = (A cos t, B sin t), t0 chosen so
 * that the normal faces the light at s = 0 and grazes at s = +-pi/2. Then the
 * offset across the light is h = R sin s with R the half width of the shadow, and
 * with the normalised offset h/R the tracer's N_p = (1/W) sum A / |dphi/dh| reads
 * sum A cos s / (2 |dphi/ds|), the circle's formula with gamma_i -> s. */
#ifndef MARSCHNER_EXIT_ELLIPSE_H
#define MARSCHNER_EXIT_ELLIPSE_H

#include "attenuation.h"

/* Grid points over s: TRT at a < 0.8, and TT and TRT otherwise (docs/model.md, "Elliptical fibers": measured
 * against 1024); roots, caustics and the edges where paths stop leaving are then
 * refined. */
#ifndef ELLIPSE_GRID
#define ELLIPSE_GRID 48
#endif
#ifndef ELLIPSE_GRID_TT
#define ELLIPSE_GRID_TT 24
#endif
#define ELLIPSE_MAX_ROOTS 12
#define ELLIPSE_MAX_CAUSTICS 6

/* One traced path: exit azimuth relative to the light and what A(p, h) needs. */
typedef struct ellipse_path {
    int ok;            /* 0: total internal reflection where the path should leave */
    double phi;        /* exit azimuth phi_r - phi_i, in (-pi, pi] */
    double slope;      /* dphi/ds */
    double cos_s;      /* cos s = d(h/R)/ds */
    double surface;    /* (1 - F_in) F_1 ... F_{p-1} (1 - F_out), each at its own angle */
    double length;     /* the p chords' total length in the normal plane */
    double excess;     /* sin^2 of the exit angle - 1: > 0 where it cannot leave */
} ellipse_path;

typedef struct ellipse_caustic {
    double s, phi;     /* where dphi/ds = 0 and its azimuth */
    double curvature;  /* |d2phi/d(h/R)^2| there */
} ellipse_caustic;

typedef struct ellipse_map {
    const refraction *r;
    int p;                         /* 1 or 2 */
    double A, B;                   /* semi-axes along v and w */
    double wx, wy;                 /* unit direction to the light, in (v, w) */
    double phi_in;                 /* its azimuth */
    int n;                         /* grid points used (of ELLIPSE_GRID) */
    double t0;                     /* parameter of the entry point facing the light */
    double s[ELLIPSE_GRID];        /* the grid over s */
    double phi[ELLIPSE_GRID];      /* phi(s), unwrapped along the grid */
    double slope[ELLIPSE_GRID];    /* dphi/ds */
    int ok[ELLIPSE_GRID];
    /* Between grid points j and j + 1 where only one path leaves: where leaving
     * stops (the exit grazes there) and phi there, unwrapped against the one that
     * leaves. */
    double edge_s[ELLIPSE_GRID], edge_phi[ELLIPSE_GRID];
    int n_caustics;
    ellipse_caustic caustic[ELLIPSE_MAX_CAUSTICS];
    double min_slope_s;            /* the interior point of least |dphi/ds| (no caustic) */
} ellipse_map;

/* The tracer's semi-axes for axis ratio a. */
void ellipse_axes(double a, double *major, double *minor);

/* The R lobe in closed form: the exit direction is set by the normal alone, so
 * N_R = F rho(n) cos(gamma) / (2 W), rho the curvature radius at the normal that
 * reflects towards phi (gap = pi - |phi|), W the shadow's width. */
double ellipse_r(const refraction *r, double A, double B, double phi_i, double phi,
                 double gap);

/* Builds the map of path p for light from azimuth phi_i (from v). */
void ellipse_map_init(ellipse_map *m, const refraction *r, int p, double A, double B,
                      double phi_i);

/* Traces the path entering at s. */
void ellipse_trace(const ellipse_map *m, double s, ellipse_path *out);

/* Every s with phi(s) = phi (mod 2 pi) and its path. Returns the count. */
int ellipse_map_roots(const ellipse_map *m, double phi, ellipse_path paths[ELLIPSE_MAX_ROOTS],
                      double s_roots[ELLIPSE_MAX_ROOTS]);

/* The chords a path of the residual is followed for: what is inside after 64 moves
 * its power by less than 1e-4 of itself against 1024 (the tracer's limit). */
#define ELLIPSE_RESIDUAL_CHORDS 64

/* The power of the paths with p >= 3 chords, per channel and per intercepted power,
 * for light from azimuth phi_i (from v): (1/2) int cos s sum_{p>=3} A_p(s) ds over the
 * lit side, each path traced chord by chord (docs/model.md, "The residual lobe"),
 * in d_out its derivative in sigma_a per channel, and in trt (d_trt) the bare TRT
 * lobe's power (1/2) int cos s A_2(s) ds from the same paths (and its derivative).
 * With residual 0 only the TRT power is wanted: each path stops after its second
 * chord (a sixth of the work at the default absorption) and out, d_out stay 0. */
void ellipse_residual(const refraction *r, double A, double B, double phi_i, int residual,
                      const double sigma_a[3], double out[3], double d_out[3], double trt[3],
                      double d_trt[3]);

#endif /* MARSCHNER_EXIT_ELLIPSE_H */
