/*
 * test_split.c - one run split across processes (ds_swarm_set_split) against the one-process
 * run, bit for bit. The processes are threads here, each with its own swarm from the same
 * parameters, and the transport an in-memory one written for the test from the contract alone:
 * at a barrier every process publishes its chunks' partial sums, then each folds all of them in
 * rank order with ds_split_fold. The MPI transport (cli/mpi_run.c) is tested the same way
 * through `mpirun -n K delayswarm simulate` (tests/cli_mpi.sh).
 *
 * Cases: 1 to 5 processes at N = 600 (4 chunks, so 5 leaves one without any), stored and
 * regenerated stencils, symmetric and ordered-pair draws, noise, N = 1000 (12 chunks) with 2
 * threads in each process (uniform delays throughout: cheap draws, for the sanitizer builds), a
 * checkpoint continued split 2 ways; that the transport is used (and not at a fixed delay, whose
 * O(N) sum is not split); that a fold leaving out a chunk changes the result (the comparison can
 * fail); the streamed fold of many chunks (forced at N = 1000) and the chunk rule;
 * ds_swarm_create_split and its gather (stored stencils: each process holds only its chunks'
 * rows of them, the pairs counted against an equal share of the chunks, and the split estimate
 * counts exactly those); the refusals.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"
#include "swarm_internal.h"
#include "testutil.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { MAXP = 8 };

typedef struct {
    int size;
    pthread_barrier_t bar;
    const double *part[MAXP];
    size_t nloc[MAXP];
    int calls[MAXP];
    int drop; /* >= 0: a wrong transport that leaves out this process's chunks */
    const void *mine[MAXP];
    size_t bytes[MAXP];
    int gathers[MAXP];
} xport;

/* The set-up's exchange: every process publishes its bytes, then each copies all of them in
 * rank order; its rank is found from its slot, claimed in order of arrival. */
static pthread_mutex_t slot_lock = PTHREAD_MUTEX_INITIALIZER;
static _Thread_local int my_rank;

static ds_status gather(void *ctx, const void *mine, size_t bytes, void **all, size_t *total) {
    xport *x = ctx;
    pthread_mutex_lock(&slot_lock);
    x->mine[my_rank] = mine;
    x->bytes[my_rank] = bytes;
    x->gathers[my_rank]++;
    pthread_mutex_unlock(&slot_lock);
    pthread_barrier_wait(&x->bar);
    size_t sum = 0;
    for (int q = 0; q < x->size; q++)
        sum += x->bytes[q];
    unsigned char *b = malloc(sum ? sum : 1);
    for (size_t q = 0, at = 0; b && q < (size_t)x->size; at += x->bytes[q], q++)
        memcpy(b + at, x->mine[q], x->bytes[q]);
    pthread_barrier_wait(&x->bar);
    *all = b;
    *total = sum;
    return b ? DS_OK : DS_ERR_NOMEM;
}

static ds_status fold(void *ctx, const ds_split_info *in, const double *partial, double *sum) {
    xport *x = ctx;
    x->part[in->rank] = partial;
    x->nloc[in->rank] = in->hi - in->lo;
    x->calls[in->rank]++;
    pthread_barrier_wait(&x->bar);
    int started = 0;
    for (int q = 0; q < x->size; q++) {
        if (!x->nloc[q] || q == x->drop)
            continue;
        ds_split_fold(sum, x->part[q], x->nloc[q], in->count, in->count, started);
        started = 1;
    }
    pthread_barrier_wait(&x->bar); /* nobody overwrites its partial sums before all have read */
    return DS_OK;
}

typedef struct {
    ds_params p;
    double t_end;
    xport *x;
    int rank;
    const char *ckpt; /* read this checkpoint instead of creating (continued runs) */
    int at_create;    /* ds_swarm_create_split instead of create, then set_split */
    double *out;      /* 4n: final positions, velocities */
    ds_status st;
} job;

/* The last run_split's processes: the stored stencils each holds (pairs, one direction), from
 * row held_lo on. */
static size_t held[MAXP], held_lo[MAXP];

