/*
 * test_sweep.c - the sweep engine (delayswarm_ensemble.h): the plan against its formula, the
 * signature and the first difference for every parameter (and the issue's two sweeps that used to
 * share one), a sweep run equal bit for bit to the ds_swarm run built by hand, records that do not
 * depend on the threads, the journal (resume after an interruption gives the same records, a torn
 * last line is repaired, a failed checksum, another shard or another sweep are refused, a
 * headerless journal counts as absent), the results file checked field by field, merge
 * refusals, the record tables' text forms, and the size checks.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "records.h"
#include "testutil.h"

#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>

static const double Nv[2] = {8, 10}, av[2] = {1, 2}, muv[1] = {2}, sigv[3] = {0, 0.1, 0.2};

static ds_sweep_spec small_spec(void) {
    ds_sweep_spec s = ds_sweep_spec_default();
    s.agents = Nv;
    s.n_agents = 2;
    s.coupling = av;
    s.n_coupling = 2;
    s.mu = muv;
    s.n_mu = 1;
    s.sigma = sigv;
    s.n_sigma = 3;
    s.realizations = 3;
    s.t_end = 6;
    s.dt = 0.02;
    return s;
}

/* One axis value for a spec (N = 8, one value each, R = 2, short runs). */
static ds_sweep_spec tiny_spec(const double *sigma, size_t ns) {
    ds_sweep_spec s = small_spec();
    s.n_agents = 1;
    s.n_coupling = 1;
    s.sigma = sigma;
    s.n_sigma = ns;
    s.realizations = 2;
    s.t_end = 4;
    return s;
}

static void test_plan(void) {
    ds_sweep_spec s = small_spec();
    ds_sweep *sw = NULL;
    ds_status st = ds_sweep_create(&s, &sw, NULL, NULL, 0);
    int ok = st == DS_OK && ds_sweep_total_runs(sw) == 36 && ds_sweep_points(sw) == 12;
    for (uint64_t k = 0; ok && k < 36; k++) {
        ds_params p;
        ds_run_record rec;
        ds_sweep_run_params(sw, k, &p, &rec);
        uint64_t point = k / 3, r = k % 3;
        /* sigma fastest, then mu (one value), a, N */
        ok = rec.point == (int64_t)point && rec.realization == (int64_t)r &&
             p.delay.sigma == sigv[point % 3] && p.a == av[(point / 3) % 2] &&
             p.n == (size_t)Nv[point / 6] && p.delay_seed == 1 + r && p.seed == 1 &&
             p.window_t1 == 0.8 * 6 && p.window_t2 == 6 && rec.sigma == p.delay.sigma;
    }
    ds_params p;
    ds_run_record rec;
    tu_check(ok && ds_sweep_run_params(sw, 36, &p, &rec) == DS_ERR_INVALID,
             "plan: sigma fastest, then mu, a, N; realisation r uses delay seed + r", "status %s",
             ds_strerror(st));
    ds_sweep_free(sw);
    s.per_run_initial = 1;
    s.seed = 5;
    ds_sweep_create(&s, &sw, NULL, NULL, 0);
    ds_sweep_run_params(sw, 7, &p, &rec);
    tu_check(p.seed == 12 && rec.seed == 12, "per-run initial condition: seed + run index",
             "seed %llu", (unsigned long long)p.seed);
    ds_sweep_free(sw);
}

/* ---------------------------------------------------------------- signature and diff */

typedef struct {
    const char *name; /* the parameter named first */
    ds_sweep_param param;
    void (*change)(ds_sweep_spec *s);
} variant;

static const double Nv2[2] = {8, 12}, av2[2] = {1, 2.5}, muv2[1] = {1.5}, sigv2[3] = {0, 0.1, 0.3},
                    sigv3[2] = {0, 0.1};
static void v_N(ds_sweep_spec *s) {
    s->agents = Nv2;
}
static void v_a(ds_sweep_spec *s) {
    s->coupling = av2;
}
static void v_mu(ds_sweep_spec *s) {
    s->mu = muv2;
}
static void v_sigma(ds_sweep_spec *s) {
    s->sigma = sigv2;
}
static void v_sigma_len(ds_sweep_spec *s) {
    s->sigma = sigv3;
    s->n_sigma = 2;
}
static void v_R(ds_sweep_spec *s) {
    s->realizations = 4;
}
static void v_dt(ds_sweep_spec *s) {
    s->dt = 0.01;
}
static void v_tend(ds_sweep_spec *s) {
    s->t_end = 7;
}
static void v_w1(ds_sweep_spec *s) {
    s->window_t1 = 1;
    s->window_t2 = 6;
}
static void v_w2(ds_sweep_spec *s) {
    s->window_t1 = 0.8 * 6;
    s->window_t2 = 5.5;
}
static void v_box(ds_sweep_spec *s) {
    s->box = 2;
}
static void v_dmin(ds_sweep_spec *s) {
    s->delay_min = 0.5;
}
static void v_dmax(ds_sweep_spec *s) {
    s->delay_max = 5;
}
static void v_seed(ds_sweep_spec *s) {
    s->seed = 2;
}
static void v_dseed(ds_sweep_spec *s) {
    s->delay_seed = 9;
}
static void v_imode(ds_sweep_spec *s) {
    s->per_run_initial = 1;
}
static void v_ring(ds_sweep_spec *s) {
    s->classify.ring_fraction = 0.4;
}
static void v_speed(ds_sweep_spec *s) {
    s->classify.speed_tol = 0.04;
}
static void v_align(ds_sweep_spec *s) {
    s->classify.alignment = 0.8;
}
static void v_ics(ds_sweep_spec *s) {
    s->ics = 3;
}

static const variant variants[] = {
    {"N[1]", DS_SWEEP_P_AGENTS, v_N},
    {"a[1]", DS_SWEEP_P_COUPLING, v_a},
    {"mu", DS_SWEEP_P_MU, v_mu},
    {"sigma[2]", DS_SWEEP_P_SIGMA, v_sigma},
    {"the length of sigma", DS_SWEEP_P_SIGMA, v_sigma_len},
    {"R", DS_SWEEP_P_REALIZATIONS, v_R},
    {"dt", DS_SWEEP_P_DT, v_dt},
    {"t_end", DS_SWEEP_P_T_END, v_tend},
    {"window_t1", DS_SWEEP_P_WINDOW_T1, v_w1},
    {"window_t2", DS_SWEEP_P_WINDOW_T2, v_w2},
    {"box", DS_SWEEP_P_BOX, v_box},
    {"delay_min", DS_SWEEP_P_DELAY_MIN, v_dmin},
    {"delay_max", DS_SWEEP_P_DELAY_MAX, v_dmax},
    {"seed", DS_SWEEP_P_SEED, v_seed},
    {"delay_seed", DS_SWEEP_P_DELAY_SEED, v_dseed},
    {"initial_mode", DS_SWEEP_P_INITIAL_MODE, v_imode},
    {"ring_fraction", DS_SWEEP_P_RING_FRACTION, v_ring},
    {"speed_tol", DS_SWEEP_P_SPEED_TOL, v_speed},
    {"alignment", DS_SWEEP_P_ALIGNMENT, v_align},
    {"ics", DS_SWEEP_P_ICS, v_ics},
};

