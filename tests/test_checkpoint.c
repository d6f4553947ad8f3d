/*
 * test_checkpoint.c - checkpoints continue bit for bit; damaged checkpoints are refused; a
 * history snapshot continues a run exactly (same delays) and starts runs with other delays.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

typedef struct {
    const char *name;
    double mu, sigma; /* small mu: many delays below dt exercise the predicted-state branch */
    int matrix;
    double t_mid, t_end;
    ds_history_kind history; /* 0: constant */
    int draws;               /* ds_params.asymmetric_draws */
} ccase;

static const ccase cases[] = {
    {"paper delays mu=2 sigma=0.15", 2.0, 0.15, 0, 4.0, 10.0, DS_HISTORY_CONSTANT, 0},
    {"short delays mu=0.02 sigma=0.05", 0.02, 0.05, 0, 3.0, 8.0, DS_HISTORY_CONSTANT, 0},
    {"explicit delay matrix", 1.0, 0.0, 1, 2.5, 6.0, DS_HISTORY_CONSTANT, 0},
    {"checkpoint inside the window", 1.5, 0.3, 0, 8.0, 10.0, DS_HISTORY_CONSTANT, 0},
    {"zero history (r = 0 for t < 0)", 1.0, 0.2, 0, 2.5, 6.0, DS_HISTORY_ZERO, 0},
    {"one delay per receiver", 1.5, 0.3, 0, 3.0, 7.0, DS_HISTORY_CONSTANT, 2},
};

static ds_params make_params(const ccase *c, double *matrix) {
    ds_params p = ds_params_default();
    p.n = 24;
    p.delay.mu = c->mu;
    p.delay.sigma = c->sigma;
    p.delay_seed = 11;
    p.window_t1 = 0.5 * c->t_end;
    p.window_t2 = c->t_end;
    p.history = c->history;
    p.asymmetric_draws = c->draws;
    if (c->matrix) {
        for (size_t i = 0; i < p.n; i++)
            for (size_t j = 0; j < p.n; j++)
                matrix[i * p.n + j] = i == j ? 0.0 : 0.5 + 0.05 * (double)((i * j) % 17);
        p.delay.kind = DS_DELAY_MATRIX;
        p.delay_matrix = matrix;
    }
    return p;
}

static void state_of(const ds_swarm *s, double *out) {
    size_t n = ds_swarm_n(s);
    ds_swarm_positions(s, out);
    ds_swarm_velocities(s, out + 2 * n);
}

/* The file at path, malloc'ed, its length in *len. */
static unsigned char *slurp(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    fseek(f, 0, SEEK_END);
    *len = (size_t)ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *buf = malloc(*len + 1);
    if (fread(buf, 1, *len, f) != *len)
        *len = 0;
    fclose(f);
    return buf;
}

static void spit(const char *path, const unsigned char *buf, size_t len) {
    FILE *f = fopen(path, "wb");
    fwrite(buf, 1, len, f);
    fclose(f);
}

/* AddressSanitizer reserves terabytes of address space (its shadow) and maps its allocator's
 * regions as it goes, so under a 512 MB RLIMIT_AS a child's first allocation fails or not
 * depending on the allocator state it inherits ("ERROR: Failed to mmap", seen once in CI). The
 * limit is therefore applied only without ASan: the README's build (ctest in CI's first step)
 * checks it, and the sanitizer builds still check the child's status. */
#if defined(__SANITIZE_ADDRESS__)
#define TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TEST_ASAN 1
#endif
#endif
#ifndef TEST_ASAN
#define TEST_ASAN 0
#endif

/* Loads path in a child limited to 512 MB of address space (not under ASan, above): its exit
 * code is the status (or 100 + signal). A damaged header must be refused before anything large
 * is allocated. */
static int load_in_small_child(const char *path) {
    pid_t pid = fork();
    if (pid == 0) {
        struct rlimit rl = {512u << 20, 512u << 20};
        if (!TEST_ASAN)
            setrlimit(RLIMIT_AS, &rl);
        ds_swarm *r = NULL;
        _exit((int)ds_swarm_checkpoint_load(path, &r));
    }
    int ws = 0;
    waitpid(pid, &ws, 0);
    return WIFEXITED(ws) ? WEXITSTATUS(ws) : 100 + WTERMSIG(ws);
}

