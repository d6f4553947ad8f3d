/*
 * bench_kfloat.c - what a float pair kernel would give (issue 29 item 2, `--precision mixed`):
 * the float variant of the production long-pair kernel (bench/kfloat/kfloat.h) against the
 * production double kernel ds__rows_avx512 in the same run, on the same stencils and ring (the
 * float ring is the double one rounded to float), and the float ring's extra writes per step.
 * A benchmark, not a test, but for its first part: --check runs only that and exits 1 on failure.
 *
 * 1. Sums. For 5 ring positions, an independent scalar oracle (the pair loop written out from the
 *    ring layout of internal.h, in double) gives each output's sum S and A = sum over its terms of
 *    |w| |x|. The production kernel must be within 2 (3 n) 2^-53 A of S (the same weights; both
 *    are double inner products of at most 3 (n - 1) terms, each within gamma_{3 (n - 1)} A of the
 *    exact sum, Higham eq. 3.5), and each float kernel within c 2^-24 A + 2 (3 n) 2^-53 A of the
 *    production kernel, c = kfloat_bound (kfloat.h: the float chains' 3 g + 2 roundings and one
 *    more for the double parts). Printed: the largest |float - double| / (u A) seen against c,
 *    and "ok" or "SUMS DIFFER".
 * 2. Speed, as bench_kvariants: 9 rounds, each kernel the same blocks (about 0.05 s each, one
 *    thread's CPU time), the order rotated; the fastest round's and the median round's ns per
 *    pair-step, and the median over rounds of the time / the production kernel's of that round.
 * 3. The ring's writes of one step alone: the float copy (kfloat_ring_write) and, for scale, the
 *    double ring's (the same loop shape as heun.c), ns per step, median of 9 rounds.
 * Usage: bench_kfloat [--check] [--sigma S] [N ...]   (default sigma 0.3, the paper run of
 * bench_step; N 50 150); delays 2 +- sigma, dt = 0.01.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "kfloat/kfloat.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__)

enum { ROUNDS = 9, BW = 2 * DS__BLOCK, NK = 9, HEADS = 5 };

static const char *const names[NK] = {
    "production (double)",  "float, flush 16",       "float, no flush",
    "float aligned, fl 16", "float aligned, no fl",  "float split, fl 16",
    "float split, no fl",   "float stored w, fl 16", "float stored w, no fl"};
static const int groups[NK] = {-1, 16, 0, 16, 0, 16, 0, 16, 0};
static const int variant[NK] = {0, 0, 0, 1, 1, 2, 2, 3, 3};

typedef struct {
    ds__pairs pp;
    double *hist, *ref, *acc;
    float *histf;
    kfloat_buf fb;
} setup;

static void release(setup *u) {
    ds__pairs_release(&u->pp);
    free(u->hist);
    free(u->histf);
    free(u->ref);
    free(u->acc);
    kfloat_buf_release(&u->fb);
}

static int make(setup *u, size_t n, double sigma) {
    memset(u, 0, sizeof *u);
    ds_delay_dist d = ds_delay_dist_default();
    d.sigma = sigma;
    if (ds__pairs_init(&u->pp, n, 0.01, 1, bench_tau_pair, &d, NULL) != DS_OK)
        return -1;
    const size_t len = n * 4 * u->pp.L, na = u->pp.npad * BW;
    u->hist = calloc(len + 8, sizeof *u->hist);
    /* 64-byte aligned, and 32 floats more: the aligned kernels read whole lines */
    u->histf = aligned_alloc(64, ((len + 32) * sizeof *u->histf + 63) / 64 * 64);
    u->ref = malloc(na * sizeof *u->ref);
    u->acc = malloc(na * sizeof *u->acc);
    if (!u->hist || !u->histf || !u->ref || !u->acc || kfloat_buf_init(&u->fb, &u->pp)) {
        release(u);
        return -1;
    }
    for (size_t q = 0; q < len; q++) {
        u->hist[q] = sin((double)q);
        u->histf[q] = (float)u->hist[q];
    }
    memset(u->histf + len, 0, 32 * sizeof *u->histf);
    return 0;
}

