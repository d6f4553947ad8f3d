/*
 * checkpoint.c - saving a run so that it continues bit for bit, and snapshots of a run's state
 * and past that start a new run (the continuation runs of the paper's Fig. 2a).
 *
 * The checkpoint is a flat binary file: a magic, a format version, an endianness mark, the
 * resolved parameters field by field, the arrays, and an FNV-1a checksum of everything before
 * it. Delays are not stored (they are a pure function of the delay seed) unless they came from
 * an explicit matrix. The file is written under a temporary name and renamed.
 */
#include "swarm_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CKPT_MAGIC "DSWCKPT"
#define CKPT_VERSION 2u /* 2: ring of floor(max tau/dt) + 3 + DS__BLOCK slots */
#define CKPT_ENDIAN 0x01020304u

typedef struct {
    FILE *f;
    uint64_t hash;
    int ok;
} stream;

static void hash_bytes(stream *st, const void *p, size_t len) {
    const unsigned char *b = p;
    for (size_t q = 0; q < len; q++) {
        st->hash ^= b[q];
        st->hash *= 0x100000001b3ull;
    }
}

static void put(stream *st, const void *p, size_t len) {
    if (!st->ok)
        return;
    if (fwrite(p, 1, len, st->f) != len)
        st->ok = 0;
    hash_bytes(st, p, len);
}

static void get(stream *st, void *p, size_t len) {
    if (!st->ok)
        return;
    if (fread(p, 1, len, st->f) != len) {
        st->ok = 0;
        memset(p, 0, len);
        return;
    }
    hash_bytes(st, p, len);
}

static void put_u64(stream *st, uint64_t v) {
    put(st, &v, sizeof v);
}
static void put_f64(stream *st, double v) {
    put(st, &v, sizeof v);
}
static uint64_t get_u64(stream *st) {
    uint64_t v = 0;
    get(st, &v, sizeof v);
    return v;
}
static double get_f64(stream *st) {
    double v = 0;
    get(st, &v, sizeof v);
    return v;
}

ds_status ds_swarm_checkpoint_save(const ds_swarm *s, const char *path) {
    ds_status rc = DS_ERR_IO;
    char *tmp = NULL;
    stream st = {.f = NULL, .hash = 0xcbf29ce484222325ull, .ok = 1};
    if (!s || !path)
        return DS_ERR_INVALID;
    size_t len = strlen(path) + 8;
    tmp = malloc(len);
    if (!tmp)
        return DS_ERR_NOMEM;
    snprintf(tmp, len, "%s.tmp", path);
    st.f = fopen(tmp, "wb");
    if (!st.f)
        goto cleanup;
    const ds_params *p = &s->p;
    const size_t n = s->n, L = s->pairs.L;
    put(&st, CKPT_MAGIC, 8);
    uint32_t hdr[2] = {CKPT_VERSION, CKPT_ENDIAN};
    put(&st, hdr, sizeof hdr);
    put_u64(&st, n);
    put_f64(&st, p->a);
    put_u64(&st, (uint64_t)p->delay.kind);
    put_f64(&st, p->delay.mu);
    put_f64(&st, p->delay.sigma);
    put_f64(&st, p->delay.lower);
    put_f64(&st, p->delay.upper);
    put_u64(&st, (uint64_t)p->allow_asymmetric);
    put_f64(&st, p->dt);
    put_u64(&st, p->seed);
    put_u64(&st, p->delay_seed);
    put_f64(&st, p->box);
    put_u64(&st, (uint64_t)p->history);
    put_f64(&st, p->window_t1);
    put_f64(&st, p->window_t2);
    put_u64(&st, (uint64_t)p->threads);
    put_u64(&st, (uint64_t)p->max_memory);
    put_u64(&st, s->delay_matrix != NULL);
    if (s->delay_matrix)
        put(&st, s->delay_matrix, n * n * sizeof(double));
    put_u64(&st, L);
    put_u64(&st, s->k);
    put_u64(&st, (uint64_t)s->stop);
    put(&st, s->r, n * 2 * sizeof(double));
    put(&st, s->v, n * 2 * sizeof(double));
    put(&st, s->D, n * 2 * sizeof(double));
    put(&st, s->hist, n * 4 * L * sizeof(double));
    put_u64(&st, (uint64_t)s->window_resolved);
    put_f64(&st, s->w1);
    put_f64(&st, s->w2);
    put_u64(&st, (uint64_t)s->have_prev);
    put_f64(&st, s->prev_t);
    put(&st, s->prev, sizeof s->prev);
    put(&st, s->integral, sizeof s->integral);
    put_f64(&st, s->covered);
    put_u64(&st, s->samples);
    uint64_t sum = st.hash;
    put_u64(&st, sum);
    if (!st.ok)
        goto cleanup;
    int closed = fclose(st.f);
    st.f = NULL;
    if (closed != 0 || rename(tmp, path) != 0)
        goto cleanup;
    rc = DS_OK;
cleanup:
    if (st.f)
        fclose(st.f);
    if (rc != DS_OK && tmp)
        remove(tmp);
    free(tmp);
    return rc;
}