/* Headers that lie: agents, ring slots, version; each refused as DS_ERR_FORMAT with its reason,
 * fast and with no big allocation. Scalars start at byte 16, 8 bytes each, n first. */
static void lying_headers(const char *good, const char *bad) {
    size_t len;
    unsigned char *buf = slurp(good, &len);
    struct {
        const char *name;
        size_t at;
        uint64_t value;
        const char *why;
    } lies[] = {
        {"header claims n = 2^31 agents", 16, (uint64_t)1 << 31, "header implies"},
        {"header claims n = 20000 agents", 16, 20000, "header implies"},
        {"header claims n = 2^40 agents", 16, (uint64_t)1 << 40, "out of range"},
        /* ring_slots is the 53rd scalar of the table (src/io/checkpoint.c) */
        {"header claims 2^29 ring slots", 16 + 8 * 52, (uint64_t)1 << 29, "header implies"},
        {"format version 2", 8, 2, "format version 2; this build reads version 10"},
        /* 6: before the delay draws' AS 241 quantile (issue 29), whose delays would differ */
        {"format version 6", 8, 6, "format version 6; this build reads version 10"},
        /* 7: before the log-normal's own exp and the gamma's interpolated quantile */
        {"format version 7", 8, 7, "format version 7; this build reads version 10"},
        /* 8: before the mixture's draws by composition and the log-normal's Estrin exp */
        {"format version 8", 8, 8, "format version 8; this build reads version 10"},
        /* 9: before the switching delays' redraws through the static draws' mapping */
        {"format version 9", 8, 9, "format version 9; this build reads version 10"},
    };
    for (size_t q = 0; q < sizeof lies / sizeof lies[0]; q++) {
        unsigned char *c = malloc(len);
        memcpy(c, buf, len);
        if (lies[q].at == 8) {
            uint32_t v = (uint32_t)lies[q].value;
            memcpy(c + 8, &v, 4);
        } else
            memcpy(c + lies[q].at, &lies[q].value, 8);
        spit(bad, c, len);
        free(c);
        ds_swarm *r = NULL;
        char msg[256] = "";
        ds_status st = ds_swarm_checkpoint_read(bad, 0, &r, msg, sizeof msg);
        tu_check(st == DS_ERR_FORMAT && r == NULL && strstr(msg, lies[q].why), lies[q].name,
                 "status %s msg '%s'", ds_strerror(st), msg);
        int child = load_in_small_child(bad);
        char name[160];
        snprintf(name, sizeof name, "%s: refused %s", lies[q].name,
                 TEST_ASAN ? "in a child (no address-space limit under ASan)"
                           : "under a 512 MB address-space limit");
        tu_check(child == DS_ERR_FORMAT, name, "child exit %d (%s)", child,
                 child < 100 ? ds_strerror((ds_status)child) : "signal");
        ds_swarm_free(r);
    }
    free(buf);
}

/* --restart honours --max-memory: the restored run's estimate against the loader's limit. */
static void memory_limit(const char *good) {
    ds_swarm *r = NULL;
    char msg[256];
    ds_status st = ds_swarm_checkpoint_read(good, 100000, &r, msg, sizeof msg);
    tu_check(st == DS_ERR_TOO_BIG && r == NULL, "load under a 100 kB limit: DS_ERR_TOO_BIG",
             "status %s msg '%s'", ds_strerror(st), msg);
    st = ds_swarm_checkpoint_load_limited(good, 100000, &r);
    tu_check(st == DS_ERR_TOO_BIG && r == NULL, "load_limited under 100 kB: DS_ERR_TOO_BIG",
             "status %s", ds_strerror(st));
    st = ds_swarm_checkpoint_load_limited(good, (size_t)1 << 30, &r);
    tu_check(st == DS_OK && r && ds_swarm_params(r)->max_memory == (size_t)1 << 30 &&
                 ds_params_memory_estimate(ds_swarm_params(r)) > 100000,
             "load_limited under 1 GB: restored with that limit", "status %s", ds_strerror(st));
    ds_swarm_free(r);
}