static void test_signature(void) {
    ds_sweep_spec base = small_spec();
    ds_sweep *b = NULL;
    ds_sweep_create(&base, &b, NULL, NULL, 0);
    for (size_t k = 0; k < sizeof variants / sizeof variants[0]; k++) {
        ds_sweep_spec v = small_spec();
        variants[k].change(&v);
        ds_sweep *sw = NULL;
        ds_sweep_difference d;
        memset(&d, 0, sizeof d);
        ds_status st = ds_sweep_create(&v, &sw, NULL, NULL, 0);
        int differ = ds_sweep_spec_diff(&base, &v, &d);
        char name[96];
        snprintf(name, sizeof name, "%s: another signature, first difference named",
                 variants[k].name);
        tu_check(st == DS_OK && strcmp(ds_sweep_signature(sw), ds_sweep_signature(b)) != 0 &&
                     differ && d.param == variants[k].param && !strcmp(d.name, variants[k].name),
                 name, "status %s, diff %d '%s' (%s vs %s)", ds_strerror(st), differ, d.name, d.a,
                 d.b);
        ds_sweep_free(sw);
    }
    /* Not part of the signature: max_memory, the shard; the default window equals its explicit
     * form. */
    ds_sweep_spec same = small_spec();
    same.max_memory = (size_t)1 << 40;
    same.window_t1 = 0.8 * 6;
    same.window_t2 = 6;
    ds_sweep *sw = NULL;
    ds_sweep_create(&same, &sw, NULL, NULL, 0);
    ds_sweep_set_shard(sw, 1, 2);
    tu_check(!strcmp(ds_sweep_signature(sw), ds_sweep_signature(b)) &&
                 !ds_sweep_spec_diff(&base, &same, NULL),
             "same sweep: max_memory, shard and the explicit default window change nothing",
             "%s vs %s", ds_sweep_signature(sw), ds_sweep_signature(b));
    ds_sweep_free(sw);
    ds_sweep_free(b);
}

/* The issue's case: 200 values of a, dt 0.01 against dt 0.005 and seed 7 (the old signature hashed
 * a description cut at 2048 characters, so both had one signature). */
static void test_issue_case(void) {
    double a[200];
    const double N10 = 10, sg = 0.1;
    for (int k = 0; k < 200; k++)
        a[k] = 0.1 + (5.0 - 0.1) * k / 199.0;
    ds_sweep_spec s1 = ds_sweep_spec_default(), s2;
    s1.agents = &N10;
    s1.n_agents = 1;
    s1.coupling = a;
    s1.n_coupling = 200;
    s1.mu = muv;
    s1.n_mu = 1;
    s1.sigma = &sg;
    s1.n_sigma = 1;
    s1.realizations = 1;
    s1.t_end = 1;
    s2 = s1;
    s2.dt = 0.005;
    s2.seed = 7;
    ds_sweep *w1 = NULL, *w2 = NULL;
    ds_sweep_difference d;
    ds_sweep_create(&s1, &w1, NULL, NULL, 0);
    ds_sweep_create(&s2, &w2, NULL, NULL, 0);
    int differ = ds_sweep_spec_diff(&s1, &s2, &d);
    tu_check(w1 && w2 && strcmp(ds_sweep_signature(w1), ds_sweep_signature(w2)) != 0 && differ &&
                 !strcmp(d.name, "dt") && !strcmp(d.a, "0.01") && !strcmp(d.b, "0.005"),
             "issue case: 200 values of a, dt and seed differ: two signatures, dt named",
             "%s %s '%s' %s %s", w1 ? ds_sweep_signature(w1) : "-",
             w2 ? ds_sweep_signature(w2) : "-", d.name, d.a, d.b);
    ds_sweep_free(w1);
    ds_sweep_free(w2);
}

/* ---------------------------------------------------------------- runs */

static void test_run_equals_swarm(void) {
    ds_sweep_spec s = small_spec();
    ds_sweep *sw = NULL;
    ds_sweep_create(&s, &sw, NULL, NULL, 0);
    ds_run_record rec;
    uint64_t run = 22; /* point 7: N = 10, a = 1, sigma = 0.1; realisation 1 */
    ds_status st = ds_sweep_run_one(sw, run, 1, NULL, NULL, &rec);
    /* The same run from its parameters written out by hand. */
    ds_params p = ds_params_default();
    p.n = 10;
    p.a = 1;
    p.delay.mu = 2;
    p.delay.sigma = 0.1;
    p.dt = 0.02;
    p.seed = 1;
    p.delay_seed = 2;
    p.window_t1 = 0.8 * 6;
    p.window_t2 = 6;
    ds_swarm *x = NULL;
    ds_summary sm;
    ds_stop_reason why;
    ds_swarm_create(&p, &x);
    ds_swarm_integrate(x, 6, NULL, NULL, &why);
    ds_swarm_summary(x, NULL, &sm);
    tu_check(st == DS_OK && rec.mean_distance == sm.mean_distance && rec.state == (int)sm.state &&
                 rec.com_speed == sm.com_speed && rec.polarization == sm.polarization &&
                 rec.angular_momentum == sm.angular_momentum && rec.mean_speed == sm.mean_speed &&
                 rec.final_time == ds_swarm_time(x) && rec.stop_reason == (int)why && rec.n == 10 &&
                 rec.sigma == 0.1 && rec.delay_seed == 2,
             "a sweep run is the ds_swarm run of its parameters, bit for bit",
             "<dr> %.17g vs %.17g", rec.mean_distance, sm.mean_distance);
    ds_swarm_free(x);
    ds_sweep_free(sw);
}

/* The records without their wall times, in run order. */
static ds_run_record *records_of(const ds_sweep *sw, size_t *n) {
    ds_run_record *r = NULL;
    ds_sweep_records(sw, &r, n);
    for (size_t q = 0; q < *n; q++)
        r[q].wall_time = 0;
    return r;
}

static ds_run_record *sweep_with_threads(int threads, size_t *n) {
    ds_sweep_spec s = small_spec();
    ds_sweep *sw = NULL;
    ds_sweep_create(&s, &sw, NULL, NULL, 0);
    ds_sweep_exec ex = {threads, NULL, NULL, NULL};
    ds_status st = ds_sweep_run(sw, &ex);
    ds_run_record *r = st == DS_OK ? records_of(sw, n) : NULL;
    ds_sweep_free(sw);
    return r;
}

static void test_threads(void) {
    size_t n1 = 0, n2 = 0, n3 = 0;
    ds_run_record *r1 = sweep_with_threads(1, &n1), *r2 = sweep_with_threads(2, &n2),
                  *r3 = sweep_with_threads(3, &n3);
    tu_check(r1 && r2 && r3 && n1 == 36 && n2 == 36 && n3 == 36 &&
                 !memcmp(r1, r2, n1 * sizeof *r1) && !memcmp(r1, r3, n1 * sizeof *r1),
             "records do not depend on the thread count (1, 2, 3)", "n %zu %zu %zu", n1, n2, n3);
    free(r1);
    free(r2);
    free(r3);
}

/* ---------------------------------------------------------------- journal */

typedef struct {
    int stop_after, recorded;
} halt;