ds_status ds_swarm_checkpoint_load(const char *path, ds_swarm **out) {
    ds_status rc = DS_ERR_FORMAT;
    stream st = {.f = NULL, .hash = 0xcbf29ce484222325ull, .ok = 1};
    double *matrix = NULL;
    ds_swarm *s = NULL;
    if (!path || !out)
        return DS_ERR_INVALID;
    *out = NULL;
    st.f = fopen(path, "rb");
    if (!st.f)
        return DS_ERR_IO;
    char magic[8];
    uint32_t hdr[2];
    get(&st, magic, 8);
    get(&st, hdr, sizeof hdr);
    if (!st.ok || memcmp(magic, CKPT_MAGIC, 8) != 0 || hdr[0] != CKPT_VERSION ||
        hdr[1] != CKPT_ENDIAN)
        goto cleanup;
    ds_params p = ds_params_default();
    p.n = (size_t)get_u64(&st);
    p.a = get_f64(&st);
    p.delay.kind = (ds_delay_kind)get_u64(&st);
    p.delay.mu = get_f64(&st);
    p.delay.sigma = get_f64(&st);
    p.delay.lower = get_f64(&st);
    p.delay.upper = get_f64(&st);
    p.allow_asymmetric = (int)get_u64(&st);
    p.dt = get_f64(&st);
    p.seed = get_u64(&st);
    p.delay_seed = get_u64(&st);
    p.box = get_f64(&st);
    ds_history_kind hk = (ds_history_kind)get_u64(&st);
    p.window_t1 = get_f64(&st);
    p.window_t2 = get_f64(&st);
    p.threads = (int)get_u64(&st);
    p.max_memory = (size_t)get_u64(&st);
    uint64_t has_matrix = get_u64(&st);
    if (!st.ok || p.n < 2 || p.n > UINT32_MAX || has_matrix > 1)
        goto cleanup;
    if (has_matrix) {
        if (p.n > 100000) /* a corrupt header must not trigger a huge allocation */
            goto cleanup;
        matrix = malloc(p.n * p.n * sizeof *matrix);
        if (!matrix) {
            rc = DS_ERR_NOMEM;
            goto cleanup;
        }
        get(&st, matrix, p.n * p.n * sizeof *matrix);
        p.delay_matrix = matrix;
    }
    /* The ring is restored from the file, so the history rule only matters for its record. */
    p.history = DS_HISTORY_CONSTANT;
    if (!st.ok || ds_params_check(&p, NULL, 0) != DS_OK)
        goto cleanup;
    rc = ds_swarm_create(&p, &s);
    if (rc != DS_OK)
        goto cleanup;
    rc = DS_ERR_FORMAT;
    s->p.history = hk;
    const size_t n = s->n, L = s->pairs.L;
    if (get_u64(&st) != L)
        goto cleanup;
    s->k = get_u64(&st);
    s->stop = (ds_stop_reason)get_u64(&st);
    get(&st, s->r, n * 2 * sizeof(double));
    get(&st, s->v, n * 2 * sizeof(double));
    get(&st, s->D, n * 2 * sizeof(double));
    get(&st, s->hist, n * 4 * L * sizeof(double));
    s->window_resolved = (int)get_u64(&st);
    s->w1 = get_f64(&st);
    s->w2 = get_f64(&st);
    s->have_prev = (int)get_u64(&st);
    s->prev_t = get_f64(&st);
    get(&st, s->prev, sizeof s->prev);
    get(&st, s->integral, sizeof s->integral);
    s->covered = get_f64(&st);
    s->samples = (size_t)get_u64(&st);
    uint64_t expect = st.hash, sum = get_u64(&st);
    char extra;
    if (!st.ok || sum != expect || fread(&extra, 1, 1, st.f) != 0)
        goto cleanup;
    *out = s;
    s = NULL;
    rc = DS_OK;
cleanup:
    fclose(st.f);
    ds_swarm_free(s);
    free(matrix);
    return rc;
}