/* A run split at t_split (checkpoint, load, window set as `how`, integrate to t_end) against
 * the run in one piece with the final window: the summaries must be bitwise equal. how: 0 no
 * call, 1 ds_swarm_set_window(-1, -1), 2 ds_swarm_set_window(w1, w2). first_w1 < 0: the first
 * piece has an automatic window, else [first_w1, first_w2]. */
typedef struct {
    const char *name;
    double first_w1, first_w2;
    int how;
    double w1, w2; /* the window of the whole run (-1: automatic) */
    double t_split, t_end;
} split_case;

static void split_runs(const char *path) {
    static const split_case cases_[] = {
        {"split run, automatic window, no call", -1, -1, 0, -1, -1, 5.0, 10.0},
        {"split run, automatic window, set_window(-1,-1)", -1, -1, 1, -1, -1, 5.0, 10.0},
        {"split run, split at 8 = start of the automatic window", -1, -1, 1, -1, -1, 8.0, 10.0},
        {"split run, explicit window given on the restart", -1, -1, 2, 6.0, 9.0, 5.0, 10.0},
        {"split run, explicit window kept", 6.0, 9.0, 0, 6.0, 9.0, 7.0, 10.0},
        {"split run, the same explicit window given again", 6.0, 9.0, 2, 6.0, 9.0, 7.0, 10.0},
        {"split run, explicit first, automatic on the restart", 1.0, 2.0, 1, -1, -1, 5.0, 10.0},
    };
    for (size_t c = 0; c < sizeof cases_ / sizeof cases_[0]; c++) {
        const split_case *k = &cases_[c];
        ds_params p = ds_params_default();
        p.n = 20;
        p.delay.mu = 1.0;
        p.delay.sigma = 0.3;
        p.window_t1 = k->w1;
        p.window_t2 = k->w2;
        ds_swarm *s = NULL, *r = NULL;
        ds_summary whole, split;
        ds_swarm_create(&p, &s);
        ds_swarm_integrate(s, k->t_end, NULL, NULL, NULL);
        ds_swarm_summary(s, NULL, &whole);
        ds_swarm_free(s);
        p.window_t1 = k->first_w1;
        p.window_t2 = k->first_w2;
        ds_swarm_create(&p, &s);
        ds_swarm_integrate(s, k->t_split, NULL, NULL, NULL);
        ds_swarm_checkpoint_save(s, path);
        ds_swarm_free(s);
        ds_status st = ds_swarm_checkpoint_load(path, &r), wt = DS_OK, it = DS_ERR_STATE;
        if (st == DS_OK && k->how == 1)
            wt = ds_swarm_set_window(r, -1.0, -1.0);
        else if (st == DS_OK && k->how == 2)
            wt = ds_swarm_set_window(r, k->w1, k->w2);
        if (st == DS_OK)
            it = ds_swarm_integrate(r, k->t_end, NULL, NULL, NULL);
        if (it == DS_OK)
            ds_swarm_summary(r, NULL, &split);
        tu_check(st == DS_OK && wt == DS_OK && it == DS_OK &&
                     memcmp(&whole, &split, sizeof whole) == 0,
                 k->name, "load %s set %s integrate %s; <dr> %.17g vs %.17g, t1 %g vs %g",
                 ds_strerror(st), ds_strerror(wt), ds_strerror(it), whole.mean_distance,
                 split.mean_distance, whole.t1, split.t1);
        ds_swarm_free(r);
    }
}