static void *process(void *arg) {
    job *j = arg;
    ds_swarm *s = NULL;
    char msg[200];
    my_rank = j->rank;
    if (j->at_create)
        j->st = ds_swarm_create_split(&j->p, j->rank, j->x->size, fold, gather, j->x, &s);
    else
        j->st = j->ckpt ? ds_swarm_checkpoint_read(j->ckpt, 0, &s, msg, sizeof msg)
                        : ds_swarm_create(&j->p, &s);
    if (j->st == DS_OK && j->x && !j->at_create)
        j->st = ds_swarm_set_split(s, j->rank, j->x->size, fold, j->x);
    if (j->st == DS_OK && s->pairs.s) {
        const ds__pairs *pp = &s->pairs;
        held[j->rank] = pp->row_start[pp->rows_hi] - pp->row_start[pp->rows_lo];
        held_lo[j->rank] = pp->rows_lo;
    }
    ds_stop_reason why;
    if (j->st == DS_OK)
        j->st = ds_swarm_integrate(s, j->t_end, NULL, NULL, &why);
    if (j->st == DS_OK) {
        ds_swarm_positions(s, j->out);
        ds_swarm_velocities(s, j->out + 2 * ds_swarm_n(s));
    }
    ds_swarm_free(s);
    return NULL;
}

/* The run of p split `size` ways (0: not split) to t_end; every process's final state into
 * out[rank]; the transport's call count of rank 0 in *calls. Returns whether all succeeded. */
static int at_create; /* run_split's processes call ds_swarm_create_split */

static size_t gathered[MAXP]; /* the last run_split's gather: bytes of each process */
static int gather_calls;      /* and its call count summed over the processes */

static int run_split(const ds_params *p, int size, int drop, double t_end, const char *ckpt,
                     double **out, int *calls) {
    xport x = {.size = size, .drop = drop};
    job jobs[MAXP];
    pthread_t th[MAXP];
    int nproc = size ? size : 1, ok = 1;
    if (size)
        pthread_barrier_init(&x.bar, NULL, (unsigned)size);
    for (int r = 0; r < nproc; r++) {
        jobs[r] = (job){*p, t_end, size ? &x : NULL, r, ckpt, size && at_create, out[r], DS_OK};
        pthread_create(&th[r], NULL, process, &jobs[r]);
    }
    for (int r = 0; r < nproc; r++) {
        pthread_join(th[r], NULL);
        ok &= jobs[r].st == DS_OK;
    }
    if (size)
        pthread_barrier_destroy(&x.bar);
    if (calls)
        *calls = x.calls[0];
    gather_calls = 0;
    for (int r = 0; r < MAXP; r++) {
        gathered[r] = x.bytes[r];
        gather_calls += x.gathers[r];
    }
    return ok;
}

static double **states(size_t n) {
    double **o = calloc(MAXP, sizeof *o);
    for (int r = 0; r < MAXP; r++)
        o[r] = calloc(4 * n, sizeof **o);
    return o;
}

static void free_states(double **o) {
    for (int r = 0; r < MAXP; r++)
        free(o[r]);
    free(o);
}

static ds_params params(size_t n, double sigma, int draws, ds_stencils mode, int threads) {
    ds_params p = ds_params_default();
    p.n = n;
    /* Uniform on [1 - 2 sigma, 1 + 2 sigma] (cut at 0), whose draws are cheap: the Gaussian's
     * quantile made three quarters of this test's time. sigma 0: every pair tau = 1. */
    p.delay.mu = 1.0;
    if (sigma > 0.0) {
        p.delay.kind = DS_DELAY_UNIFORM;
        p.delay.lo = 1.0 - 2.0 * sigma > 0.0 ? 1.0 - 2.0 * sigma : 0.0;
        p.delay.hi = 1.0 + 2.0 * sigma;
    }
    p.asymmetric_draws = draws;
    p.stencils = mode;
    p.threads = threads;
    p.delay_seed = 11;
    p.initial_velocity = DS_VELOCITY_UNIT;
    return p;
}