/* Kernel k on rows [0, n) at ring slot head into u->acc. */
static void run_kernel(setup *u, int k, size_t head) {
    if (k == 0)
        ds__rows_avx512(&u->pp, u->hist, head, 0, u->pp.n, u->acc);
    else
        kfloat_rows(&u->pp, u->histf, head, 0, u->pp.n, u->acc, &u->fb, groups[k], variant[k]);
}

/* The oracle: S and A (npad * 2B each, zeroed here) of the long pairs at ring slot head. */
static void oracle(const setup *u, size_t head, double *S, double *A) {
    const ds__pairs *pp = &u->pp;
    const size_t n = pp->n, L = pp->L, stride = 4 * L;
    memset(S, 0, pp->npad * BW * sizeof *S);
    memset(A, 0, pp->npad * BW * sizeof *A);
    for (size_t j = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++) {
            const double s = pp->s[pp->row_start[j] + (i - j - 1)];
            const int32_t m = (int32_t)s;
            if (m < DS__BLOCK)
                continue; /* a short pair: not the long kernel's */
            const double f = s - (double)m;
            const double w[3] = {-0.5 * f * (1.0 - f), f * (2.0 - f), 0.5 * (1.0 - f) * (2.0 - f)};
            const size_t off = 2 * head + 2 * (L - 2 - (size_t)m);
            const double *hj = u->hist + j * stride + off, *hi = u->hist + i * stride + off;
            for (int v = 0; v < BW; v++)
                for (int e = 0; e < 3; e++) {
                    S[BW * i + v] += w[e] * hj[v + 2 * e];
                    A[BW * i + v] += fabs(w[e]) * fabs(hj[v + 2 * e]);
                    S[BW * j + v] += w[e] * hi[v + 2 * e];
                    A[BW * j + v] += fabs(w[e]) * fabs(hi[v + 2 * e]);
                }
        }
}

/* Part 1; returns 0 when every sum is within its bound. */
static int check(setup *u, double sigma) {
    const size_t n = u->pp.n, na = u->pp.npad * BW, L = u->pp.L;
    double *S = malloc(na * sizeof *S), *A = malloc(na * sizeof *A);
    double worst[NK] = {0}, ref_worst = 0.0;
    int bad[NK] = {0};
    const double ud = 0x1p-53, uf = 0x1p-24, cd = 2.0 * 3.0 * (double)n;
    for (size_t e = 0; e < HEADS && S && A; e++) {
        const size_t head = (e * 977) % L;
        oracle(u, head, S, A);
        run_kernel(u, 0, head);
        memcpy(u->ref, u->acc, na * sizeof *u->ref);
        for (size_t q = 0; q < na; q++) {
            const double d = fabs(u->ref[q] - S[q]);
            bad[0] |= !(d <= cd * ud * A[q]);
            if (A[q] > 0.0 && d / (ud * A[q]) > ref_worst)
                ref_worst = d / (ud * A[q]);
        }
        for (int k = 1; k < NK; k++) {
            run_kernel(u, k, head);
            const double c = kfloat_bound(n, groups[k]);
            for (size_t q = 0; q < na; q++) {
                const double d = fabs(u->acc[q] - u->ref[q]);
                bad[k] |= !(d <= c * uf * A[q] + cd * ud * A[q]);
                if (A[q] > 0.0 && d / (uf * A[q]) > worst[k])
                    worst[k] = d / (uf * A[q]);
            }
        }
    }
    int fail = !S || !A;
    printf("%6zu  %4.2f  %-20s  |ref - oracle| <= %.1f u_double A (bound %.0f)  %s\n", n, sigma,
           names[0], ref_worst, cd, bad[0] ? "SUMS DIFFER" : "ok");
    fail |= bad[0];
    for (int k = 1; k < NK; k++) {
        printf("%6zu  %4.2f  %-20s  |float - ref| <= %.2f u_float A (bound %.1f)  %s\n", n, sigma,
               names[k], worst[k], kfloat_bound(n, groups[k]), bad[k] ? "SUMS DIFFER" : "ok");
        fail |= bad[k];
    }
    free(S);
    free(A);
    return fail;
}