/* Windows whose samples are gone are refused, with nothing changed. */
static void gone_windows(const char *path) {
    ds_params p = ds_params_default();
    p.n = 10;
    ds_swarm *s = NULL, *r = NULL;
    ds_swarm_create(&p, &s);
    ds_swarm_integrate(s, 9.0, NULL, NULL, NULL); /* automatic window [7.2, 9] */
    ds_swarm_checkpoint_save(s, path);
    ds_summary before, after;
    ds_swarm_summary(s, NULL, &before);
    ds_status st = ds_swarm_set_window(s, 5.0, 10.0);
    ds_swarm_summary(s, NULL, &after);
    tu_check(st == DS_ERR_INVALID && memcmp(&before, &after, sizeof before) == 0,
             "set_window starting before now: DS_ERR_INVALID, window kept", "status %s",
             ds_strerror(st));
    st = ds_swarm_set_window(s, 7.2, 9.0);
    ds_swarm_summary(s, NULL, &after);
    tu_check(st == DS_OK && memcmp(&before, &after, sizeof before) == 0,
             "set_window with the current window keeps the accumulators", "status %s",
             ds_strerror(st));
    tu_check(ds_swarm_set_window(s, 3.0, 2.0) == DS_ERR_INVALID &&
                 ds_swarm_set_window(s, NAN, 2.0) == DS_ERR_INVALID &&
                 ds_swarm_set_window(s, -1.0, 2.0) == DS_ERR_INVALID &&
                 ds_swarm_set_window(s, 10.0, INFINITY) == DS_ERR_INVALID,
             "set_window: inverted, NaN, half-automatic, infinite windows refused", "accepted");
    ds_swarm_free(s);
    /* Restart at 9 to 10 with the automatic window: [8, 10] starts before 9. */
    ds_swarm_checkpoint_load(path, &r);
    st = ds_swarm_integrate(r, 10.0, NULL, NULL, NULL);
    tu_check(st == DS_ERR_INVALID && ds_swarm_step_count(r) == 900,
             "restart whose automatic window starts before now: DS_ERR_INVALID, no step",
             "status %s, step %llu", ds_strerror(st), (unsigned long long)ds_swarm_step_count(r));
    tu_check(ds_swarm_set_window(r, 9.0, 10.0) == DS_OK &&
                 ds_swarm_integrate(r, 10.0, NULL, NULL, NULL) == DS_OK,
             "... and runs with a window starting now", "refused");
    tu_check(ds_swarm_integrate(r, 5.0, NULL, NULL, NULL) == DS_ERR_INVALID &&
                 ds_swarm_step_count(r) == 1000,
             "integrate to a time before now: DS_ERR_INVALID", "accepted");
    ds_swarm_free(r);
}

/* A list of cases, each a few lines against its oracle, in the order the header documents them:
 * long as a whole, not split because each case reads alone. */
