/*
 * budget.c - what a run needs before it is created: the largest delay (the history ring's
 * length: the law's or matrix's bound, then every coupling's, coupling.h), whether the pair
 * stencils are regenerated instead of stored, and the memory estimate that ds_swarm_create
 * compares with the limit (limit.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "coupling.h"

#include <math.h>
#include <stdint.h>

/* One delay for every pair. */
static int d_kind_fixed(const ds_params *p) {
    return p->delay.kind == DS_DELAY_FIXED ||
           (p->delay.kind == DS_DELAY_TRUNC_GAUSS && p->delay.sigma == 0.0);
}

/* Largest delay of the law or matrix alone (the run itself uses the sample's). */
static double static_tau_bound(const ds_params *p) {
    const ds_delay_dist *d = &p->delay;
    if (d->kind == DS_DELAY_MATRIX) {
        double mx = 0.0;
        if (p->delay_matrix)
            for (size_t q = 0; q < p->n * p->n; q++)
                mx = p->delay_matrix[q] > mx ? p->delay_matrix[q] : mx;
        return mx;
    }
    if (d_kind_fixed(p))
        return d->mu;
    if (d->kind != DS_DELAY_TRUNC_GAUSS) {
        double n = (double)p->n;
        return ds__delay_upper_bound(d, n * (n - 1.0) * (ds__delays_asymmetric(p) ? 1.0 : 0.5));
    }
    double hi = d->mu + 9.0 * d->sigma;
    return hi < d->upper ? hi : d->upper;
}

double ds__tau_bound(const ds_params *p, double *travel) {
    return ds__couplings_tau_bound(p, static_tau_bound(p), travel);
}

/* Whether the stencils may be regenerated: nothing but the pair sum reads the stored ones. */
int ds__regen_allowed(const ds_params *p) {
    return p->graph == DS_GRAPH_ALL && p->switch_rate == 0.0 && p->modulation_eps == 0.0 &&
           !(p->repulsion > 0.0 && p->repulsion_delayed) && isinf(p->signal_speed);
}

/* ds_params_memory_estimate with the stencils stored (regen 0) or regenerated (1), in bytes; n
 * between 2 and UINT32_MAX. */
static double estimate_bytes(const ds_params *p, int regen) {
    double n = (double)p->n;
    double L = floor(ds__tau_bound(p, NULL) / p->dt) + 3.0 + DS__BLOCK;
    int sym = !ds__delays_asymmetric(p);
    /* The pair stencils (one double per pair and direction) and the pair sum's buffers (the
     * block, the lane buffer and, with several chunks, their partial sums), as ds__pairs_init
     * allocates them; in floating point so that an absurd n cannot overflow before it is
     * refused. */
    double np = n * (n - 1.0) / 2.0;
    double npad = n + 8.0, bw = 2.0 * DS__BLOCK;
    double partial = p->n <= UINT32_MAX ? ds__pairs_partial_bytes(p->n, p->threads)
                                        : 256.0 * npad * bw * sizeof(double);
    double stencils = regen ? ds__pairs_regen_bytes(p->n, sym, p->threads)
                            : np * sizeof(double) * (sym ? 1.0 : 2.0);
    double bytes = stencils + partial + 2.0 * npad * bw * sizeof(double);
    /* Short directed pairs (tau < B dt), listed with their weights: 52 bytes each at most, and
     * again as tiles for the vectorised kernel (205 bytes per tile of 8 receivers, built only
     * with at least 4 entries per tile: 52 bytes per entry at most; pairs.c). */
    double bdt = DS__BLOCK * p->dt, share = 0.0;
    if (d_kind_fixed(p))
        share = p->delay.mu < bdt ? 1.0 : 0.0;
    else if (p->delay.kind != DS_DELAY_MATRIX) {
        /* The short pairs' count is a sum of np independent draws with probability F: its mean
         * plus 10% and six standard deviations, and one pair (no floor of 0.1% any more, which
         * counted 1 GB of lists at N = 100,000 for a law with no mass below 16 steps). */
        const double F = ds_delay_dist_cdf(&p->delay, bdt);
        share = fmin(1.0, 1.1 * F + 6.0 * sqrt(F / np) + 1.0 / np);
    } else if (p->delay_matrix) {
        double cnt = 0.0;
        for (size_t q = 0; q < p->n * p->n; q++)
            cnt += p->delay_matrix[q] < bdt;
        share = cnt / (n * n);
    }
    bytes += 2.0 * np * share * 104.0;
    bytes += n * 4.0 * L * sizeof(double);   /* history ring */
    bytes += 8.0 * n * 2.0 * sizeof(double); /* state and scratch */
    if (p->delay.kind == DS_DELAY_MATRIX)
        bytes += n * n * sizeof(double);
    if (p->delay.kind == DS_DELAY_EMPIRICAL)
        bytes += (double)p->delay.nsamples * sizeof(double);
    /* The couplings' own (repulsion, graph links, time-varying delays, signal speed). */
    bytes = ds__couplings_bytes(p, np * sizeof(double) * (sym ? 1.0 : 2.0),
                                2.0 * np * share * 104.0, bytes);
    if (p->noise > 0.0) /* the increments of a step */
        bytes += n * 2.0 * sizeof(double);
    bytes += sizeof(struct ds_swarm) + 4096.0;
    return bytes;
}