static int halt_now(void *ctx) {
    const halt *h = ctx;
    return h->stop_after >= 0 && h->recorded >= h->stop_after;
}

static void count_run(void *ctx, uint64_t done, uint64_t total) {
    halt *h = ctx;
    (void)total;
    h->recorded = (int)done;
}

static ds_sweep *opened(ds_sweep_spec *s, const char *out, unsigned flags, uint64_t k, uint64_t K,
                        ds_status *st, char *msg, size_t len) {
    ds_sweep *sw = NULL;
    *st = DS_ERR_INVALID;
    msg[0] = '\0';
    (void)len;
    if (ds_sweep_create(s, &sw, NULL, NULL, 0) != DS_OK)
        return NULL;
    ds_sweep_set_shard(sw, k, K);
    *st = ds_sweep_open(sw, out, flags, msg, len);
    return sw;
}

static long file_size(const char *path) {
    struct stat sb;
    return stat(path, &sb) == 0 ? (long)sb.st_size : -1;
}

static void test_resume(const char *dir) {
    char out[600], jpath[640], msg[1200];
    snprintf(out, sizeof out, "%s/j.h5", dir);
    snprintf(jpath, sizeof jpath, "%s.journal", out);
    ds_sweep_spec s = small_spec();
    ds_status st;
    size_t nfull = 0;
    ds_run_record *full = sweep_with_threads(1, &nfull);

    /* Interrupted after 5 recorded runs. */
    ds_sweep *sw = opened(&s, out, 0, 0, 1, &st, msg, sizeof msg);
    halt h = {5, 0};
    ds_sweep_exec ex = {1, halt_now, count_run, &h};
    ds_status rs = ds_sweep_run(sw, &ex);
    tu_check(st == DS_OK && rs == DS_ERR_STATE && ds_sweep_done(sw) == 5 && file_size(jpath) > 0,
             "interrupted sweep: DS_ERR_STATE, 5 runs journaled", "open %s run %s done %llu (%s)",
             ds_strerror(st), ds_strerror(rs), (unsigned long long)ds_sweep_done(sw), msg);
    ds_sweep_free(sw);

    /* A fresh start over the unfinished journal is refused. */
    sw = opened(&s, out, 0, 0, 1, &st, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && strstr(msg, "--resume"),
             "fresh sweep over an unfinished journal refused", "%s: %s", ds_strerror(st), msg);
    ds_sweep_free(sw);

    /* A torn last line (the append in flight at a kill) is dropped and cut off. */
    long before = file_size(jpath);
    FILE *f = fopen(jpath, "a");
    fputs("17,5,2,10,2,2,0.2,1,3,0.7", f);
    fclose(f);
    sw = opened(&s, out, DS_SWEEP_RESUME, 0, 1, &st, msg, sizeof msg);
    tu_check(st == DS_OK && ds_sweep_done(sw) == 5 && file_size(jpath) == before,
             "torn last line dropped and truncated on resume", "%s %s done %llu size %ld/%ld",
             ds_strerror(st), msg, sw ? (unsigned long long)ds_sweep_done(sw) : 0ull,
             file_size(jpath), before);
    ds_sweep_exec all = {2, NULL, NULL, NULL};
    rs = ds_sweep_run(sw, &all);
    size_t nres = 0;
    ds_run_record *res = records_of(sw, &nres);
    tu_check(rs == DS_OK && nres == nfull && full && !memcmp(res, full, nres * sizeof *res),
             "resume after an interruption gives the records of the uninterrupted sweep",
             "run %s n %zu", ds_strerror(rs), nres);
    free(res);
    ds_sweep_free(sw);

    /* Another sweep (dt), another shard: refused naming what differs. */
    ds_sweep_spec other = small_spec();
    other.dt = 0.01;
    sw = opened(&other, out, DS_SWEEP_RESUME, 0, 1, &st, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && strstr(msg, "dt is 0.02 there, 0.01 in this sweep"),
             "journal of another sweep refused, dt named", "%s: %s", ds_strerror(st), msg);
    ds_sweep_free(sw);
    sw = opened(&s, out, DS_SWEEP_RESUME, 1, 2, &st, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && strstr(msg, "shard 0/1, this is shard 1/2"),
             "journal of another shard refused", "%s: %s", ds_strerror(st), msg);
    ds_sweep_free(sw);

    /* A run line beyond the journal's bound (64 KiB; a record's line is under 1 KiB): damage,
     * refused naming its line, and the journal left as it was (issue 30: getline grew it). */
    before = file_size(jpath);
    f = fopen(jpath, "a");
    for (int k = 0; k < 70000; k++)
        fputc('1', f);
    fputc('\n', f);
    fclose(f);
    sw = opened(&s, out, DS_SWEEP_RESUME, 0, 1, &st, msg, sizeof msg);
    tu_check(st == DS_ERR_FORMAT && strstr(msg, "is longer than 65536 bytes"),
             "journal run line beyond 64 KiB refused", "%s: %s", ds_strerror(st), msg);
    ds_sweep_free(sw);
    tu_check(truncate(jpath, before) == 0, "journal restored", "%s", jpath);

    /* A complete line whose checksum fails: damage, refused. */
    f = fopen(jpath, "r+");
    char *text = calloc(1, 65536);
    size_t got = fread(text, 1, 65535, f);
    char *line = strstr(text, "\n10,"); /* a run line of N = 10 */
    if (line) {
        char *comma = strchr(line + 1, ',');
        comma[1] = comma[1] == '7' ? '8' : '7'; /* the point index changes */
        rewind(f);
        fwrite(text, 1, got, f);
    }
    fclose(f);
    free(text);
    sw = opened(&s, out, DS_SWEEP_RESUME, 0, 1, &st, msg, sizeof msg);
    tu_check(line && st == DS_ERR_FORMAT && strstr(msg, "fails its checksum"),
             "journal line with a failed checksum refused", "%s: %s", ds_strerror(st), msg);
    ds_sweep_free(sw);
    free(full);
    remove(jpath);
}

static void test_headerless(const char *dir) {
    char out[600], jpath[640], msg[1200];
    snprintf(out, sizeof out, "%s/h.h5", dir);
    snprintf(jpath, sizeof jpath, "%s.journal", out);
    const double sg[1] = {0};
    ds_sweep_spec s = tiny_spec(sg, 1);
    const char *bodies[3] = {"", "# delayswarm swe", "# delayswarm sweep journal 1\n# signature "};
    for (int k = 0; k < 3; k++) {
        for (unsigned flags = 0; flags <= DS_SWEEP_RESUME; flags += DS_SWEEP_RESUME) {
            FILE *f = fopen(jpath, "w");
            fputs(bodies[k], f);
            fclose(f);
            ds_status st;
            ds_sweep *sw = opened(&s, out, flags, 0, 1, &st, msg, sizeof msg);
            char name[128];
            snprintf(name, sizeof name, "journal without a complete header (%d) counts as absent%s",
                     k, flags ? " (--resume)" : "");
            tu_check(st == DS_OK && ds_sweep_done(sw) == 0, name, "%s: %s", ds_strerror(st), msg);
            ds_sweep_free(sw);
        }
    }
    FILE *f = fopen(jpath, "w");
    fputs("garbage\n", f);
    fclose(f);
    ds_status st;
    ds_sweep *sw = opened(&s, out, DS_SWEEP_RESUME, 0, 1, &st, msg, sizeof msg);
    tu_check(st == DS_ERR_FORMAT && strstr(msg, "not a delayswarm sweep journal"),
             "a file that is not a journal is refused", "%s: %s", ds_strerror(st), msg);
    ds_sweep_free(sw);
    remove(jpath);
    /* A FIFO under the journal's name (opening it would wait for a writer; /dev/zero, endless,
     * likewise): refused before it is opened, fresh or resumed (issue 30). */
    if (mkfifo(jpath, 0600) == 0) {
        for (unsigned flags = 0; flags <= DS_SWEEP_RESUME; flags += DS_SWEEP_RESUME) {
            sw = opened(&s, out, flags, 0, 1, &st, msg, sizeof msg);
            tu_check(st == DS_ERR_FORMAT && strstr(msg, "is not a regular file"),
                     "a FIFO as the journal refused", "%s: %s", ds_strerror(st), msg);
            ds_sweep_free(sw);
        }
        remove(jpath);
    }
}