int main(void) {
    const char *dir = tu_tmpdir();
    char path[600];
    snprintf(path, sizeof path, "%s/run.ckpt", dir);
    double matrix[24 * 24], a[96], b[96];
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const ccase *k = &cases[c];
        ds_params p = make_params(k, matrix);
        ds_swarm *s = NULL, *r = NULL;
        ds_swarm_create(&p, &s);
        ds_swarm_integrate(s, k->t_end, NULL, NULL, NULL);
        ds_summary s1, s2;
        ds_swarm_summary(s, NULL, &s1);
        state_of(s, a);
        ds_swarm_free(s);
        ds_swarm_create(&p, &s);
        ds_swarm_integrate(s, k->t_mid, NULL, NULL, NULL);
        ds_status st = ds_swarm_checkpoint_save(s, path);
        ds_swarm_free(s);
        ds_status lt = ds_swarm_checkpoint_load(path, &r);
        if (!tu_check(st == DS_OK && lt == DS_OK, k->name, "save %s load %s", ds_strerror(st),
                      ds_strerror(lt)))
            continue;
        ds_swarm_integrate(r, k->t_end, NULL, NULL, NULL);
        ds_swarm_summary(r, NULL, &s2);
        state_of(r, b);
        char name[160];
        snprintf(name, sizeof name, "%s: restart is bit-identical", k->name);
        const ds_params *rp = ds_swarm_params(r);
        tu_check(memcmp(a, b, sizeof a) == 0 && memcmp(&s1, &s2, sizeof s1) == 0 &&
                     ds_swarm_step_count(r) == (uint64_t)llround(k->t_end / p.dt) &&
                     rp->history == k->history && rp->asymmetric_draws == k->draws,
                 name, "state or summary differ (<dr> %.17g vs %.17g), history %d draws %d",
                 s1.mean_distance, s2.mean_distance, (int)rp->history, rp->asymmetric_draws);
        ds_swarm_free(r);
    }
    /* Damaged files. */
    ds_params p = make_params(&cases[0], matrix);
    ds_swarm *s = NULL, *r = NULL;
    ds_swarm_create(&p, &s);
    ds_swarm_integrate(s, 1.0, NULL, NULL, NULL);
    ds_swarm_checkpoint_save(s, path);
    FILE *f = fopen(path, "rb");
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *buf = malloc((size_t)size);
    if (fread(buf, 1, (size_t)size, f) != (size_t)size)
        size = 0;
    fclose(f);
    char bad[640];
    snprintf(bad, sizeof bad, "%s/bad.ckpt", dir);
    struct {
        const char *name;
        long len;
        long flip; /* byte to flip, -1 none */
        ds_status expect;
    } damage[] = {
        {"truncated checkpoint", size / 2, -1, DS_ERR_FORMAT},
        {"flipped byte in the history", size, size - 200, DS_ERR_FORMAT},
        {"flipped byte in the header", size, 9, DS_ERR_FORMAT},
        {"empty file", 0, -1, DS_ERR_FORMAT},
        {"trailing garbage", size + 1, -1, DS_ERR_FORMAT},
    };
    for (size_t d = 0; d < sizeof damage / sizeof damage[0]; d++) {
        f = fopen(bad, "wb");
        for (long q = 0; q < damage[d].len; q++) {
            unsigned char byte = q < size ? buf[q] : 0x5a;
            if (q == damage[d].flip)
                byte ^= 0x10;
            fputc(byte, f);
        }
        fclose(f);
        ds_status st = ds_swarm_checkpoint_load(bad, &r);
        tu_check(st == damage[d].expect && r == NULL, damage[d].name, "status %s", ds_strerror(st));
        ds_swarm_free(r);
        r = NULL;
    }
    tu_check(ds_swarm_checkpoint_load("/nonexistent/x.ckpt", &r) == DS_ERR_IO,
             "unreadable checkpoint", "wrong status");
    lying_headers(path, bad);
    memory_limit(path);
    split_runs(bad);
    gone_windows(bad);
    free(buf);
    ds_swarm_free(s);
    remove(bad);

    /* A history snapshot with the same delays continues the run exactly (no delay < dt here, so
     * the delayed sums recomputed from the snapshot equal the stored ones). */
    p = make_params(&cases[0], matrix);
    p.window_t1 = p.window_t2 = -1.0;
    ds_swarm_create(&p, &s);
    ds_swarm_integrate(s, 10.0, NULL, NULL, NULL);
    state_of(s, a);
    ds_swarm_free(s);
    ds_swarm_create(&p, &s);
    ds_swarm_integrate(s, 5.0, NULL, NULL, NULL);
    ds_history *h = NULL;
    ds_history_create(s, &h);
    ds_swarm_free(s);
    ds_params q = p;
    q.initial = ds_history_state(h);
    q.history = DS_HISTORY_CALLBACK;
    q.history_fn = ds_history_eval;
    q.history_ctx = h;
    ds_swarm_create(&q, &s);
    ds_swarm_integrate(s, 5.0, NULL, NULL, NULL);
    state_of(s, b);
    tu_check(memcmp(a, b, sizeof a) == 0, "history snapshot continues the run bit for bit",
             "max difference %g", fabs(a[0] - b[0]));
    ds_swarm_free(s);
    /* ... and starts a run with other delays from the same state (continuation in sigma). */
    q.delay.sigma = 0.4;
    ds_status st = ds_swarm_create(&q, &s);
    ds_swarm_positions(s, b);
    int same_start = 1;
    for (size_t i = 0; i < 2 * q.n; i++)
        same_start &= b[i] == ds_history_state(h)[4 * (i / 2) + i % 2];
    tu_check(st == DS_OK && same_start, "snapshot starts a run with other delays", "status %s",
             ds_strerror(st));
    ds_swarm_free(s);
    ds_history_free(h);
    remove(path);
    remove(dir);
    return tu_finish();
}
