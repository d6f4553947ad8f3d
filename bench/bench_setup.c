/*
 * bench_setup.c - the set-up of one swarm (ds_swarm_create, ds_swarm_create_split) at N agents
 * with the paper's truncated Gaussian (mu 2, sigma 0.15), stored stencils, measured three ways
 * (issue 29, item 3: >= 1.8x from 1 to 2 threads and from 1 to 2 ranks):
 *
 * threads: the wall time (CLOCK_MONOTONIC) of ds_swarm_create on 1 thread and on K threads in
 *   this one process, R rounds alternating the two, the medians of the rounds after the first
 *   and their ratio; the process's user + system CPU seconds of each creation (the total work:
 *   if it grows with the threads, they contend for something: a shared cache line, memory, the
 *   kernel's page faults); and the busiest thread's CPU seconds (/proc/self/task/<tid>/schedstat,
 *   waiting threads asleep: OMP_WAIT_POLICY=passive, which main sets and re-executes for), whose
 *   ratio is the wall ratio K idle cores would give. The first round is shown apart: the first
 *   creation of a process may pay for the hypervisor's first touch of the pages it is given (a
 *   virtual machine's freed memory goes back to the host, and its next first touch costs the
 *   system time of a host fault: 0.4 - 0.7 s at N = 10^4 here).
 * processes: K processes (threads of this program, each with its own swarm and one thread, the
 *   transport and the gather an in-memory one through barriers that block rather than spin, as
 *   tests/test_split.c's); each one's own thread CPU time (CLOCK_THREAD_CPUTIME_ID) is its share
 *   of the work whatever else runs on the machine; the median over R rounds of the one-process
 *   time over the largest share is the speed-up K quiet cores would give, less the transport
 *   (and less the page faults' contention: these processes share one address space).
 * ceiling: two reference loops without dependences, timed as the set-up (medians of R rounds
 *   of 1 and K threads, static shares, wall and busiest thread's CPU): "memory", the set-up's two
 *   large arrays (the stencils and the history ring, in huge pages as the set-up has them,
 *   ds__alloc_huge) first touched by a write and then read once; "compute", a register-only
 *   chain of MADDS dependent multiply-adds per element. Their ratios are the machine's own
 *   ceiling for 1 -> K threads; the set-up's ratio over theirs says how much of it it reaches.
 * mpi (built with MPI only; run as mpirun -n K bench_setup --mpi [N] [R]): the set-up inside
 *   each rank with the command line's transport (cli/mpi_run.c), one thread per rank: from
 *   MPI_Init done to the set-up done in the first round, from a barrier in the later ones, the
 *   largest over the ranks (wall, and the busiest rank's thread CPU time, in which MPI's
 *   spinning waits count); and MPI_Init's own time. With BENCH_T0 (date +%s.%N before mpirun)
 *   in the environment, also the launch: from then to the last rank's main.
 *
 * A benchmark, not a test: it asserts only that every way's final positions after one step equal
 * the one-thread process's, bit for bit (exit code 1 otherwise).
 *
 * Usage: bench_setup [N] [K] [R]   (default 10,000 agents, 2 threads/processes, 5 rounds)
 *        mpirun -n K bench_setup --mpi [N] [R]
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "bench_util.h"
#include "delayswarm.h"
#include "swarm_internal.h"

#include <dirent.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>

#ifdef DS_HAVE_MPI
#include "mpi_run.h"
#include <mpi.h>
#endif

enum { MAXP = 16, MAXR = 64 };

static int cmp_fn(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The median of v[0 .. n) (sorted in place). */
static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, cmp_fn);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The process's user + system CPU seconds so far. */
static double process_cpu(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

/* Every thread's CPU seconds so far (Linux: /proc/self/task/<tid>/schedstat, nanoseconds on the
 * CPU), by thread id; returns the count (at most MAXT). */
enum { MAXT = 64 };
typedef struct {
    long tid[MAXT];
    double run[MAXT];
    int n;
} threads_cpu;

static void threads_cpu_now(threads_cpu *t) {
    DIR *d = opendir("/proc/self/task");
    struct dirent *e;
    t->n = 0;
    while (d && (e = readdir(d)) && t->n < MAXT) {
        char path[300];
        unsigned long long ns;
        if (e->d_name[0] == '.')
            continue;
        snprintf(path, sizeof path, "/proc/self/task/%.32s/schedstat", e->d_name);
        FILE *f = fopen(path, "r");
        if (f && fscanf(f, "%llu", &ns) == 1) {
            t->tid[t->n] = atol(e->d_name);
            t->run[t->n++] = 1e-9 * (double)ns;
        }
        if (f)
            fclose(f);
    }
    if (d)
        closedir(d);
}

/* The most CPU seconds any one thread spent from a to b: the critical path on idle cores, when
 * waiting threads sleep (OMP_WAIT_POLICY=passive, which main sees to). */
static double threads_cpu_most(const threads_cpu *a, const threads_cpu *b) {
    double most = 0.0;
    for (int i = 0; i < b->n; i++) {
        double before = 0.0;
        for (int q = 0; q < a->n; q++)
            before = a->tid[q] == b->tid[i] ? a->run[q] : before;
        most = b->run[i] - before > most ? b->run[i] - before : most;
    }
    return most;
}

static ds_params setup_params(size_t n, int threads) {
    ds_params p = ds_params_default();
    p.n = n;
    p.delay.sigma = 0.15; /* the paper's truncated Gaussian, mu 2 */
    p.stencils = DS_STENCILS_STORED;
    p.threads = threads;
    return p;
}

/* One step after the set-up and the positions (2N); frees s. */
static ds_status step_positions(ds_swarm *s, ds_status st, double *pos) {
    if (st == DS_OK)
        st = ds_swarm_step(s);
    if (st == DS_OK)
        ds_swarm_positions(s, pos);
    ds_swarm_free(s);
    return st;
}

/* ---------------------------------------------------------------- threads, one process */

typedef struct {
    double wall, cpu, most; /* wall, the process's CPU, the busiest thread's CPU */
    ds_status st;
} timed;

/* One creation on `threads` threads, timed; with pos, one step and the positions after. */
static timed create_timed(size_t n, int threads, double *pos, size_t *ring_doubles) {
    const ds_params p = setup_params(n, threads);
    ds_swarm *s = NULL;
    threads_cpu a, b;
    threads_cpu_now(&a);
    const double c0 = process_cpu(), t0 = bench_wall_now();
    timed r = {0.0, 0.0, 0.0, ds_swarm_create(&p, &s)};
    r.wall = bench_wall_now() - t0;
    r.cpu = process_cpu() - c0;
    threads_cpu_now(&b);
    r.most = threads_cpu_most(&a, &b);
    if (r.st == DS_OK && ring_doubles)
        *ring_doubles = n * 4 * s->pairs.L;
    if (pos)
        r.st = step_positions(s, r.st, pos);
    else
        ds_swarm_free(s);
    return r;
}

/* The 1 and k thread creations, R rounds alternating, their ratios (wall, busiest thread's CPU)
 * in ratio[0], ratio[1]; returns 0 if one failed or differed. */
static int bench_threads(size_t n, int k, int rounds, double *ref_pos, size_t *ring,
                         double ratio[2]) {
    double w1[MAXR], wk[MAXR], c1[MAXR], ck[MAXR], b1[MAXR], bk[MAXR];
    double *pos = malloc(2 * n * sizeof *pos);
    int ok = pos != NULL, same = 1;
    timed first1 = {0}, firstk = {0};
    for (int r = 0; ok && r < rounds; r++) {
        timed a = create_timed(n, 1, r == 0 ? ref_pos : NULL, ring);
        timed b = create_timed(n, k, r == 0 ? pos : NULL, NULL);
        ok = a.st == DS_OK && b.st == DS_OK;
        if (r == 0) {
            same = ok && !memcmp(ref_pos, pos, 2 * n * sizeof *pos);
            first1 = a;
            firstk = b;
        }
        w1[r] = a.wall, wk[r] = b.wall, c1[r] = a.cpu, ck[r] = b.cpu, b1[r] = a.most;
        bk[r] = b.most;
    }
    free(pos);
    if (!ok) {
        printf("threads: a creation failed\n");
        return 0;
    }
    const int m = rounds > 1 ? rounds - 1 : 1, o = rounds > 1; /* the later rounds */
    const double m1 = median(w1 + o, m), mk = median(wk + o, m);
    ratio[0] = mk > 0.0 ? m1 / mk : 0.0;
    printf("threads: first round 1 thread %.3f s (cpu %.3f s), %d threads %.3f s (cpu %.3f s)\n",
           first1.wall, first1.cpu, k, firstk.wall, firstk.cpu);
    printf("threads: median of %d rounds, wall 1 thread %.3f s, %d threads %.3f s: %.2fx; "
           "process cpu %.3f / %.3f s; after one step %s\n",
           m, m1, k, mk, ratio[0], median(c1 + o, m), median(ck + o, m),
           same ? "bit-identical" : "DIFFERENT");
    const double q1 = median(b1 + o, m), qk = median(bk + o, m);
    ratio[1] = qk > 0.0 ? q1 / qk : 0.0;
    printf("threads: median busiest thread's cpu, 1 thread %.3f s, %d threads %.3f s: %.2fx (the "
           "wall ratio on %d idle cores)\n",
           q1, k, qk, ratio[1], k);
    return same;
}

/* ---------------------------------------------------------------- processes as threads */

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
    xport *x;
    int rank;
    double cpu;
    double *pos; /* 2N after the set-up and one step */
    ds_status st;
} job;

