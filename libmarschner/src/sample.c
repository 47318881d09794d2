/* The sampling calls (sample.h): checks, then the proposal's draw and density and
 * the model's S for the weight. */
#include <math.h>
#include <stddef.h>

#include "marschner/sample.h"
#include "eval_internal.h"
#include "frame.h"
#include "model_internal.h"
#include "numeric.h"
#include "proposal.h"

/* `uniforms` an item: 4, or 3 for the three-uniform calls (since 1.4). */
static int uniforms_ok(const double *u, int uniforms)
{
    for (int k = 0; k < uniforms; ++k)
        if (!(u[k] >= 0.0 && u[k] < 1.0)) return 0;
    return 1;
}

/* An item's draw from its `uniforms` (4 or 3) uniforms. */
static void draw(const proposal *pr, const marschner_model_t *m, double phi_r, const double *u,
                 int uniforms, double *theta_i, double *phi_i)
{
    if (uniforms == 4)
        proposal_draw(pr, m, phi_r, u, theta_i, phi_i);
    else
        proposal_draw3(pr, m, phi_r, u, theta_i, phi_i);
}

static int outgoing_ok(double theta_r, double phi_r)
{
    return fabs(theta_r) <= MARSCHNER_HALF_PI && isfinite(phi_r);
}

/* Items per block of the sample and pdf calls: their proposals, azimuths and angles
 * on the stack (32 KiB). */
#define SAMPLE_BLOCK 64

/* Whether a batch of n takes the proposal's kernel (pdf_kernel.c): where the model
 * has one, and n is not below its scalar_below; the same bits either way. */
static int proposal_lanes(const marschner_model_t *m, size_t n)
{
    return m->proposal_kernel && n >= m->proposal_scalar_below;
}

/* The proposals of n items (proposal_init), in lanes where proposal_lanes says so. */
static void proposals_init(const marschner_model_t *m, size_t n, const double *theta_r,
                           proposal *pr)
{
    if (proposal_lanes(m, n)) {
        m->proposal_kernel->init(m, n, theta_r, pr);
        return;
    }
    for (size_t k = 0; k < n; ++k) proposal_init(&pr[k], m, theta_r[k]);
}

/* The pdf of n items from their proposals and the azimuths their evaluation found
 * (za), or found again where it has none (elliptical fibers, Kajiya-Kay): in lanes
 * where the model has the proposal's kernel, else item by item; proposal_pdf's bits
 * either way. */
static void block_pdf(const marschner_model_t *m, size_t n, const double *theta_i,
                      const double *phi_i, const double *phi_r, const eval_azimuths *za,
                      const proposal *pr, double *pdf)
{
    if (proposal_lanes(m, n)) {
        m->proposal_kernel->pdf(m, n, theta_i, phi_i, phi_r, za, pr, pdf);
        return;
    }
    for (size_t k = 0; k < n; ++k)
        pdf[k] = za[k].ok ? proposal_pdf_from(&pr[k], m, theta_i[k], &za[k])
                          : proposal_pdf(&pr[k], m, theta_i[k], phi_i[k], phi_r[k]);
}

/* n items of checked angles and uniforms, a block at a time: the draws, then S and
 * the azimuths from one evaluation of the block (eval_block_azimuths, the eval
 * calls' S to the last bit), so that the pdf takes the exit-map roots the
 * evaluation found; the weight is S' cos theta_i / pdf. */
static void sample_block(const marschner_model_t *m, size_t n, const double *theta_r,
                         const double *phi_r, const double *u, int uniforms, double *theta_i,
                         double *phi_i, double *pdf, double *weight)
{
    proposal drawn[SAMPLE_BLOCK];
    eval_azimuths za[SAMPLE_BLOCK];
    for (size_t start = 0; start < n; start += SAMPLE_BLOCK) {
        size_t count = n - start < SAMPLE_BLOCK ? n - start : SAMPLE_BLOCK;
        proposals_init(m, count, theta_r + start, drawn);
        for (size_t k = 0; k < count; ++k) {
            size_t i = start + k;
            draw(&drawn[k], m, phi_r[i], u + (size_t)uniforms * i, uniforms, theta_i + i,
                 phi_i + i);
        }
        double *w = weight + 3 * start;
        eval_block_azimuths(m, count, theta_i + start, phi_i + start, theta_r + start,
                            phi_r + start, w, za);
        block_pdf(m, count, theta_i + start, phi_i + start, phi_r + start, za, drawn,
                  pdf + start);
        for (size_t k = 0; k < count; ++k) {
            size_t i = start + k;
            double scale = 0.5 * cos(theta_i[i]) / pdf[i]; /* S' cos theta_i / pdf, S' = S / 2 */
            for (int c = 0; c < 3; ++c) w[3 * k + c] *= scale;
        }
    }
}