/* Part 2. */
static void speed(setup *u, double sigma) {
    const size_t n = u->pp.n, L = u->pp.L, na = u->pp.npad * BW;
    const double pairs = (double)n * (double)(n - 1) / 2.0;
    const size_t reps = (size_t)(5e7 / pairs / DS__BLOCK / 0.5) + 1;
    double t[NK][ROUNDS], ratio[NK][ROUNDS], sink = 0.0;
    for (int r = 0; r < ROUNDS; r++) {
        for (int q = 0; q < NK; q++) {
            const int k = (q + r) % NK;
            const double t0 = bench_cpu_now();
            for (size_t e = 0; e < reps; e++) {
                run_kernel(u, k, (DS__BLOCK * e) % L);
                sink += u->acc[e % na];
            }
            t[k][r] = (bench_cpu_now() - t0) / (double)(reps * DS__BLOCK) / pairs * 1e9;
        }
        for (int k = 0; k < NK; k++)
            ratio[k][r] = t[k][r] / t[0][r];
    }
    for (int k = 0; k < NK; k++) {
        qsort(t[k], ROUNDS, sizeof t[k][0], bench_cmp_double);
        qsort(ratio[k], ROUNDS, sizeof ratio[k][0], bench_cmp_double);
        printf("%6zu  %4.2f  %-20s  min %7.4f  median %7.4f ns/ps  ratio %6.3f\n", n, sigma,
               names[k], t[k][0], t[k][ROUNDS / 2], ratio[k][ROUNDS / 2]);
    }
    if (sink == 12345.678)
        printf("#\n");
}

/* Part 3. */
static void ring_writes(setup *u, double sigma) {
    const size_t n = u->pp.n, L = u->pp.L, steps = 200000;
    double *r = malloc(2 * n * sizeof *r), t[2][ROUNDS];
    if (!r)
        return;
    for (size_t q = 0; q < 2 * n; q++)
        r[q] = cos((double)q);
    for (int k = 0; k < ROUNDS; k++)
        for (int w = 0; w < 2; w++) {
            const int which = (w + k) % 2;
            const double t0 = bench_cpu_now();
            for (size_t e = 0; e < steps; e++) {
                if (which)
                    kfloat_ring_write_double(r, n, L, e % L, u->hist);
                else
                    kfloat_ring_write(r, n, L, e % L, u->histf);
                r[e % (2 * n)] += 1e-9; /* the next step's positions differ */
            }
            t[which][k] = (bench_cpu_now() - t0) / (double)steps * 1e9;
        }
    qsort(t[0], ROUNDS, sizeof t[0][0], bench_cmp_double);
    qsort(t[1], ROUNDS, sizeof t[1][0], bench_cmp_double);
    printf("%6zu  %4.2f  ring writes per step: float copy %.1f ns (min %.1f), double ring %.1f ns "
           "(min %.1f)\n",
           n, sigma, t[0][ROUNDS / 2], t[0][0], t[1][ROUNDS / 2], t[1][0]);
    free(r);
}

int main(int argc, char **argv) {
    if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("fma")) {
        printf("# this CPU has no AVX-512F: nothing to compare\n");
        return 77; /* ctest's SKIP_RETURN_CODE for kfloat_check: skipped, not passed */
    }
    int only_check = 0, fail = 0, nn = 0;
    double sigma = 0.3;
    size_t ns[64];
    for (int q = 1; q < argc; q++) {
        if (!strcmp(argv[q], "--check"))
            only_check = 1;
        else if (!strcmp(argv[q], "--sigma") && q + 1 < argc)
            sigma = strtod(argv[++q], NULL);
        else if (nn < 64)
            ns[nn++] = (size_t)strtoul(argv[q], NULL, 10);
    }
    if (!nn) {
        ns[nn++] = 50;
        ns[nn++] = 150;
    }
    printf("# N  sigma  kernel  ...  (1 thread CPU time; ns/ps = ns per pair-step)\n");
    for (int q = 0; q < nn; q++) {
        setup u;
        if (ns[q] < 2 || make(&u, ns[q], sigma)) {
            printf("# N = %zu: set-up failed\n", ns[q]);
            fail = 1;
            continue;
        }
        fail |= check(&u, sigma);
        if (!only_check) {
            speed(&u, sigma);
            ring_writes(&u, sigma);
        }
        release(&u);
    }
    return only_check ? fail : 0;
}

#else
int main(void) {
    printf("# not an x86-64 build: nothing to compare\n");
    return 0;
}
#endif