static void *process(void *arg) {
    job *j = arg;
    ds_swarm *s = NULL;
    my_rank = j->rank;
    double t0 = bench_cpu_now();
    ds_status st = ds_swarm_create_split(&j->p, j->rank, j->x->size, fold, gather, j->x, &s);
    j->cpu = bench_cpu_now() - t0;
    j->st = step_positions(s, st, j->pos);
    return NULL;
}

/* One process (a thread of its own, one swarm thread) and then k, R rounds: the medians of the
 * one process's CPU time and of the largest share. */
static int bench_processes(size_t n, int k, int rounds, const double *ref_pos) {
    double one[MAXR], most[MAXR];
    int ok = 1, same = 1;
    xport x = {.size = k};
    pthread_barrier_init(&x.bar, NULL, (unsigned)k);
    for (int r = 0; ok && r < rounds; r++) {
        timed a = create_timed(n, 1, NULL, NULL); /* the calling thread: its CPU alone */
        one[r] = a.cpu;
        ok = a.st == DS_OK;
        job jobs[MAXP];
        pthread_t th[MAXP];
        for (int q = 0; q < k; q++) {
            jobs[q] = (job){setup_params(n, 1), &x, q, 0.0, malloc(2 * n * sizeof(double)), 1};
            pthread_create(&th[q], NULL, process, &jobs[q]);
        }
        most[r] = 0.0;
        for (int q = 0; q < k; q++) {
            pthread_join(th[q], NULL);
            ok = ok && jobs[q].st == DS_OK && jobs[q].pos;
            same = same && ok && (r > 0 || !memcmp(ref_pos, jobs[q].pos, 2 * n * sizeof(double)));
            most[r] = jobs[q].cpu > most[r] ? jobs[q].cpu : most[r];
            free(jobs[q].pos);
        }
    }
    pthread_barrier_destroy(&x.bar);
    if (!ok) {
        printf("processes: a creation failed\n");
        return 0;
    }
    const double m1 = median(one, rounds), mk = median(most, rounds);
    printf("processes: median of %d rounds, 1 process %.3f s, largest share of %d %.3f s (thread "
           "cpu): %.2fx; after one step %s\n",
           rounds, m1, k, mk, mk > 0.0 ? m1 / mk : 0.0, same ? "bit-identical" : "DIFFERENT");
    return same;
}