static double pdf_item(const marschner_model_t *m, double theta_i, double phi_i,
                       double theta_r, double phi_r)
{
    proposal pr;
    proposal_init(&pr, m, theta_r);
    return proposal_pdf(&pr, m, theta_i, phi_i, phi_r);
}

/* The pdf of n <= SAMPLE_BLOCK items of checked angles: where the batch takes the
 * proposal's lanes, from the exit-map roots the eval kernel finds (S itself unused),
 * else item by item with proposal.c's own roots (a lone exact item: 685 ns, against
 * 888 through the kernel); the same bits either way. */
static void pdf_block(const marschner_model_t *m, size_t n, const double *theta_i,
                      const double *phi_i, const double *theta_r, const double *phi_r,
                      double *pdf)
{
    if (!proposal_lanes(m, n)) {
        for (size_t k = 0; k < n; ++k)
            pdf[k] = pdf_item(m, theta_i[k], phi_i[k], theta_r[k], phi_r[k]);
        return;
    }
    double rgb[3 * SAMPLE_BLOCK];
    eval_azimuths za[SAMPLE_BLOCK];
    proposal pr[SAMPLE_BLOCK];
    eval_block_azimuths(m, n, theta_i, phi_i, theta_r, phi_r, rgb, za);
    proposals_init(m, n, theta_r, pr);
    block_pdf(m, n, theta_i, phi_i, phi_r, za, pr, pdf);
}

static marschner_result_t sample_angles(const marschner_model_t *model, size_t n,
                                        const double *theta_r, const double *phi_r,
                                        const double *u, int uniforms, double *theta_i,
                                        double *phi_i, double *pdf, double *weight)
{
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!theta_r || !phi_r || !u || !theta_i || !phi_i || !pdf || !weight)
        return MARSCHNER_ERROR_NULL_ARGUMENT;
    for (size_t i = 0; i < n; ++i) {
        if (!outgoing_ok(theta_r[i], phi_r[i])) return MARSCHNER_ERROR_INVALID_ANGLE;
        if (!uniforms_ok(u + (size_t)uniforms * i, uniforms))
            return MARSCHNER_ERROR_INVALID_UNIFORM;
    }
    sample_block(model, n, theta_r, phi_r, u, uniforms, theta_i, phi_i, pdf, weight);
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_sample_angles_batch(const marschner_model_t *model, size_t n,
                                                 const double *theta_r, const double *phi_r,
                                                 const double *u, double *theta_i,
                                                 double *phi_i, double *pdf, double *weight)
{
    return sample_angles(model, n, theta_r, phi_r, u, 4, theta_i, phi_i, pdf, weight);
}

marschner_result_t marschner_sample_angles3_batch(const marschner_model_t *model, size_t n,
                                                  const double *theta_r, const double *phi_r,
                                                  const double *u, double *theta_i,
                                                  double *phi_i, double *pdf, double *weight)
{
    return sample_angles(model, n, theta_r, phi_r, u, 3, theta_i, phi_i, pdf, weight);
}

marschner_result_t marschner_pdf_angles_batch(const marschner_model_t *model, size_t n,
                                              const double *theta_i, const double *phi_i,
                                              const double *theta_r, const double *phi_r,
                                              double *pdf)
{
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!theta_i || !phi_i || !theta_r || !phi_r || !pdf) return MARSCHNER_ERROR_NULL_ARGUMENT;
    for (size_t i = 0; i < n; ++i)
        if (!eval_angles_ok(theta_i[i], phi_i[i], theta_r[i], phi_r[i]))
            return MARSCHNER_ERROR_INVALID_ANGLE;
    for (size_t start = 0; start < n; start += SAMPLE_BLOCK)
        pdf_block(model, n - start < SAMPLE_BLOCK ? n - start : SAMPLE_BLOCK, theta_i + start,
                  phi_i + start, theta_r + start, phi_r + start, pdf + start);
    return MARSCHNER_SUCCESS;
}