/* ---------------------------------------------------------------- results files and merge */

/* A finished sweep of shard k/K written to path. */
static void write_shard(ds_sweep_spec *s, const char *path, uint64_t k, uint64_t K) {
    ds_sweep *sw = NULL;
    ds_sweep_create(s, &sw, NULL, NULL, 0);
    ds_sweep_set_shard(sw, k, K);
    ds_sweep_run(sw, NULL);
    ds_sweep_write_results(sw, path);
    ds_sweep_free(sw);
}

/* Replaces /runs of path by a copy of the run-record type without mean_distance (mode 0), with
 * state as a 4-byte string (mode 1), or by a 2-D table of run records (mode 2). */
static void damage_runs(const char *path, int mode) {
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "runs", H5P_DEFAULT);
    hid_t rt = ds__record_h5_type(&ds__run_record_type);
    hid_t t = H5Tcreate(H5T_COMPOUND, sizeof(ds_run_record));
    hid_t s4 = H5Tcopy(H5T_C_S1);
    H5Tset_size(s4, 4);
    for (int i = 0; i < H5Tget_nmembers(rt); i++) {
        char *name = H5Tget_member_name(rt, (unsigned)i);
        hid_t mt = H5Tget_member_type(rt, (unsigned)i);
        if (mode == 2 || strcmp(name, mode == 0 ? "mean_distance" : "state") != 0)
            H5Tinsert(t, name, H5Tget_member_offset(rt, (unsigned)i), mt);
        else if (mode == 1)
            H5Tinsert(t, name, H5Tget_member_offset(rt, (unsigned)i), s4);
        H5Tclose(mt);
        H5free_memory(name);
    }
    hsize_t dims[2] = {2, 2};
    hid_t sp = H5Screate_simple(mode == 2 ? 2 : 1, dims, NULL);
    hid_t d = H5Dcreate2(f, "runs", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(d);
    H5Sclose(sp);
    H5Tclose(s4);
    H5Tclose(t);
    H5Tclose(rt);
    H5Fclose(f);
}

static void test_merge(const char *dir) {
    char s0[600], s1[600], s2[600], m[600], bad[600], msg[1200];
    snprintf(s0, sizeof s0, "%s/s0.h5", dir);
    snprintf(s1, sizeof s1, "%s/s1.h5", dir);
    snprintf(s2, sizeof s2, "%s/s2.h5", dir);
    snprintf(m, sizeof m, "%s/m.h5", dir);
    snprintf(bad, sizeof bad, "%s/bad.h5", dir);
    const double sg[2] = {0, 0.2};
    ds_sweep_spec s = tiny_spec(sg, 2), t = s;
    t.dt = 0.01;
    write_shard(&s, s0, 0, 2);
    write_shard(&s, s1, 1, 2);
    write_shard(&t, s2, 1, 2);
    uint64_t present = 0, total = 0;
    size_t which = 99;
    const char *good[2] = {s1, s0};
    ds_status st = ds_sweep_merge(good, 2, m, NULL, &present, &total, &which, msg, sizeof msg);
    ds_sweep *back = NULL;
    ds_status lt = ds_sweep_load(m, &back, msg, sizeof msg);
    tu_check(st == DS_OK && present == 4 && total == 4 && lt == DS_OK && ds_sweep_done(back) == 4 &&
                 !ds_sweep_spec_diff(&s, ds_sweep_get_spec(back), NULL),
             "two shards merge; the merged file holds the sweep's parameters", "%s %s: %s",
             ds_strerror(st), ds_strerror(lt), msg);
    ds_sweep_free(back);
    const char *other[2] = {s0, s2};
    st = ds_sweep_merge(other, 2, m, NULL, &present, &total, &which, msg, sizeof msg);
    char want[1300];
    snprintf(want, sizeof want, "belongs to another sweep: dt is 0.01 there, 0.02 in %s", s0);
    tu_check(st == DS_ERR_INVALID && which == 1 && !strcmp(msg, want),
             "merge refuses another sweep, naming dt and the first file", "%s %zu: %s",
             ds_strerror(st), which, msg);
    const char *twice[2] = {s0, s0};
    st = ds_sweep_merge(twice, 2, m, NULL, &present, &total, &which, msg, sizeof msg);
    snprintf(want, sizeof want, "run 0 is also in '%s'", s0);
    tu_check(st == DS_ERR_INVALID && which == 1 && !strcmp(msg, want),
             "merge refuses a run present twice, naming its number and file", "%s: %s",
             ds_strerror(st), msg);
    const char *names[3] = {"has no field 'mean_distance'", "field 'state' has the wrong type",
                            "not a one-dimensional table"};
    for (int mode = 0; mode < 3; mode++) {
        write_shard(&s, bad, 0, 1);
        damage_runs(bad, mode);
        back = NULL;
        lt = ds_sweep_load(bad, &back, msg, sizeof msg);
        const char *pair[2] = {s0, bad};
        st = ds_sweep_merge(pair, 2, m, NULL, &present, &total, &which, msg, sizeof msg);
        char name[128];
        snprintf(name, sizeof name, "results file refused: %s", names[mode]);
        tu_check(lt == DS_ERR_FORMAT && !back && st == DS_ERR_FORMAT && which == 1 &&
                     strstr(msg, names[mode]),
                 name, "%s %s: %s", ds_strerror(lt), ds_strerror(st), msg);
    }
    /* The public reader refuses it too (it used to read zeros from uninitialised memory). */
    ds_run_record *runs = NULL;
    size_t nr = 0;
    tu_check(ds_results_read(bad, &runs, &nr, NULL, 0, NULL, 0, NULL) == DS_ERR_FORMAT && !runs,
             "ds_results_read refuses a 2-D /runs", "read %zu", nr);
    remove(s0);
    remove(s1);
    remove(s2);
    remove(m);
    remove(bad);
}

/* ---------------------------------------------------------------- records and sizes */