/* ---------------------------------------------------------------- the machine's ceiling */

typedef struct {
    double *a;
    size_t lo, hi;
    int compute;
    double out, cpu;
} ref_part;

enum { MADDS = 6 }; /* dependent multiply-adds per element of the compute loop */
_Static_assert(MADDS == 6, "bench_ceiling's label names 6 multiply-adds");

/* Elements [lo, hi): written (first touch), then read; or the compute loop's chain. */
static void *ref_run(void *arg) {
    ref_part *r = arg;
    const double c0 = bench_cpu_now();
    double acc = 0.0;
    if (r->compute) {
        double x = 1.0 + 1e-9 * (double)r->lo;
        for (size_t i = r->lo; i < r->hi; i++)
            for (int q = 0; q < MADDS; q++)
                x = x * 0.999999999 + 1e-9;
        acc = x;
    } else {
        for (size_t i = r->lo; i < r->hi; i++)
            r->a[i] = (double)(i & 1023);
        for (size_t i = r->lo; i < r->hi; i++)
            acc += r->a[i];
    }
    r->out = acc;
    r->cpu = bench_cpu_now() - c0;
    return NULL;
}

/* One reference loop over m elements on t threads (static shares): its wall time, and the
 * busiest thread's CPU time in *most. */
static double ref_once(size_t m, int t, int compute, double *sink, double *most) {
    double *a = compute ? NULL : ds__alloc_huge(m * sizeof *a);
    *most = 0.0;
    if (!compute && !a)
        return -1.0;
    ref_part part[MAXP];
    pthread_t th[MAXP];
    const double t0 = bench_wall_now();
    for (int q = 0; q < t; q++) {
        part[q] = (ref_part){
            a, m * (size_t)q / (size_t)t, m * ((size_t)q + 1) / (size_t)t, compute, 0.0, 0.0};
        if (q)
            pthread_create(&th[q], NULL, ref_run, &part[q]);
    }
    ref_run(&part[0]);
    for (int q = 1; q < t; q++)
        pthread_join(th[q], NULL);
    const double w = bench_wall_now() - t0;
    for (int q = 0; q < t; q++) {
        *sink += part[q].out;
        *most = part[q].cpu > *most ? part[q].cpu : *most;
    }
    free(a);
    return w;
}