/* Every item of the vector calls, in eval.h's order (wi, wr, the frame), then the
 * uniforms; u NULL for the pdf call, wi NULL for the sample call. */
static marschner_result_t dirs_all_ok(const marschner_model_t *m, size_t n, const double *wi,
                                      const double *wr, const double *tangent, const double *v,
                                      const double *u, int uniforms)
{
    if (!v && m->elliptical) return MARSCHNER_ERROR_INVALID_FRAME;
    for (size_t i = 0; i < n; ++i) {
        double a[3], b[3], t[3], vs[3];
        marschner_result_t rc = dirs_item_scaled(wi ? wi + 3 * i : NULL, wr + 3 * i,
                                                 tangent + 3 * i, v ? v + 3 * i : NULL, a, b,
                                                 t, vs);
        if (rc != MARSCHNER_SUCCESS) return rc;
        if (u && !uniforms_ok(u + (size_t)uniforms * i, uniforms))
            return MARSCHNER_ERROR_INVALID_UNIFORM;
    }
    return MARSCHNER_SUCCESS;
}

/* An item's frame from its vectors scaled as the eval call scales them (the
 * arguments checked), to build the drawn wi in; its angles are then taken back by
 * the model's conversion, as pdf_dirs and eval_dirs take them. */
static void dirs_frame(const double *wr, const double *tangent, const double *v, frame *f)
{
    double b[3], t[3], vs[3];
    dirs_item_scaled(NULL, wr, tangent, v, NULL, b, t, vs);
    frame_make(t, v ? vs : NULL, f);
}

static marschner_result_t sample_dirs(const marschner_model_t *model, size_t n,
                                      const double *wr, const double *tangent, const double *v,
                                      const double *u, int uniforms, double *wi, double *pdf,
                                      double *weight)
{
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!wr || !tangent || !u || !wi || !pdf || !weight) return MARSCHNER_ERROR_NULL_ARGUMENT;
    marschner_result_t rc = dirs_all_ok(model, n, NULL, wr, tangent, v, u, uniforms);
    if (rc != MARSCHNER_SUCCESS) return rc;
    /* Each drawn wi is turned back into angles as the eval and pdf calls turn it,
     * and S and the pdf are taken there: sample, pdf_dirs and eval_dirs then agree
     * on the drawn wi to the last bit. */
    double ti[SAMPLE_BLOCK], pi_[SAMPLE_BLOCK], tr[SAMPLE_BLOCK],
        pr[SAMPLE_BLOCK], t_r[SAMPLE_BLOCK], p_r[SAMPLE_BLOCK];
    proposal drawn[SAMPLE_BLOCK];
    eval_azimuths za[SAMPLE_BLOCK];
    for (size_t start = 0; start < n; start += SAMPLE_BLOCK) {
        size_t count = n - start < SAMPLE_BLOCK ? n - start : SAMPLE_BLOCK, bad;
        const double *vb = v ? v + 3 * start : NULL;
        /* wr's own angles by the model's conversion, the block at once (an item's
         * angles do not depend on its batch); ti and pi_ take wr's unused copy. */
        model->dirs_angles(count, wr + 3 * start, wr + 3 * start, tangent + 3 * start, vb, 1,
                           t_r, p_r, ti, pi_, &bad);
        proposals_init(model, count, t_r, drawn);
        for (size_t k = 0; k < count; ++k) {
            size_t i = start + k;
            frame f;
            double t_i, p_i;
            dirs_frame(wr + 3 * i, tangent + 3 * i, v ? v + 3 * i : NULL, &f);
            draw(&drawn[k], model, p_r[k], u + (size_t)uniforms * i, uniforms, &t_i, &p_i);
            frame_from_angles(&f, t_i, p_i, wi + 3 * i);
        }
        model->dirs_angles(count, wi + 3 * start, wr + 3 * start, tangent + 3 * start, vb,
                           model->elliptical, ti, pi_, tr, pr, &bad);
        double *w = weight + 3 * start;
        eval_block_azimuths(model, count, ti, pi_, tr, pr, w, za);
        /* theta_r comes from wr alone: the same bits, and the same proposal. */
        for (size_t k = 0; k < count; ++k)
            if (tr[k] != t_r[k]) proposal_init(&drawn[k], model, tr[k]);
        block_pdf(model, count, ti, pi_, pr, za, drawn, pdf + start);
        for (size_t k = 0; k < count; ++k) {
            double scale = 0.5 * cos(ti[k]) / pdf[start + k]; /* S' cos theta_i / pdf */
            for (int c = 0; c < 3; ++c) w[3 * k + c] *= scale;
        }
    }
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_sample_dirs_batch(const marschner_model_t *model, size_t n,
                                               const double *wr, const double *tangent,
                                               const double *v, const double *u, double *wi,
                                               double *pdf, double *weight)
{
    return sample_dirs(model, n, wr, tangent, v, u, 4, wi, pdf, weight);
}