/* The stencils regenerated: asked for, or automatic with stored ones above the limit and
 * regenerated ones within it. */
int ds__regen_use(const ds_params *p) {
    if (p->stencils == DS_STENCILS_REGENERATE)
        return 1;
    if (p->stencils != DS_STENCILS_AUTO || !ds__regen_allowed(p))
        return 0;
    const double limit = (double)ds_memory_limit(p->max_memory);
    return !(estimate_bytes(p, 0) <= limit) && estimate_bytes(p, 1) <= limit;
}

size_t ds_params_memory_estimate(const ds_params *p) {
    if (!p || p->n < 2 || !(p->dt > 0.0))
        return 0;
    /* More agents than the model allows, or a matrix too big to scan: saturated, not wrapped. */
    if (p->n > UINT32_MAX)
        return SIZE_MAX;
    double bytes = estimate_bytes(p, ds__regen_use(p));
    /* Saturates (NaN from parameters that fail ds_params_check included), so that the
     * conversion is defined: (double)SIZE_MAX is 2^64, and anything below it converts. */
    return !(bytes < (double)SIZE_MAX) ? SIZE_MAX : (size_t)bytes;
}

/* The first pair of row j of n agents (row j holds n - 1 - j pairs). */
static double first_pair(double n, size_t j) {
    const double x = (double)j;
    return x * (n - 1.0) - x * (x - 1.0) / 2.0;
}

/* As ds_swarm_set_split allocates: a split process adds its own chunks' partial sums (split.c),
 * and with stored stencils holds only its chunks' rows of them. */
size_t ds_params_memory_estimate_split(const ds_params *p, int rank, int size) {
    if (size < 1 || rank < 0 || rank >= size)
        return 0;
    size_t base = ds_params_memory_estimate(p);
    if (size == 1 || base == 0 || base == SIZE_MAX)
        return base;
    /* As ds_swarm_set_split allocates (the creation holds both buffers for a moment). */
    const size_t nch = ds__pairs_nchunks(p->n), lo = ds_split_first_chunk(nch, rank, size),
                 hi = ds_split_first_chunk(nch, rank + 1, size);
    double bytes = (double)base + (double)(hi - lo) * (double)((p->n + 7) & ~(size_t)7) * 2.0 *
                                      DS__BLOCK * sizeof(double);
    /* Stored stencils: a split creation holds only its chunks' rows (pairs.c,
     * ds__pairs_init_split), their pairs plus r0 doubles of offset, of the n (n - 1) / 2. */
    if (p->graph == DS_GRAPH_ALL && ds_params_split_field(p) == DS_PARAM_NONE &&
        !ds__regen_use(p)) {
        size_t r0, r1;
        ds__pairs_chunk_rows(p->n, lo, hi, &r0, &r1);
        const double n = (double)p->n, held = first_pair(n, r1) - first_pair(n, r0) + (double)r0;
        const double dirs = ds__delays_asymmetric(p) ? 2.0 : 1.0;
        bytes -= (n * (n - 1.0) / 2.0 - held) * dirs * sizeof(double);
    }
    return bytes < (double)SIZE_MAX ? (size_t)bytes : SIZE_MAX;
}