/* Every split 1 .. maxp ways gives the unsplit run's final state in every process. */
static void split_case(const char *what, const ds_params *p, int maxp, double t_end) {
    size_t bytes = 4 * p->n * sizeof(double);
    double **want = states(p->n), **got = states(p->n);
    int ok = run_split(p, 0, -1, t_end, NULL, want, NULL);
    for (int size = 1; size <= maxp; size++) {
        int calls = 0, same = run_split(p, size, -1, t_end, NULL, got, &calls);
        for (int r = 0; r < size; r++)
            same = same && !memcmp(want[0], got[r], bytes);
        char name[200];
        snprintf(name, sizeof name, "%s: split %d ways, every process bit-identical", what, size);
        tu_check(ok && same && calls > 0, name, "ok %d same %d transport calls %d", ok, same,
                 calls);
    }
    free_states(want);
    free_states(got);
}

/* Saved at 0.21 (inside the second time block) split 1 way, continued split 2 ways to 0.4. */
static void checkpoint_case(void) {
    ds_params p = params(600, 0.4, 0, DS_STENCILS_STORED, 1);
    char path[600];
    snprintf(path, sizeof path, "%s/split.ckpt", tu_tmpdir());
    double **want = states(p.n), **got = states(p.n);
    int ok = run_split(&p, 0, -1, 0.4, NULL, want, NULL);
    ds_swarm *s = NULL;
    ds_stop_reason why;
    xport x = {.size = 1, .drop = -1};
    pthread_barrier_init(&x.bar, NULL, 1);
    ok = ok && ds_swarm_create(&p, &s) == DS_OK && ds_swarm_set_split(s, 0, 1, fold, &x) == DS_OK &&
         ds_swarm_integrate(s, 0.21, NULL, NULL, &why) == DS_OK &&
         ds_swarm_checkpoint_save(s, path) == DS_OK;
    ds_swarm_free(s);
    pthread_barrier_destroy(&x.bar);
    ok = ok && run_split(&p, 2, -1, 0.4, path, got, NULL);
    tu_check(ok && !memcmp(want[0], got[0], 4 * p.n * sizeof(double)) &&
                 !memcmp(want[0], got[1], 4 * p.n * sizeof(double)),
             "a checkpoint of a split run continued split 2 ways: the unsplit run's bits", "ok %d",
             ok);
    free_states(want);
    free_states(got);
}

static void sensitivity_and_fixed(void) {
    ds_params p = params(600, 0.5, 0, DS_STENCILS_STORED, 1);
    double **want = states(p.n), **got = states(p.n);
    int calls = -1;
    int ok =
        run_split(&p, 0, -1, 0.25, NULL, want, NULL) && run_split(&p, 2, 1, 0.25, NULL, got, NULL);
    tu_check(ok && memcmp(want[0], got[0], 4 * p.n * sizeof(double)) != 0,
             "a transport leaving out rank 1's chunks changes the result", "ok %d", ok);
    p.delay.kind = DS_DELAY_FIXED; /* every pair tau = mu = 1 */
    ok = run_split(&p, 0, -1, 0.25, NULL, want, NULL) &&
         run_split(&p, 3, -1, 0.25, NULL, got, &calls);
    tu_check(ok && calls == 0 && !memcmp(want[0], got[2], 4 * p.n * sizeof(double)),
             "fixed delay: the O(N) sum, no transport, same bits", "ok %d calls %d", ok, calls);
    free_states(want);
    free_states(got);
}

/* Many chunks (N above about 57,000) stream their fold, a buffer per thread (pairs.c): forced
 * at N = 1000 (12 chunks), the bits of the fold over every chunk's buffer, for 1, 2 and 3
 * threads, stored and regenerated, and split 2 ways. */
