/*
 * noise.c - the Wiener increments of the stochastic Heun step (docs/model.md, "Noise").
 *
 * The increment of agent i over step k (from t_k to t_{k+1}) is sqrt(dt) Z with Z standard normal
 * from one Philox4x32 draw keyed by the noise seed, counter (i, k) and the NOISE stream tag: its
 * two uniforms give two normals by Box-Muller, component 0 (x, or the heading's only one) and
 * component 1 (y). So a step's noise is a pure function of (noise seed, agent, step, component):
 * nothing to save in a checkpoint, the same for any thread or rank count, and independent of N
 * (agent i's path does not change when agents are added). For the heading noise w holds, per
 * agent, the cosine and sine of the step's rotation angle sqrt(2 D) dW (docs/model.md, "Noise").
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "swarm_internal.h"

#include <math.h>

void ds__noise_normal2(uint64_t seed, size_t agent, uint64_t k, double z[2]) {
    uint32_t ctr[4] = {(uint32_t)agent, (uint32_t)((uint64_t)agent >> 32), (uint32_t)k,
                       (uint32_t)(k >> 32)};
    double u[2];
    ds__uniform2(seed, DS__TAG_NOISE, ctr, u);
    /* u is in (0, 1): the logarithm is finite and r > 0. */
    const double r = sqrt(-2.0 * log(u[0])), th = 6.283185307179586 * u[1];
    z[0] = r * cos(th);
    z[1] = r * sin(th);
}

void ds__noise_fill(const ds_swarm *s, uint64_t k, double *w) {
    const size_t n = s->n;
    const int comps = s->p.noise_kind == DS_NOISE_HEADING ? 1 : 2;
    const double amp = sqrt(2.0 * s->p.noise), sdt = sqrt(s->p.dt);
    for (size_t i = 0; i < n; i++) {
        double dw[2];
        if (s->noise_fn) {
            for (int c = 0; c < comps; c++)
                dw[c] = s->noise_fn(s->noise_ctx, i, k, c);
        } else {
            ds__noise_normal2(s->p.noise_seed, i, k, dw);
            dw[0] *= sdt;
            dw[1] *= sdt;
        }
        if (comps == 2) {
            w[2 * i] = amp * dw[0];
            w[2 * i + 1] = amp * dw[1];
        } else { /* the heading's rotation by the angle sqrt(2 D) dW, as its cosine and sine */
            const double th = amp * dw[0];
            w[2 * i] = cos(th);
            w[2 * i + 1] = sin(th);
        }
    }
}

void ds__swarm_set_noise_source(ds_swarm *s, ds__noise_fn fn, void *ctx) {
    s->noise_fn = fn;
    s->noise_ctx = ctx;
}