/* The memory and compute loops, 1 and k threads, R rounds alternating: their ratios of the
 * median wall times and of the busiest thread's CPU, against the set-up's (set_up[2]). */
static void bench_ceiling(size_t elements, int k, int rounds, const double set_up[2]) {
    double sink = 0.0;
    for (int compute = 0; compute < 2; compute++) {
        double w1[MAXR], wk[MAXR], c1[MAXR], ck[MAXR];
        for (int r = 0; r < rounds; r++) {
            w1[r] = ref_once(elements, 1, compute, &sink, &c1[r]);
            wk[r] = ref_once(elements, k, compute, &sink, &ck[r]);
        }
        const double m1 = median(w1, rounds), mk = median(wk, rounds), q = mk > 0 ? m1 / mk : 0;
        const double b1 = median(c1, rounds), bk = median(ck, rounds), qc = bk > 0 ? b1 / bk : 0;
        printf("ceiling (%s, %zu doubles%s): median wall 1 thread %.3f s, %d threads %.3f s: "
               "%.2fx (the set-up's %.2fx is %.0f%% of it); busiest thread's cpu %.3f / %.3f s: "
               "%.2fx (the set-up's %.2fx is %.0f%%)\n",
               compute ? "compute" : "memory", elements,
               compute ? ", 6 dependent multiply-adds each"
                       : ": the stencils and the ring, written then read",
               m1, k, mk, q, set_up[0], q > 0 ? 100.0 * set_up[0] / q : 0.0, b1, bk, qc, set_up[1],
               qc > 0 ? 100.0 * set_up[1] / qc : 0.0);
    }
    if (sink == 1.2345) /* keeps the loops */
        printf("\n");
}

/* ---------------------------------------------------------------- MPI ranks */

#ifdef DS_HAVE_MPI
/* The set-up in every rank with the command line's transport, one thread: R rounds, the first
 * from MPI_Init done, the others from a barrier; the largest over the ranks, on rank 0. */