static void streamed_fold(void) {
    for (int mode = 0; mode < 2; mode++) {
        ds_params p = params(1000, 0.5, 0, mode ? DS_STENCILS_REGENERATE : DS_STENCILS_STORED, 1);
        double **want = states(p.n), **got = states(p.n);
        int ok = run_split(&p, 0, -1, 0.1, NULL, want, NULL), same = ok;
        ds__pairs_force_stream(1);
        for (int t = 1; t <= 3; t++) {
            p.threads = t;
            ok = run_split(&p, t == 3 ? 2 : 0, -1, 0.1, NULL, got, NULL);
            same = same && ok && !memcmp(want[0], got[0], 4 * p.n * sizeof(double));
        }
        ds__pairs_force_stream(0);
        tu_check(same,
                 mode ? "streamed fold, regenerated: the bits of the fold of all chunks"
                      : "streamed fold, stored: the bits of the fold of all chunks",
                 "differs for some thread count");
        free_states(want);
        free_states(got);
    }
}

/* The chunk rule: unchanged below about 57,000 agents, a chunk per 2^27 pairs above, at most
 * 256; the partial sums' memory then a buffer per thread. */
static void chunk_rule(void) {
    static const size_t n[] = {50, 1000, 2000, 4096, 20000, 56000, 60000, 100000, 1000000};
    static const size_t want[] = {1, 12, 16, 8, 8, 8, 12, 36, 256};
    int ok = 1;
    for (size_t q = 0; q < sizeof n / sizeof *n; q++)
        if (ds__pairs_nchunks(n[q]) != want[q]) {
            ok = tu_check(0, "chunk rule", "N = %zu: %zu chunks, want %zu", n[q],
                          ds__pairs_nchunks(n[q]), want[q]);
        }
    tu_check(ok, "chunks: 1, 12, 16, 8, 8, 8, 12, 36, 256 at N = 50 .. 10^6", "see above");
    tu_check(ds__pairs_partial_bytes(100000, 2) == 2.0 * 100000 * 32 * 8 &&
                 ds__pairs_partial_bytes(20000, 2) == 8.0 * 20000 * 32 * 8,
             "partial sums: 2 buffers on 2 threads at N = 100,000, 8 chunks' at 20,000", "%g %g",
             ds__pairs_partial_bytes(100000, 2), ds__pairs_partial_bytes(20000, 2));
}

/* The stored stencils of a split creation of p over size processes (held, held_lo from the
 * last run_split): every pair held once, each process's share that of its chunks (nloc of
 * nchunks, every chunk npairs / nchunks pairs to within the n - 1 of one row at either end),
 * and ds_params_memory_estimate_split counting exactly those (plus the row offset's held_lo
 * doubles) instead of all the pairs, on top of its partial sums. */
static int held_shares(const ds_params *p, int size) {
    const size_t n = p->n, np = n * (n - 1) / 2, nc = ds__pairs_nchunks(n);
    const size_t base = ds_params_memory_estimate(p), part = ((n + 7) & ~(size_t)7) * 32 * 8;
    size_t sum = 0;
    int ok = 1;
    for (int r = 0; r < size; r++) {
        const size_t nloc =
            ds_split_first_chunk(nc, r + 1, size) - ds_split_first_chunk(nc, r, size);
        const double want = (double)np * (double)nloc / (double)nc;
        sum += held[r];
        ok = ok && fabs((double)held[r] - want) <= 2.0 * (double)(n - 1);
        ok = ok && ds_params_memory_estimate_split(p, r, size) ==
                       base + nloc * part - (np - held[r] - held_lo[r]) * sizeof(double);
    }
    return ok && sum == np;
}

/* ds_swarm_create_split: the sum at t = 0 through the transport too (one call more), and with
 * regenerated stencils the pass over the pairs split by rows (each process's part a share of the
 * short pairs), the same bits; the refusals of a model that is not split. */
