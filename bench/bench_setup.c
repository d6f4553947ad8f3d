/*
 * bench_setup.c - the CPU time of one swarm's set-up (ds_swarm_create, ds_swarm_create_split) at
 * N agents with the paper's truncated Gaussian (mu 2, sigma 0.15), stored stencils, one thread
 * per process: in one process, and as K processes (threads of this program, each with its own
 * swarm, the transport and the gather an in-memory one through barriers that block rather than
 * spin, as tests/test_split.c's). Each process's own thread CPU time (CLOCK_THREAD_CPUTIME_ID)
 * is its share of the work whatever else runs on the machine, which a wall time under mpirun on
 * a shared machine is not (and MPI's waits spin, so an MPI rank's CPU time counts its waits too);
 * the ratio of the one-process time (the faster of a run before and one after the K processes,
 * since the first allocation of a run may pay for the kernel's compaction of huge pages) to the
 * largest share is the speed-up K quiet cores would
 * give, less the transport's own cost (an MPI_Allgatherv of N row sums and the short pairs,
 * and the t = 0 sum's fold). A benchmark, not a test: it asserts nothing but that the K
 * processes' final positions after the set-up equal the one process's, bit for bit.
 *
 * Usage: bench_setup [N] [K]   (default 10,000 agents, 2 processes)
 * Target (issue 29): >= 1.8x from 1 to 2 processes.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { MAXP = 16 };

static double cpu_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct {
    int size;
    pthread_barrier_t bar;
    const double *part[MAXP];
    size_t nloc[MAXP];
    const void *mine[MAXP];
    size_t bytes[MAXP];
} xport;

static _Thread_local int my_rank;

/* Every process's bytes in rank order (ds_split_gather_fn). */
static ds_status gather(void *ctx, const void *mine, size_t bytes, void **all, size_t *total) {
    xport *x = ctx;
    x->mine[my_rank] = mine;
    x->bytes[my_rank] = bytes;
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

/* The chunk-order fold of every process's chunks (ds_split_fn). */
static ds_status fold(void *ctx, const ds_split_info *in, const double *partial, double *sum) {
    xport *x = ctx;
    x->part[in->rank] = partial;
    x->nloc[in->rank] = in->hi - in->lo;
    pthread_barrier_wait(&x->bar);
    for (int q = 0, started = 0; q < x->size; q++)
        if (x->nloc[q]) {
            ds_split_fold(sum, x->part[q], x->nloc[q], in->count, in->count, started);
            started = 1;
        }
    pthread_barrier_wait(&x->bar);
    return DS_OK;
}

typedef struct {
    ds_params p;
    xport *x; /* NULL: one process */
    int rank;
    double cpu;
    double *pos; /* 2N after the set-up and one step */
    ds_status st;
} job;

static void *process(void *arg) {
    job *j = arg;
    ds_swarm *s = NULL;
    my_rank = j->rank;
    double t0 = cpu_now();
    j->st = j->x ? ds_swarm_create_split(&j->p, j->rank, j->x->size, fold, gather, j->x, &s)
                 : ds_swarm_create(&j->p, &s);
    j->cpu = cpu_now() - t0;
    if (j->st == DS_OK)
        j->st = ds_swarm_step(s);
    if (j->st == DS_OK)
        ds_swarm_positions(s, j->pos);
    ds_swarm_free(s);
    return NULL;
}

int main(int argc, char **argv) {
    size_t n = argc > 1 ? strtoull(argv[1], NULL, 10) : 10000;
    int k = argc > 2 ? atoi(argv[2]) : 2;
    if (n < 2 || k < 1 || k > MAXP) {
        fprintf(stderr, "usage: bench_setup [N >= 2] [K in 1 .. %d]\n", MAXP);
        return 2;
    }
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.15; /* the paper's truncated Gaussian, mu 2 */
    p.stencils = DS_STENCILS_STORED;
    p.threads = 1;
    job one = {p, NULL, 0, 0.0, malloc(2 * n * sizeof(double)), DS_OK}, jobs[MAXP];
    pthread_t th[MAXP];
    process(&one);
    xport x = {.size = k};
    pthread_barrier_init(&x.bar, NULL, (unsigned)k);
    for (int r = 0; r < k; r++) {
        jobs[r] = (job){p, &x, r, 0.0, malloc(2 * n * sizeof(double)), DS_OK};
        pthread_create(&th[r], NULL, process, &jobs[r]);
    }
    double most = 0.0, first = one.cpu;
    int ok = one.st == DS_OK, same = 1;
    for (int r = 0; r < k; r++)
        pthread_join(th[r], NULL);
    process(&one); /* again after the split: the order's effect (the page cache, huge pages) */
    ok = ok && one.st == DS_OK;
    printf("# set-up of N = %zu, truncated Gaussian mu 2 sigma 0.15, stored stencils, 1 thread "
           "per process; thread CPU seconds\n",
           n);
    printf("1 process: %.3f s before the split processes, %.3f s after\n", first, one.cpu);
    one.cpu = first < one.cpu ? first : one.cpu;
    for (int r = 0; r < k; r++) {
        ok = ok && jobs[r].st == DS_OK;
        same = same && ok && !memcmp(one.pos, jobs[r].pos, 2 * n * sizeof(double));
        most = jobs[r].cpu > most ? jobs[r].cpu : most;
        printf("process %d of %d: %.3f s\n", r, k, jobs[r].cpu);
        free(jobs[r].pos);
    }
    printf("speed-up 1 -> %d (the faster 1 process / largest share): %.2fx; after one step every "
           "process "
           "%s\n",
           k, most > 0.0 ? one.cpu / most : 0.0, same ? "bit-identical" : "DIFFERENT");
    pthread_barrier_destroy(&x.bar);
    free(one.pos);
    return ok && same ? 0 : 1;
}