static int bench_mpi(int *argc, char ***argv, size_t n, int rounds) {
    const double start = bench_clock(CLOCK_REALTIME), w0 = bench_wall_now();
    int rank, size;
    cli_mpi_begin(argc, argv, &rank, &size);
    int inited = 0, own = 0; /* not under mpirun: a singleton, initialised here */
    MPI_Initialized(&inited);
    if (!inited && (own = 1))
        MPI_Init(argc, argv);
    const double init = bench_wall_now() - w0;
    const cli_mpi_split *sp = cli_mpi_split_hooks(rank, size);
    const ds_params p = setup_params(n, 1);
    double most[MAXR], cpu[MAXR], worst_init = 0.0, first_main = 0.0;
    int ok = 1;
    for (int r = 0; r < rounds; r++) {
        if (r)
            MPI_Barrier(MPI_COMM_WORLD);
        const double t0 = r ? bench_wall_now() : w0 + init;
        ds_swarm *s = NULL;
        const double c0 = bench_cpu_now();
        ds_status st = sp ? ds_swarm_create_split(&p, rank, size, sp->fold, sp->gather, NULL, &s)
                          : ds_swarm_create(&p, &s);
        double w = bench_wall_now() - t0, c = bench_cpu_now() - c0;
        ok = ok && st == DS_OK;
        ds_swarm_free(s);
        MPI_Reduce(&w, &most[r], 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
        MPI_Reduce(&c, &cpu[r], 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    }
    MPI_Reduce(&init, &worst_init, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    MPI_Reduce(&start, &first_main, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    int all_ok = 0;
    MPI_Reduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, 0, MPI_COMM_WORLD);
    if (rank == 0) {
        const char *t0 = getenv("BENCH_T0");
        const int o = rounds > 1, m = rounds > 1 ? rounds - 1 : 1; /* the later rounds */
        printf("mpi -n %d: set-up inside the ranks (largest), from MPI_Init done %.3f s; median "
               "of %d rounds from a barrier %.3f s, busiest rank's cpu %.3f s (MPI's waits spin: "
               "counted); MPI_Init %.3f s",
               size, most[0], m, median(most + o, m), median(cpu + o, m), worst_init);
        if (t0)
            printf("; launch (mpirun to the last rank's main) %.3f s", first_main - atof(t0));
        printf("%s\n", all_ok ? "" : "; a creation FAILED");
    }
    if (own)
        MPI_Finalize();
    cli_mpi_end();
    return all_ok || rank ? 0 : 1;
}
#endif

int main(int argc, char **argv) {
    /* Waiting threads sleep, so that a thread's CPU time is its work (OpenMP reads the policy
     * when it starts: before main, hence the exec). */
    if (!getenv("OMP_WAIT_POLICY") && setenv("OMP_WAIT_POLICY", "passive", 1) == 0)
        execv("/proc/self/exe", argv);
    if (argc > 1 && !strcmp(argv[1], "--mpi")) {
#ifdef DS_HAVE_MPI
        size_t n = argc > 2 ? strtoull(argv[2], NULL, 10) : 10000;
        int rounds = argc > 3 ? atoi(argv[3]) : 3;
        if (n < 2 || rounds < 1 || rounds > MAXR) {
            fprintf(stderr, "usage: bench_setup --mpi [N >= 2] [R in 1 .. %d]\n", MAXR);
            return 2;
        }
        return bench_mpi(&argc, &argv, n, rounds);
#else
        fprintf(stderr, "bench_setup: built without MPI\n");
        return 2;
#endif
    }
    size_t n = argc > 1 ? strtoull(argv[1], NULL, 10) : 10000;
    int k = argc > 2 ? atoi(argv[2]) : 2, rounds = argc > 3 ? atoi(argv[3]) : 5;
    if (n < 2 || k < 1 || k > MAXP || rounds < 1 || rounds > MAXR) {
        fprintf(stderr, "usage: bench_setup [N >= 2] [K in 1 .. %d] [R in 1 .. %d]\n", MAXP, MAXR);
        return 2;
    }
    printf("# set-up of N = %zu, truncated Gaussian mu 2 sigma 0.15, stored stencils; 1 -> %d; "
           "load: ",
           n, k);
    fflush(stdout);
    if (system("cat /proc/loadavg") != 0)
        printf("\n");
    double *pos = malloc(2 * n * sizeof *pos), ratio[2] = {0.0, 0.0};
    size_t ring = 0;
    int ok = pos && bench_threads(n, k, rounds, pos, &ring, ratio);
    ok = ok && bench_processes(n, k, rounds, pos);
    if (ok)
        bench_ceiling(n * (n - 1) / 2 + ring, k, rounds, ratio);
    free(pos);
    return ok ? 0 : 1;
}