static void test_records(void) {
    ds_run_record r, back;
    memset(&r, 0, sizeof r);
    r.run = 12345678901;
    r.point = 7;
    r.realization = 3;
    r.n = 50;
    r.a = 1.0 / 3.0;
    r.mu = 2;
    r.sigma = 0.1;
    r.seed = UINT64_MAX;
    r.delay_seed = 4;
    r.mean_distance = 0.7071067811865476;
    r.state = DS_STATE_ROTATING;
    r.stop_reason = DS_STOP_DIVERGED;
    r.com_speed = 1e-300;
    r.polarization = -0.0;
    r.angular_momentum = -5.5e10;
    r.mean_speed = 1;
    r.final_time = 300;
    r.wall_time = 0.123456789;
    char line[2048], msg[128];
    int w = ds__record_journal_format(&ds__run_record_type, &r, line, sizeof line);
    int used = ds__record_journal_parse(&ds__run_record_type, line, &back);
    tu_check(w > 0 && used == w && !memcmp(&r, &back, sizeof r),
             "journal form of a run record round-trips exactly", "%s", line);
    FILE *f = tmpfile();
    ds__record_csv_header(f, &ds__run_record_type);
    ds__record_csv_row(f, &ds__run_record_type, &r);
    rewind(f);
    char head[1024] = "", row[1024] = "";
    fgets(head, sizeof head, f);
    fgets(row, sizeof row, f);
    fclose(f);
    ds_status st = ds__record_csv_parse(&ds__run_record_type, row, &back, msg, sizeof msg);
    back.wall_time = r.wall_time; /* %.6f in the CSV */
    tu_check(!strcmp(head, "run,point,realization,N,a,mu,sigma,seed,delay_seed,mean_distance,"
                           "state,com_speed,polarization,angular_momentum,mean_speed,final_time,"
                           "stop_reason,ring_time,compact_time,ring_exits,compact_exits,ic,"
                           "wall_time\n") &&
                 strstr(row, ",rotating,") && strstr(row, ",diverged,0,0,0,0,0,0.123457\n") &&
                 st == DS_OK && !memcmp(&r, &back, sizeof r),
             "CSV: the documented columns; a row reads back", "%s%s", head, row);
    tu_check(ds__record_csv_parse(&ds__run_record_type, "1,2,3", &back, msg, sizeof msg) ==
                     DS_ERR_FORMAT &&
                 strstr(msg, "column N"),
             "CSV reader names the first missing column", "%s", msg);
}

static void test_sizes(void) {
    const double sg[1] = {0};
    ds_sweep_spec s = tiny_spec(sg, 1);
    ds_sweep *sw = NULL;
    ds_sweep_param field = DS_SWEEP_P_NONE;
    char msg[512];
    s.realizations = UINT64_MAX;
    ds_status st = ds_sweep_create(&s, &sw, &field, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && field == DS_SWEEP_P_REALIZATIONS && !sw,
             "R = 2^64 - 1 refused before any allocation", "%s %d: %s", ds_strerror(st), field,
             msg);
    double *many = calloc(200000, sizeof *many);
    s.realizations = 10000;
    s.sigma = many;
    s.n_sigma = 200000; /* 2e9 runs */
    st = ds_sweep_create(&s, &sw, &field, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && field == DS_SWEEP_P_REALIZATIONS,
             "2e9 runs refused (more than DS_SWEEP_MAX_RUNS)", "%s: %s", ds_strerror(st), msg);
    free(many);
    s = tiny_spec(sg, 1);
    s.max_memory = 1000;
    st = ds_sweep_create(&s, &sw, &field, msg, sizeof msg);
    tu_check(st == DS_ERR_TOO_BIG && field == DS_SWEEP_P_MAX_MEMORY,
             "a point above max_memory refused up front", "%s: %s", ds_strerror(st), msg);
    s = tiny_spec(sg, 1);
    s.dt = 3 * s.t_end; /* round(t_end / dt) = 0 steps */
    st = ds_sweep_create(&s, &sw, &field, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && field == DS_SWEEP_P_T_END,
             "a point with no step refused, naming t_end", "%s %s: %s", ds_strerror(st),
             ds_sweep_param_name(field), msg);
}

/* ---------------------------------------------------------------- the model and extra axes */

static const double rep_v[2] = {0, 0.2}, alpha_v[2] = {1, 1.5};
static const ds_sweep_axis two_axes[2] = {{"repulsion", rep_v, 2}, {"alpha", alpha_v, 2}};

/* N = 8, sigma 0 and 0.2, R = 2, a non-default model, repulsion and alpha as extra axes. */
static ds_sweep_spec axes_spec(void) {
    static const double sg[2] = {0, 0.2};
    ds_sweep_spec s = tiny_spec(sg, 2);
    s.model.beta = 0.8;
    s.model.repulsion_length = 0.3;
    s.model.asymmetric_draws = 1;
    s.axes = two_axes;
    s.n_axes = 2;
    return s;
}

/* The run of these parameters made with ds_swarm directly. */
static int swarm_run(const ds_params *p, double t_end, const ds_run_record *rec) {
    ds_swarm *x = NULL;
    ds_summary sm;
    ds_stop_reason why;
    if (ds_swarm_create(p, &x) != DS_OK)
        return 0;
    ds_swarm_integrate(x, t_end, NULL, NULL, &why);
    ds_swarm_summary(x, NULL, &sm);
    int same = rec->mean_distance == sm.mean_distance && rec->state == (int)sm.state &&
               rec->com_speed == sm.com_speed && rec->polarization == sm.polarization &&
               rec->angular_momentum == sm.angular_momentum && rec->mean_speed == sm.mean_speed &&
               rec->final_time == ds_swarm_time(x) && rec->stop_reason == (int)why;
    ds_swarm_free(x);
    return same;
}

/* A non-default model (a uniform law with its own moments, asymmetric draws, alpha, beta,
 * repulsion): the sweep's run is the ds_swarm run of those parameters, written by hand. */