static void create_split(void) {
    for (int mode = 0; mode < 2; mode++) {
        /* tau in [0, 1]: a sixth short, so that the gathered parts carry them */
        ds_params p = params(600, 0.3, mode, mode ? DS_STENCILS_REGENERATE : DS_STENCILS_STORED, 1);
        p.delay.lo = 0.0;
        p.delay.hi = 1.0;
        double **want = states(p.n), **got = states(p.n);
        int later = 0, first = 0, same = 1, shares = 1;
        int ok = run_split(&p, 0, -1, 0.25, NULL, want, NULL);
        for (int size = 2; size <= 3; size++) {
            ok = ok && run_split(&p, size, -1, 0.25, NULL, got, &later);
            at_create = 1;
            ok = ok && run_split(&p, size, -1, 0.25, NULL, got, &first);
            at_create = 0;
            for (int r = 0; r < size; r++)
                same = same && !memcmp(want[0], got[r], 4 * p.n * sizeof(double));
            same = same && first == later + 1 && gather_calls == size;
            for (int r = 1; r < size && mode; r++)
                same = same && gathered[r] > 0 && gathered[r] < 2 * gathered[0];
            if (!mode)
                shares = shares && held_shares(&p, size);
        }
        tu_check(ok && same,
                 mode
                     ? "ds_swarm_create_split, regenerated: the pass and the t = 0 sum split, "
                       "2 and 3 processes, the same bits"
                     : "ds_swarm_create_split, stored: the pass (draws and stencils) and the t = 0 "
                       "sum split, 2 and 3 processes, the same bits",
                 "ok %d same %d transport calls %d, with set_split %d, gathers %d", ok, same, first,
                 later, gather_calls);
        if (!mode)
            tu_check(shares,
                     "ds_swarm_create_split, stored: each process holds the stencils of its "
                     "chunks' rows alone (1/size of the pairs, to a row), as its estimate counts",
                     "held %zu %zu %zu of %zu", held[0], held[1], held[2], p.n * (p.n - 1) / 2);
        free_states(want);
        free_states(got);
    }
    ds_params p = params(600, 0.5, 0, DS_STENCILS_STORED, 1);
    ds_swarm *s = (ds_swarm *)&p; /* must come back NULL */
    xport x = {.size = 2, .drop = -1};
    p.repulsion = 0.5;
    tu_check(ds_swarm_create_split(&p, 0, 2, fold, gather, &x, &s) == DS_ERR_INVALID && !s &&
                 ds_swarm_create_split(&p, 0, 2, NULL, NULL, NULL, &s) == DS_ERR_INVALID,
             "ds_swarm_create_split refuses repulsion and a missing transport", "refused wrongly");
}

/* The memory estimate of a split process: its chunks' partial sums on top of the one-process
 * estimate; the creation refuses a split whose share does not fit max_memory. */
static void split_estimate(void) {
    ds_params p = params(100000, 0.5, 0, DS_STENCILS_REGENERATE, 2);
    const size_t base = ds_params_memory_estimate(&p);
    const double part = 100000.0 * 32 * 8; /* one chunk: N (a multiple of 8) x 2B doubles */
    tu_check(base > 0 && ds_params_memory_estimate_split(&p, 0, 1) == base &&
                 ds_params_memory_estimate_split(&p, 0, 2) == base + (size_t)(18 * part) &&
                 ds_params_memory_estimate_split(&p, 2, 3) == base + (size_t)(12 * part) &&
                 ds_params_memory_estimate_split(&p, 0, 256) == base + (size_t)(0 * part) &&
                 ds_params_memory_estimate_split(&p, 255, 256) == base + (size_t)(1 * part),
             "split estimate: + 18 of 36 chunks' partial sums at N = 100,000 on 2 ranks (460 MB)",
             "base %zu, 2 ranks %zu", base, ds_params_memory_estimate_split(&p, 0, 2));
    tu_check(ds_params_memory_estimate_split(&p, 2, 2) == 0 &&
                 ds_params_memory_estimate_split(&p, -1, 2) == 0 &&
                 ds_params_memory_estimate_split(&p, 0, 0) == 0 &&
                 ds_params_memory_estimate_split(NULL, 0, 2) == 0,
             "split estimate: 0 for a bad rank, size or p", "accepted");
    /* N = 600 regenerated: 4 chunks, 2 per process of 2, 2 x 600 x 256 B above the one-process
     * estimate. Stored: half the stencils fewer (89,850 of 179,700 pairs, 8 bytes each: 0.72 MB)
     * less those 0.31 MB, 0.41 MB below it (the exact count: held_shares); a limit 1 byte short
     * of the share refuses it all the same. */
    ds_params q = params(600, 0.5, 0, DS_STENCILS_REGENERATE, 1);
    q.max_memory = ds_params_memory_estimate(&q) + 1000;
    ds_swarm *s = NULL, *t = (ds_swarm *)&q; /* must come back NULL */
    xport x = {.size = 2, .drop = -1};
    int ok = ds_swarm_create(&q, &s) == DS_OK;
    tu_check(ok && ds_swarm_create_split(&q, 0, 2, fold, gather, &x, &t) == DS_ERR_TOO_BIG && !t,
             "a split share beyond max_memory refused (DS_ERR_TOO_BIG) where one process fits",
             "created %d", ok);
    ds_swarm_free(s);
    q = params(600, 0.5, 0, DS_STENCILS_STORED, 1);
    const size_t one = ds_params_memory_estimate(&q),
                 share = ds_params_memory_estimate_split(&q, 0, 2);
    q.max_memory = share - 1;
    t = (ds_swarm *)&q;
    tu_check(share + 400000 < one && share + 420000 > one &&
                 ds_swarm_create_split(&q, 0, 2, fold, gather, &x, &t) == DS_ERR_TOO_BIG && !t,
             "stored stencils: a split process's estimate is below one process's by half the "
             "stencils less its partial sums, and a limit below it refused",
             "one %zu share %zu", one, share);
}

