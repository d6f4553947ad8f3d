/*
 * test_checkpoint.c - checkpoints continue bit for bit; damaged checkpoints are refused; a
 * history snapshot continues a run exactly (same delays) and starts runs with other delays.
 */
#include "delayswarm.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *name;
    double mu, sigma; /* small mu: many delays below dt exercise the predicted-state branch */
    int matrix;
    double t_mid, t_end;
} ccase;

static const ccase cases[] = {
    {"paper delays mu=2 sigma=0.15", 2.0, 0.15, 0, 4.0, 10.0},
    {"short delays mu=0.02 sigma=0.05", 0.02, 0.05, 0, 3.0, 8.0},
    {"explicit delay matrix", 1.0, 0.0, 1, 2.5, 6.0},
    {"checkpoint inside the window", 1.5, 0.3, 0, 8.0, 10.0},
};

static ds_params make_params(const ccase *c, double *matrix) {
    ds_params p = ds_params_default();
    p.n = 24;
    p.delay.mu = c->mu;
    p.delay.sigma = c->sigma;
    p.delay_seed = 11;
    p.window_t1 = 0.5 * c->t_end;
    p.window_t2 = c->t_end;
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
        tu_check(memcmp(a, b, sizeof a) == 0 && memcmp(&s1, &s2, sizeof s1) == 0 &&
                     ds_swarm_step_count(r) == (uint64_t)llround(k->t_end / p.dt),
                 name, "state or summary differ (<dr> %.17g vs %.17g)", s1.mean_distance,
                 s2.mean_distance);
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