static void test_model_run(void) {
    const double none[1] = {0};
    ds_sweep_spec s = tiny_spec(none, 1);
    s.n_mu = s.n_sigma = 0; /* the law's own mean and sd */
    s.model.delay.kind = DS_DELAY_UNIFORM;
    s.model.delay.lo = 1.0;
    s.model.delay.hi = 2.5;
    s.model.asymmetric_draws = 1;
    s.model.alpha = 1.3;
    s.model.beta = 0.8;
    s.model.repulsion = 0.05;
    s.model.repulsion_length = 0.4;
    ds_sweep *sw = NULL;
    ds_run_record rec;
    ds_status st = ds_sweep_create(&s, &sw, NULL, NULL, 0);
    ds_status rs = st == DS_OK ? ds_sweep_run_one(sw, 1, 1, NULL, NULL, &rec) : st;
    ds_params p = ds_params_default();
    p.n = 8;
    p.a = 1;
    p.dt = 0.02;
    p.delay_seed = 2;
    p.window_t1 = 0.8 * 4;
    p.window_t2 = 4;
    p.delay.kind = DS_DELAY_UNIFORM;
    p.delay.lo = 1.0;
    p.delay.hi = 2.5;
    p.asymmetric_draws = 1;
    p.alpha = 1.3;
    p.beta = 0.8;
    p.repulsion = 0.05;
    p.repulsion_length = 0.4;
    tu_check(rs == DS_OK && swarm_run(&p, 4, &rec) && rec.mu == 1.75 &&
                 fabs(rec.sigma - 1.5 / sqrt(12.0)) < 1e-15,
             "a sweep run with a non-default model is the ds_swarm run, bit for bit; mu and "
             "sigma record the law's own mean and sd",
             "%s %s mu %.17g sigma %.17g", ds_strerror(st), ds_strerror(rs), rec.mu, rec.sigma);
    ds_sweep_free(sw);
    /* A gamma law moved to each sigma at its own mean (ds_delay_dist_with_moments). */
    static const double sg[2] = {0.3, 0.6};
    s = tiny_spec(sg, 2);
    s.n_mu = 0;
    s.model.delay.kind = DS_DELAY_GAMMA;
    ds_sweep_create(&s, &sw, NULL, NULL, 0);
    rs = sw ? ds_sweep_run_one(sw, 3, 1, NULL, NULL, &rec) : DS_ERR_INVALID;
    p.delay = ds_delay_dist_default();
    p.delay.kind = DS_DELAY_GAMMA;
    ds_delay_dist moved;
    ds_param_id id;
    ds_delay_dist_with_moments(&p.delay, ds_delay_dist_mean(&p.delay), 0.6, &moved, &id, NULL, 0);
    p.delay = moved;
    p.asymmetric_draws = 0;
    p.alpha = p.beta = 1;
    p.repulsion = 0;
    p.repulsion_length = 0.5;
    tu_check(rs == DS_OK && swarm_run(&p, 4, &rec) && rec.sigma == 0.6 && rec.mu == 2.0,
             "sigma axis of a gamma law: the law moved to that sd at its own mean", "%s mu %g",
             ds_strerror(rs), rec.mu);
    ds_sweep_free(sw);
}

/* Extra axes: the plan (outermost, in order), each run the swarm of its values. */
static void test_axes_plan(void) {
    ds_sweep_spec s = axes_spec();
    ds_sweep *sw = NULL;
    ds_status st = ds_sweep_create(&s, &sw, NULL, NULL, 0);
    int ok = st == DS_OK && ds_sweep_total_runs(sw) == 16 && ds_sweep_points(sw) == 8;
    for (uint64_t k = 0; ok && k < 16; k++) {
        ds_params p;
        ds_run_record rec;
        double v[2];
        uint64_t point = k / 2;
        ds_sweep_run_params(sw, k, &p, &rec);
        ds_sweep_axis_values(sw, point, v);
        /* sigma fastest (2 values), then mu, a, N (one each), repulsion, alpha */
        ok = p.delay.sigma == (point % 2 ? 0.2 : 0.0) && p.repulsion == rep_v[(point / 2) % 2] &&
             p.alpha == alpha_v[point / 4] && v[0] == p.repulsion && v[1] == p.alpha &&
             p.beta == 0.8 && p.repulsion_length == 0.3 && p.asymmetric_draws == 1 &&
             p.delay_seed == 1 + k % 2;
    }
    tu_check(ok, "extra axes: slowest, in the order given; the model's other fields kept",
             "status %s", ds_strerror(st));
    ds_run_record rec;
    ds_params p;
    ds_status rs = sw ? ds_sweep_run_one(sw, 13, 1, NULL, NULL, &rec) : DS_ERR_INVALID;
    if (sw)
        ds_sweep_run_params(sw, 13, &p, &rec);
    ds_run_record again = rec;
    rs = sw && rs == DS_OK ? ds_sweep_run_one(sw, 13, 1, NULL, NULL, &again) : rs;
    tu_check(rs == DS_OK && p.repulsion == 0.2 && p.alpha == 1.5 && swarm_run(&p, 4, &again),
             "an extra axis's run is the ds_swarm run at that value", "%s", ds_strerror(rs));
    ds_sweep_free(sw);
    /* Without extra axes and with the default model: the plan of format 2 (test_plan) and the
     * same records as before (tests/golden_outputs.sh). */
}

static ds_run_record *axes_sweep(int threads, size_t *n) {
    ds_sweep_spec s = axes_spec();
    ds_sweep *sw = NULL;
    ds_sweep_create(&s, &sw, NULL, NULL, 0);
    ds_sweep_exec ex = {threads, NULL, NULL, NULL};
    ds_status st = sw ? ds_sweep_run(sw, &ex) : DS_ERR_INVALID;
    ds_run_record *r = st == DS_OK ? records_of(sw, n) : NULL;
    ds_sweep_free(sw);
    return r;
}

static void test_axes_threads_resume(const char *dir) {
    size_t n1 = 0, n2 = 0;
    ds_run_record *r1 = axes_sweep(1, &n1), *r2 = axes_sweep(2, &n2);
    tu_check(r1 && r2 && n1 == 16 && n2 == 16 && !memcmp(r1, r2, n1 * sizeof *r1),
             "extra axes: 1 and 2 threads give the same records", "n %zu %zu", n1, n2);
    char out[600], msg[1200];
    snprintf(out, sizeof out, "%s/ax.h5", dir);
    ds_sweep_spec s = axes_spec();
    ds_status st;
    ds_sweep *sw = opened(&s, out, 0, 0, 1, &st, msg, sizeof msg);
    halt h = {5, 0};
    ds_sweep_exec ex = {1, halt_now, count_run, &h};
    ds_status rs = sw ? ds_sweep_run(sw, &ex) : DS_ERR_INVALID;
    ds_sweep_free(sw);
    sw = opened(&s, out, DS_SWEEP_RESUME, 0, 1, &st, msg, sizeof msg);
    uint64_t resumed = sw ? ds_sweep_done(sw) : 0;
    ds_status rs2 = sw && st == DS_OK ? ds_sweep_run(sw, NULL) : st;
    size_t nr = 0;
    ds_run_record *res = rs2 == DS_OK ? records_of(sw, &nr) : NULL;
    tu_check(rs == DS_ERR_STATE && resumed == 5 && res && nr == 16 && r1 &&
                 !memcmp(res, r1, nr * sizeof *res),
             "extra axes: resume after an interruption gives the uninterrupted records",
             "%s %s resumed %llu: %s", ds_strerror(rs), ds_strerror(rs2),
             (unsigned long long)resumed, msg);
    ds_sweep_free(sw);
    free(res);
    /* Another alpha value, or another model beta: refused naming it. */
    static const double alpha2[2] = {1, 1.25};
    const ds_sweep_axis other_axes[2] = {{"repulsion", rep_v, 2}, {"alpha", alpha2, 2}};
    ds_sweep_spec o = axes_spec();
    o.axes = other_axes;
    sw = opened(&o, out, DS_SWEEP_RESUME, 0, 1, &st, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && strstr(msg, "alpha[1] is 1.5 there, 1.25 in this sweep"),
             "journal of another axis value refused, alpha[1] named", "%s: %s", ds_strerror(st),
             msg);
    ds_sweep_free(sw);
    o = axes_spec();
    o.model.beta = 0.9;
    sw = opened(&o, out, DS_SWEEP_RESUME, 0, 1, &st, msg, sizeof msg);
    tu_check(st == DS_ERR_INVALID && strstr(msg, "beta is 0.8 there, 0.9 in this sweep"),
             "journal of another model parameter refused, beta named", "%s: %s", ds_strerror(st),
             msg);
    ds_sweep_free(sw);
    free(r1);
    free(r2);
    char jpath[640];
    snprintf(jpath, sizeof jpath, "%s.journal", out);
    remove(jpath);
}