/* A swarm of p is created but refuses a split. */
static void not_split(const ds_params *p, const char *name) {
    ds_swarm *s = NULL;
    xport x = {.size = 2, .drop = -1};
    tu_check(ds_swarm_create(p, &s) == DS_OK &&
                 ds_swarm_set_split(s, 0, 2, fold, &x) == DS_ERR_INVALID,
             name, "refused or accepted wrongly");
    ds_swarm_free(s);
}

static void refusals(void) {
    ds_params p = params(50, 0.5, 0, DS_STENCILS_STORED, 1);
    ds_swarm *s = NULL;
    xport x = {.size = 2, .drop = -1};
    int ok = ds_swarm_create(&p, &s) == DS_OK;
    tu_check(ok && ds_swarm_set_split(s, 2, 2, fold, &x) == DS_ERR_INVALID &&
                 ds_swarm_set_split(s, -1, 2, fold, &x) == DS_ERR_INVALID &&
                 ds_swarm_set_split(s, 0, 0, fold, &x) == DS_ERR_INVALID &&
                 ds_swarm_set_split(s, 0, 2, NULL, NULL) == DS_ERR_INVALID &&
                 ds_swarm_set_split(NULL, 0, 1, NULL, NULL) == DS_ERR_INVALID,
             "bad rank, size or transport refused", "refused or accepted wrongly");
    tu_check(ok && ds_swarm_set_split(s, 0, 1, NULL, NULL) == DS_OK,
             "size 1 without a transport (no split) accepted", "refused or accepted wrongly");
    ds_swarm_free(s);
    p.graph = DS_GRAPH_ER;
    p.graph_p = 0.5;
    not_split(&p, "a communication graph is not split");
    p.graph = DS_GRAPH_ALL;
    p.repulsion = 0.5;
    not_split(&p, "repulsion is not split");
}

int main(void) {
    tu_tmpdir();
    split_estimate();
    ds_params p = params(600, 0.5, 0, DS_STENCILS_STORED, 1);
    split_case("N=600 symmetric, stored", &p, 5, 0.25);
    p = params(600, 0.5, 1, DS_STENCILS_REGENERATE, 1);
    split_case("N=600 ordered-pair draws, regenerated", &p, 3, 0.25);
    p = params(600, 0.3, 0, DS_STENCILS_STORED, 1);
    p.noise = 0.05;
    split_case("N=600 with noise", &p, 3, 0.25);
    p = params(1000, 0.5, 0, DS_STENCILS_STORED, 2);
    split_case("N=1000 (12 chunks), 2 threads per process", &p, 5, 0.1);
    checkpoint_case();
    streamed_fold();
    chunk_rule();
    create_split();
    sensitivity_and_fixed();
    refusals();
    return tu_finish();
}