marschner_result_t marschner_sample_dirs3_batch(const marschner_model_t *model, size_t n,
                                                const double *wr, const double *tangent,
                                                const double *v, const double *u, double *wi,
                                                double *pdf, double *weight)
{
    return sample_dirs(model, n, wr, tangent, v, u, 3, wi, pdf, weight);
}

marschner_result_t marschner_pdf_dirs_batch(const marschner_model_t *model, size_t n,
                                            const double *wi, const double *wr,
                                            const double *tangent, const double *v,
                                            double *pdf)
{
    if (!model) return MARSCHNER_ERROR_NULL_ARGUMENT;
    if (n == 0) return MARSCHNER_SUCCESS;
    if (!wi || !wr || !tangent || !pdf) return MARSCHNER_ERROR_NULL_ARGUMENT;
    marschner_result_t rc = dirs_all_ok(model, n, wi, wr, tangent, v, NULL, 0);
    if (rc != MARSCHNER_SUCCESS) return rc;
    /* The angles by the model's conversion, as the eval and sample calls take them. */
    double ti[SAMPLE_BLOCK], pi_[SAMPLE_BLOCK], tr[SAMPLE_BLOCK],
        pr[SAMPLE_BLOCK];
    for (size_t start = 0; start < n; start += SAMPLE_BLOCK) {
        size_t count = n - start < SAMPLE_BLOCK ? n - start : SAMPLE_BLOCK, bad;
        model->dirs_angles(count, wi + 3 * start, wr + 3 * start, tangent + 3 * start,
                           v ? v + 3 * start : NULL, model->elliptical, ti, pi_, tr, pr, &bad);
        pdf_block(model, count, ti, pi_, tr, pr, pdf + start);
    }
    return MARSCHNER_SUCCESS;
}

marschner_result_t marschner_sample_angles(const marschner_model_t *model, double theta_r,
                                           double phi_r, const double u[4], double *theta_i,
                                           double *phi_i, double *pdf, double weight[3])
{
    return marschner_sample_angles_batch(model, 1, &theta_r, &phi_r, u, theta_i, phi_i, pdf,
                                         weight);
}

marschner_result_t marschner_pdf_angles(const marschner_model_t *model, double theta_i,
                                        double phi_i, double theta_r, double phi_r,
                                        double *pdf)
{
    return marschner_pdf_angles_batch(model, 1, &theta_i, &phi_i, &theta_r, &phi_r, pdf);
}

marschner_result_t marschner_sample_dirs(const marschner_model_t *model, const double wr[3],
                                         const double tangent[3], const double v[3],
                                         const double u[4], double wi[3], double *pdf,
                                         double weight[3])
{
    return marschner_sample_dirs_batch(model, 1, wr, tangent, v, u, wi, pdf, weight);
}

marschner_result_t marschner_pdf_dirs(const marschner_model_t *model, const double wi[3],
                                      const double wr[3], const double tangent[3],
                                      const double v[3], double *pdf)
{
    return marschner_pdf_dirs_batch(model, 1, wi, wr, tangent, v, pdf);
}