/* /sweep/axis_values of a results file: points x n_axes, the names in "columns". */
static int axis_table_ok(const char *path, const ds_sweep *sw) {
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = f >= 0 ? H5Dopen2(f, "sweep/axis_values", H5P_DEFAULT) : -1;
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
    hsize_t dims[2] = {0, 0};
    double v[16], want[2];
    char cols[64] = "";
    int ok = sp >= 0 && H5Sget_simple_extent_ndims(sp) == 2 &&
             H5Sget_simple_extent_dims(sp, dims, NULL) == 2 && dims[0] == 8 && dims[1] == 2 &&
             H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0;
    /* A fixed-length string (results files), or a variable-length one. */
    hid_t a = d >= 0 ? H5Aopen(d, "columns", H5P_DEFAULT) : -1;
    hid_t at = a >= 0 ? H5Aget_type(a) : -1;
    char *text = NULL;
    if (at >= 0 && H5Tis_variable_str(at) > 0) {
        ok = ok && H5Aread(a, at, &text) >= 0 && text && strlen(text) < sizeof cols;
        if (text) {
            snprintf(cols, sizeof cols, "%s", text);
            H5free_memory(text);
        }
    } else {
        ok = ok && at >= 0 && H5Tget_size(at) < sizeof cols && H5Aread(a, at, cols) >= 0;
    }
    ok = ok && !strcmp(cols, "repulsion,alpha");
    for (uint64_t q = 0; ok && q < 8; q++)
        ok = ds_sweep_axis_values(sw, q, want) == DS_OK && v[2 * q] == want[0] &&
             v[2 * q + 1] == want[1];
    if (at >= 0)
        H5Tclose(at);
    if (a >= 0)
        H5Aclose(a);
    if (sp >= 0)
        H5Sclose(sp);
    if (d >= 0)
        H5Dclose(d);
    if (f >= 0)
        H5Fclose(f);
    return ok;
}

static void test_axes_merge(const char *dir) {
    char s0[600], s1[600], m[600], t1[600], msg[1200];
    snprintf(s0, sizeof s0, "%s/a0.h5", dir);
    snprintf(s1, sizeof s1, "%s/a1.h5", dir);
    snprintf(m, sizeof m, "%s/am.h5", dir);
    snprintf(t1, sizeof t1, "%s/at.h5", dir);
    ds_sweep_spec s = axes_spec(), t = axes_spec();
    t.model.alpha = 2; /* not an axis's field: a model difference ... */
    t.model.repulsion_length = 0.35;
    write_shard(&s, s0, 0, 2);
    write_shard(&s, s1, 1, 2);
    write_shard(&t, t1, 1, 2);
    uint64_t present = 0, total = 0;
    size_t which = 99;
    const char *good[2] = {s1, s0};
    ds_status st = ds_sweep_merge(good, 2, m, NULL, &present, &total, &which, msg, sizeof msg);
    ds_sweep *back = NULL;
    ds_status lt = ds_sweep_load(m, &back, msg, sizeof msg);
    size_t nb = 0, nf = 0;
    ds_run_record *rb = back ? records_of(back, &nb) : NULL, *full = axes_sweep(1, &nf);
    tu_check(st == DS_OK && present == 16 && lt == DS_OK &&
                 !ds_sweep_spec_diff(&s, ds_sweep_get_spec(back), NULL) && rb && full && nb == nf &&
                 !memcmp(rb, full, nb * sizeof *rb) && axis_table_ok(m, back),
             "two shards with extra axes merge; the file reads back to the sweep, its records "
             "and /sweep/axis_values",
             "%s %s: %s", ds_strerror(st), ds_strerror(lt), msg);
    free(rb);
    free(full);
    ds_sweep_free(back);
    /* alpha is an axis, so the model's alpha is not signed: repulsion_length is named. */
    const char *other[2] = {s0, t1};
    st = ds_sweep_merge(other, 2, m, NULL, &present, &total, &which, msg, sizeof msg);
    char want[1300];
    snprintf(want, sizeof want,
             "belongs to another sweep: repulsion_length is 0.35 there, 0.3 in %s", s0);
    tu_check(st == DS_ERR_INVALID && which == 1 && !strcmp(msg, want),
             "merge refuses another model parameter, naming it (an axis's model value is "
             "not signed)",
             "%s: %s", ds_strerror(st), msg);
    remove(s0);
    remove(s1);
    remove(m);
    remove(t1);
}

typedef struct {
    const char *name, *want; /* the message starts with want */
    ds_sweep_axis axis;
    ds_delay_kind kind;
} axis_case;

static void test_axis_refusals(void) {
    static const double one[1] = {1}, half[1] = {0.5}, zero_one[2] = {0, 1}, shapes[2] = {2, 3};
    const axis_case cases[] = {
        {"unknown", "foo: not a parameter of the model", {"foo", one, 1}, DS_DELAY_TRUNC_GAUSS},
        {"N", "n: has an axis of its own", {"n", one, 1}, DS_DELAY_TRUNC_GAUSS},
        {"sigma", "sigma: has an axis of its own", {"sigma", one, 1}, DS_DELAY_TRUNC_GAUSS},
        {"seed", "seed: is set by the sweep's plan", {"seed", one, 1}, DS_DELAY_TRUNC_GAUSS},
        {"enumeration", "history: is not a number", {"history", one, 1}, DS_DELAY_TRUNC_GAUSS},
        {"other law",
         "shape: not a parameter of the uniform law",
         {"shape", one, 1},
         DS_DELAY_UNIFORM},
        {"not whole",
         "repulsion_delayed: value 0.5 is not a whole number",
         {"repulsion_delayed", half, 1},
         DS_DELAY_TRUNC_GAUSS},
        {"empty", "alpha: no values", {"alpha", one, 0}, DS_DELAY_TRUNC_GAUSS},
        {"invalid point", "beta = 0: ", {"beta", zero_one, 2}, DS_DELAY_TRUNC_GAUSS},
        {"no effect", "shape: has no effect", {"shape", shapes, 2}, DS_DELAY_GAMMA},
    };
    static const double sg[1] = {0.5};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ds_sweep_spec s = tiny_spec(sg, 1);
        s.model.delay.kind = cases[c].kind;
        s.n_sigma = cases[c].kind == DS_DELAY_TRUNC_GAUSS || c == 9 ? 1 : 0;
        s.axes = &cases[c].axis;
        s.n_axes = 1;
        ds_sweep *sw = NULL;
        ds_sweep_error err;
        ds_status st = ds_sweep_create_ex(&s, &sw, &err);
        char name[96];
        snprintf(name, sizeof name, "extra axis refused (%s), naming it", cases[c].name);
        tu_check(st == DS_ERR_INVALID && !sw && err.field == DS_SWEEP_P_AXIS && err.axis == 0 &&
                     !strncmp(err.msg, cases[c].want, strlen(cases[c].want)),
                 name, "%s field %d: %s", ds_strerror(st), err.field, err.msg);
        ds_sweep_free(sw);
    }
    const ds_sweep_axis twice[2] = {{"alpha", one, 1}, {"alpha", zero_one, 2}};
    ds_sweep_spec s = tiny_spec(sg, 1);
    s.axes = twice;
    s.n_axes = 2;
    ds_sweep_error err;
    ds_sweep *sw = NULL;
    ds_status st = ds_sweep_create_ex(&s, &sw, &err);
    tu_check(st == DS_ERR_INVALID && err.axis == 1 && !strcmp(err.msg, "alpha: given twice"),
             "an axis given twice refused", "%s", err.msg);
    /* A model error names its ds_params field. */
    s = tiny_spec(sg, 1);
    s.model.beta = -1;
    st = ds_sweep_create_ex(&s, &sw, &err);
    tu_check(st == DS_ERR_INVALID && err.field == DS_SWEEP_P_MODEL && err.model == DS_PARAM_BETA,
             "an invalid model parameter: DS_SWEEP_P_MODEL with its ds_param_id", "%d %d: %s",
             err.field, err.model, err.msg);
    s = tiny_spec(sg, 1);
    s.model.delay.kind = DS_DELAY_MATRIX;
    st = ds_sweep_create_ex(&s, &sw, &err);
    tu_check(st == DS_ERR_INVALID && err.model == DS_PARAM_DELAY_MATRIX,
             "a delay matrix in a sweep's model refused", "%s", err.msg);
}