struct ds_history {
    size_t n, L;
    double dt;
    double *state; /* n * 4 */
    double *past;  /* L * n * 2, past[back * n * 2 + 2 i + q]: back steps before the snapshot */
};

ds_status ds_history_create(const ds_swarm *s, ds_history **out) {
    if (!s || !out)
        return DS_ERR_INVALID;
    *out = NULL;
    ds_history *h = calloc(1, sizeof *h);
    if (!h)
        return DS_ERR_NOMEM;
    const size_t n = s->n, L = s->pairs.L;
    h->n = n;
    /* Between steps the ring holds the committed indices k - L + 1 .. k. */
    h->L = L;
    h->dt = s->p.dt;
    h->state = malloc(n * 4 * sizeof *h->state);
    h->past = malloc(h->L * n * 2 * sizeof *h->past);
    if (!h->state || !h->past) {
        ds_history_free(h);
        return DS_ERR_NOMEM;
    }
    for (size_t i = 0; i < n; i++) {
        h->state[4 * i] = s->r[2 * i];
        h->state[4 * i + 1] = s->r[2 * i + 1];
        h->state[4 * i + 2] = s->v[2 * i];
        h->state[4 * i + 3] = s->v[2 * i + 1];
    }
    for (size_t back = 0; back < h->L; back++) {
        size_t slot = (size_t)((s->k + L - back % L) % L);
        for (size_t i = 0; i < n; i++) {
            const double *src = s->hist + i * 4 * L + 2 * slot;
            h->past[back * n * 2 + 2 * i] = src[0];
            h->past[back * n * 2 + 2 * i + 1] = src[1];
        }
    }
    *out = h;
    return DS_OK;
}

void ds_history_free(ds_history *h) {
    if (!h)
        return;
    free(h->state);
    free(h->past);
    free(h);
}

const double *ds_history_state(const ds_history *h) {
    return h->state;
}

size_t ds_history_n(const ds_history *h) {
    return h->n;
}

void ds_history_eval(void *vh, size_t i, double t, double out[2]) {
    const ds_history *h = vh;
    double s = -t / h->dt;
    /* -(k dt)/dt need not round to k: snap to the grid so on-grid requests return the stored
     * positions exactly (a continuation with the same dt then repeats the run bit for bit). */
    double sr = nearbyint(s);
    if (fabs(s - sr) <= 1e-9 * (1.0 + fabs(s)))
        s = sr;
    if (!(s > 0.0)) {
        out[0] = h->past[2 * i];
        out[1] = h->past[2 * i + 1];
        return;
    }
    double last = (double)(h->L - 1);
    if (s >= last) {
        out[0] = h->past[(h->L - 1) * h->n * 2 + 2 * i];
        out[1] = h->past[(h->L - 1) * h->n * 2 + 2 * i + 1];
        return;
    }
    /* The run's own stencil: nodes back = m+2, m+1, m for s = m + f, clamped to the stored
     * range; on the grid (f = 0) it returns the stored value exactly. */
    size_t b0 = (size_t)floor(s);
    if (b0 + 2 > h->L - 1)
        b0 = h->L - 3;
    double w[3];
    ds__lagrange3(s - (double)b0, w);
    for (int q = 0; q < 2; q++) {
        const double *p = h->past + 2 * i + (size_t)q;
        out[q] =
            w[0] * p[(b0 + 2) * h->n * 2] + w[1] * p[(b0 + 1) * h->n * 2] + w[2] * p[b0 * h->n * 2];
    }
}