/* An empirical law: its samples are copied (the caller's array may go) and signed. */
static void test_empirical(void) {
    double x[5] = {1.0, 1.5, 2.0, 2.5, 3.0};
    const double none[1] = {0};
    ds_sweep_spec s = tiny_spec(none, 1);
    s.n_mu = s.n_sigma = 0;
    s.model.delay.kind = DS_DELAY_EMPIRICAL;
    s.model.delay.samples = x;
    s.model.delay.nsamples = 5;
    ds_sweep *a = NULL, *b = NULL;
    ds_sweep_create(&s, &a, NULL, NULL, 0);
    ds_sweep_spec t = s;
    double y[5] = {1.0, 1.5, 2.0, 2.75, 3.0};
    t.model.delay.samples = y;
    ds_sweep_create(&t, &b, NULL, NULL, 0);
    ds_sweep_difference d;
    int differ = a && b ? ds_sweep_spec_diff(ds_sweep_get_spec(a), ds_sweep_get_spec(b), &d) : 0;
    x[0] = 99; /* the sweep keeps its copy */
    const ds_sweep_spec *ka = a ? ds_sweep_get_spec(a) : NULL;
    tu_check(a && b && strcmp(ds_sweep_signature(a), ds_sweep_signature(b)) != 0 && differ &&
                 !strcmp(d.name, "samples[3]") && !strcmp(d.a, "2.5") && !strcmp(d.b, "2.75") &&
                 d.param == DS_SWEEP_P_MODEL && ka->model.delay.samples[0] == 1.0,
             "empirical samples copied and signed; a difference names samples[3]",
             "differ %d '%s' %s %s", differ, differ ? d.name : "", differ ? d.a : "",
             differ ? d.b : "");
    ds_sweep_free(a);
    ds_sweep_free(b);
}

/* The CSVs: today's columns, then one per extra axis. */
static void test_axes_csv(const char *dir) {
    char path[600], pts[600], head[1024] = "", row[1024] = "", phead[1024] = "";
    snprintf(path, sizeof path, "%s/ax.csv", dir);
    snprintf(pts, sizeof pts, "%s/axp.csv", dir);
    ds_sweep_spec s = axes_spec();
    ds_sweep *sw = NULL;
    ds_sweep_create(&s, &sw, NULL, NULL, 0);
    ds_status st = sw ? ds_sweep_run(sw, NULL) : DS_ERR_INVALID;
    if (st == DS_OK && (st = ds_sweep_write_runs_csv(sw, path)) == DS_OK)
        st = ds_sweep_write_points_csv(sw, pts);
    FILE *f = fopen(path, "r");
    for (int k = 0; f && k < 15; k++) /* row 14: run 13, point 6 */
        fgets(k ? row : head, sizeof row, f);
    if (f)
        fclose(f);
    f = fopen(pts, "r");
    if (f) {
        fgets(phead, sizeof phead, f);
        fclose(f);
    }
    const char *hend = ",wall_time,repulsion,alpha\n", *rend = ",0.20000000000000001,1.5\n";
    size_t hl = strlen(head), rl = strlen(row);
    tu_check(st == DS_OK && hl > strlen(hend) && !strcmp(head + hl - strlen(hend), hend) &&
                 rl > strlen(rend) && !strcmp(row + rl - strlen(rend), rend) &&
                 strstr(phead, ",residence_compact,repulsion,alpha\n"),
             "CSVs: the extra axes' columns after today's, named after the parameters",
             "%s: %s%s%s", ds_strerror(st), head, row, phead);
    ds_sweep_free(sw);
    remove(path);
    remove(pts);
}

/* The shape checks' exact messages (each once ended in a stray "0": an int passed to %.0g). */
static void test_shape_messages(void) {
    static const double sg[1] = {0.5};
    static ds_sweep_axis many[65];
    static const double one[1] = {1};
    for (size_t k = 0; k < 65; k++)
        many[k] = (ds_sweep_axis){"alpha", one, 1};
    const struct {
        const char *name, *want;
        ds_sweep_param field;
    } cases[] = {
        {"R = 0", "at least 1 realisation is needed", DS_SWEEP_P_REALIZATIONS},
        {"K = 0", "at least 1 initial condition is needed", DS_SWEEP_P_ICS},
        {"K > 1 and per-run initial",
         "several initial conditions per point and a per-run initial condition exclude each "
         "other",
         DS_SWEEP_P_ICS},
        {"no N", "no values", DS_SWEEP_P_AGENTS},
        {"65 axes", "more than 64 extra axes", DS_SWEEP_P_AXIS},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        ds_sweep_spec s = tiny_spec(sg, 1);
        if (c == 0)
            s.realizations = 0;
        else if (c == 1)
            s.ics = 0;
        else if (c == 2) {
            s.ics = 2;
            s.per_run_initial = 1;
        } else if (c == 3)
            s.n_agents = 0;
        else {
            s.axes = many;
            s.n_axes = 65;
        }
        ds_sweep *sw = NULL;
        ds_sweep_error err;
        ds_status st = ds_sweep_create_ex(&s, &sw, &err);
        char name[96];
        snprintf(name, sizeof name, "%s refused with its exact message", cases[c].name);
        tu_check(st == DS_ERR_INVALID && !sw && err.field == cases[c].field &&
                     !strcmp(err.msg, cases[c].want),
                 name, "%s field %d: '%s'", ds_strerror(st), err.field, err.msg);
        ds_sweep_free(sw);
    }
}

int main(void) {
    const char *dir = tu_tmpdir();
    test_plan();
    test_signature();
    test_issue_case();
    test_run_equals_swarm();
    test_threads();
    test_resume(dir);
    test_headerless(dir);
    test_merge(dir);
    test_records();
    test_sizes();
    test_model_run();
    test_axes_plan();
    test_axes_threads_resume(dir);
    test_axes_merge(dir);
    test_axis_refusals();
    test_shape_messages();
    test_empirical();
    test_axes_csv(dir);
    remove(dir);
    return tu_finish();
}
