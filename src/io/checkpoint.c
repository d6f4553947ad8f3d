/*
 * checkpoint.c - saving a run so that it continues bit for bit (the snapshots of a run's state
 * and past that start a new run are model/history.c).
 *
 * The checkpoint is a flat binary file (DS_CHECKPOINT_VERSION 3):
 *
 *   magic "DSWCKPT\0", u32 version, u32 endianness mark
 *   the scalar fields of `fields` below, 8 bytes each, in table order
 *   the arrays of `arrays` below (doubles), in table order
 *   u64 FNV-1a checksum of every byte before it
 *
 * One table lists the scalar fields (name, type, where, offset) and drives both the writer and
 * the reader, so a field is added in one place; adding one changes the layout and needs a new
 * version. Delays are not stored (they are a pure function of the delay seed) unless they came
 * from an explicit matrix. The file is written under a temporary name and renamed.
 *
 * The reader trusts nothing before it has checked it: the header's sizes give the file's
 * length, which must be the actual length, and the checksum is verified in a streaming pass,
 * before the matrix, the pair stencils or the ring are allocated; so a damaged header cannot
 * drive an allocation of its choosing.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "swarm_internal.h"
#include "atomic.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define CKPT_MAGIC "DSWCKPT"
#define CKPT_ENDIAN 0x01020304u
#define CKPT_HEAD 16 /* magic, version, endianness */
/* Ring slots: the delay of ds_params_check's bound (1e9 steps) plus the stencil and a block. */
#define CKPT_MAX_L (1000000000ull + 4 + DS__BLOCK)
/* The registry's CK(MAX) of nsamples, 1e9 measured delays of an empirical law: far more than
 * anyone measures, far less than wraps. */
#define FNV_OFFSET 0xcbf29ce484222325ull

_Static_assert(sizeof(ds_delay_kind) == sizeof(int) && sizeof(ds_history_kind) == sizeof(int) &&
                   sizeof(ds_stop_reason) == sizeof(int),
               "enums are stored as int");

/* ---------------------------------------------------------------- the field table */

enum { T_F64, T_U64, T_SIZE, T_INT }; /* T_INT: int and the enums */
enum { IN_PARAMS, IN_SWARM };

typedef struct {
    const char *name;
    unsigned char type, in;
    unsigned char verify; /* compared with the restored swarm's value instead of copied */
    unsigned char count;  /* consecutive values (arrays of NOBS doubles) */
    size_t off;           /* in ds_params or struct ds_swarm */
    uint64_t max;         /* integers: the largest valid value (the smallest is 0) */
} field;

#define FP(name, m, t, mx)                                                                         \
    { name, t, IN_PARAMS, 0, 1, offsetof(ds_params, m), mx }
#define FS(name, m, t, c, mx)                                                                      \
    { name, t, IN_SWARM, 0, c, offsetof(struct ds_swarm, m), mx }
#define FV(name, m, t, mx)                                                                         \
    { name, t, IN_SWARM, 1, 1, offsetof(struct ds_swarm, m), mx }
/* A field row of the registry (DS_PARAM_REGISTRY) with CKPT CK(MAX): stored, as T_INT for the
 * enums, named by its field's spelling. */
#define CK_TYPE(pt)                                                                                \
    ((pt) == DS__PT_F64 ? T_F64 : (pt) == DS__PT_U64 ? T_U64 : (pt) == DS__PT_SIZE ? T_SIZE : T_INT)
#define PARAM_ROW_1(field, type, ckmax) FP(#field, field, CK_TYPE(DS__PT_##type), ckmax),
#define PARAM_ROW_0(field, type, ckmax)
#define PARAM_ROW_(field, type, stored, ckmax) PARAM_ROW_##stored(field, type, ckmax)
#define PARAM_ROW_FWD(...) PARAM_ROW_(__VA_ARGS__)
#define PARAM_ROW(tag, id, name, option, field, type, json, kinds, ckpt, sig)                      \
    DS__PARAM_FIELD_##tag(PARAM_ROW_FWD(field, type, DS__PARAM_CK_##ckpt))

static const field fields[] = {
    DS_PARAM_REGISTRY(PARAM_ROW) /* every checkpointed field row of the registry */
    FV("ring_slots", pairs.L, T_SIZE, CKPT_MAX_L),
    FV("signal_links", sig_links, T_SIZE, 1ull << 62),
    FS("k", k, T_U64, 1, 4503599627370496ull /* DS_MAX_STEPS */),
    FS("stop", stop, T_INT, 1, DS_STOP_INTERRUPTED),
    FS("window_resolved", window_resolved, T_INT, 1, 1),
    FS("w1", w1, T_F64, 1, 0),
    FS("w2", w2, T_F64, 1, 0),
    FS("have_prev", have_prev, T_INT, 1, 1),
    FS("prev_t", prev_t, T_F64, 1, 0),
    FS("prev", prev, T_F64, NOBS, 0),
    FS("integral", integral, T_F64, NOBS, 0),
    FS("covered", covered, T_F64, 1, 0),
    FS("samples", samples, T_SIZE, 1, 4503599627370496ull),
    FS("regime", regime, T_INT, 1, DS__REGIME_RING),
    FS("regime_time", regime_time, T_F64, 2, 0),
    FS("regime_exits", regime_exits, T_U64, 2, UINT64_MAX),
};
enum { NFIELDS = sizeof fields / sizeof fields[0] };

/* The arrays after the scalars, by length: n * n (only for an explicit delay matrix, and for an
 * adjacency matrix), the samples of an empirical law, n * 2, n * 4L. */
enum { LEN_NN, LEN_GRAPH, LEN_SAMPLES, LEN_N2, LEN_SIGNAL, LEN_RING };
enum { NINPUTS = 3 }; /* the first arrays are inputs of the run, read before it is recreated */
static const struct {
    const char *name;
    size_t off; /* of the double * in struct ds_swarm */
    int len;
} arrays[] = {{"delay_matrix", offsetof(struct ds_swarm, delay_matrix), LEN_NN},
              {"graph_matrix", offsetof(struct ds_swarm, graph_matrix), LEN_GRAPH},
              {"delay_samples", offsetof(struct ds_swarm, delay_samples), LEN_SAMPLES},
              {"r", offsetof(struct ds_swarm, r), LEN_N2},
              {"v", offsetof(struct ds_swarm, v), LEN_N2},
              {"D", offsetof(struct ds_swarm, D), LEN_N2},
              {"signal_delays", offsetof(struct ds_swarm, sig_s), LEN_SIGNAL},
              {"hist", offsetof(struct ds_swarm, hist), LEN_RING}};
enum { NARRAYS = sizeof arrays / sizeof arrays[0] };

static size_t scalar_words(void) {
    size_t w = 0;
    for (size_t q = 0; q < NFIELDS; q++)
        w += fields[q].count;
    return w;
}

/* Doubles in array a for the run of p (n agents, its delay kind and samples) and L slots; 0
 * with *overflow set when the count does not fit. */
static uint64_t array_len(int a, const ds_params *p, uint64_t L, uint64_t links, int *overflow) {
    uint64_t r = 0, n = p->n;
    switch (arrays[a].len) {
    case LEN_NN:
        r = p->delay.kind == DS_DELAY_MATRIX ? n * n : 0; /* n <= 2^32 - 1: no wrap */
        break;
    case LEN_GRAPH:
        r = p->graph == DS_GRAPH_MATRIX ? n * n : 0;
        break;
    case LEN_SAMPLES:
        r = p->delay.kind == DS_DELAY_EMPIRICAL ? p->delay.nsamples : 0; /* <= 1e9 */
        break;
    case LEN_N2:
        r = 2 * n;
        break;
    case LEN_SIGNAL: /* the finite signal speed's links (signal_speed.h), 0 without it */
        r = links;
        break;
    default:
        *overflow |= __builtin_mul_overflow(4 * n, L, &r);
    }
    return r;
}

/* Expected file length, or 0 when the header's sizes overflow (no file can have them). */
static uint64_t expected_size(const ds_params *p, uint64_t L, uint64_t links) {
    int overflow = 0;
    uint64_t bytes = CKPT_HEAD + 8 * (uint64_t)scalar_words() + 8;
    for (int a = 0; a < NARRAYS; a++) {
        uint64_t len = array_len(a, p, L, links, &overflow), b;
        overflow |= __builtin_mul_overflow(len, 8, &b) || __builtin_add_overflow(bytes, b, &bytes);
    }
    return overflow ? 0 : bytes;
}

static unsigned char *field_addr(const field *f, ds_params *p, struct ds_swarm *s) {
    return (f->in == IN_PARAMS ? (unsigned char *)p : (unsigned char *)s) + f->off;
}

/* Value number e of field f as its 8 stored bytes. */
static uint64_t encode(const field *f, const unsigned char *at, size_t e) {
    uint64_t v = 0;
    if (f->type == T_F64 || f->type == T_U64)
        memcpy(&v, at + 8 * e, 8);
    else if (f->type == T_SIZE) {
        size_t z;
        memcpy(&z, at + sizeof z * e, sizeof z);
        v = z;
    } else {
        int i;
        memcpy(&i, at + sizeof i * e, sizeof i);
        v = (uint64_t)(int64_t)i;
    }
    return v;
}

/* Stores v into value e of field f; 0 if an integer is out of [0, max]. */
static int decode(const field *f, unsigned char *at, size_t e, uint64_t v) {
    if (f->type == T_F64 || f->type == T_U64) {
        memcpy(at + 8 * e, &v, 8);
        return 1;
    }
    if (v > f->max)
        return 0; /* a negative int, stored sign-extended, is above any max too */
    if (f->type == T_SIZE) {
        size_t z = (size_t)v;
        memcpy(at + sizeof z * e, &z, sizeof z);
    } else {
        int i = (int)v;
        memcpy(at + sizeof i * e, &i, sizeof i);
    }
    return 1;
}

/* ---------------------------------------------------------------- streams */

typedef struct {
    FILE *f;
    uint64_t hash;
    int ok;
} stream;

static void hash_bytes(uint64_t *h, const void *p, size_t len) {
    const unsigned char *b = p;
    for (size_t q = 0; q < len; q++) {
        *h ^= b[q];
        *h *= 0x100000001b3ull;
    }
}

static void put(stream *st, const void *p, size_t len) {
    if (!st->ok)
        return;
    if (fwrite(p, 1, len, st->f) != len)
        st->ok = 0;
    hash_bytes(&st->hash, p, len);
}

static void get(stream *st, void *p, size_t len) {
    if (st->ok && fread(p, 1, len, st->f) != len)
        st->ok = 0;
}

/* ---------------------------------------------------------------- writing */

ds_status ds_swarm_checkpoint_save(const ds_swarm *s, const char *path) {
    ds_status rc = DS_ERR_IO;
    char *tmp = NULL;
    stream st = {.f = NULL, .hash = FNV_OFFSET, .ok = 1};
    if (!s || !path)
        return DS_ERR_INVALID;
    tmp = ds__tmp_name(path);
    if (!tmp)
        return DS_ERR_NOMEM;
    st.f = fopen(tmp, "wb");
    if (!st.f)
        goto cleanup;
    const size_t L = s->pairs.L;
    put(&st, CKPT_MAGIC, 8);
    const uint32_t hdr[2] = {DS_CHECKPOINT_VERSION, CKPT_ENDIAN};
    put(&st, hdr, sizeof hdr);
    for (size_t q = 0; q < NFIELDS; q++) {
        const field *f = &fields[q];
        const unsigned char *at = field_addr(f, (ds_params *)&s->p, (struct ds_swarm *)s);
        for (size_t e = 0; e < f->count; e++) {
            uint64_t v = encode(f, at, e);
            put(&st, &v, 8);
        }
    }
    for (int a = 0; a < NARRAYS; a++) {
        int overflow = 0;
        uint64_t cnt = array_len(a, &s->p, L, s->sig_links, &overflow);
        const double *arr;
        memcpy(&arr, (const unsigned char *)s + arrays[a].off, sizeof arr);
        if (cnt)
            put(&st, arr, (size_t)cnt * sizeof(double));
    }
    uint64_t sum = st.hash;
    put(&st, &sum, 8);
    if (!st.ok)
        goto cleanup;
    int closed = fclose(st.f);
    st.f = NULL;
    rc = ds__commit(tmp, path, closed == 0 ? DS_OK : DS_ERR_IO);
cleanup:
    if (st.f)
        fclose(st.f);
    if (rc != DS_OK && tmp)
        unlink(tmp);
    free(tmp);
    return rc;
}

/* ---------------------------------------------------------------- reading */

/* The checksum over the first size - 8 bytes against the last 8, in one streaming pass. */
static int checksum_ok(FILE *f, uint64_t size) {
    unsigned char buf[65536];
    uint64_t h = FNV_OFFSET, left = size - 8, stored;
    if (fseek(f, 0, SEEK_SET) != 0)
        return 0;
    while (left > 0) {
        size_t chunk = left < sizeof buf ? (size_t)left : sizeof buf;
        if (fread(buf, 1, chunk, f) != chunk)
            return 0;
        hash_bytes(&h, buf, chunk);
        left -= chunk;
    }
    return fread(&stored, 1, 8, f) == 8 && stored == h;
}

/* Reads and checks everything up to the arrays: the header, the scalars into *p and *tmp (only
 * the fields of the table), the file's length and its checksum. Leaves f at the arrays. */
static ds_status read_header(FILE *f, ds_params *p, struct ds_swarm *tmp, char *msg, size_t len) {
    struct stat sb;
    char magic[8];
    uint32_t hdr[2];
    stream st = {.f = f, .hash = 0, .ok = 1};
    if (fstat(fileno(f), &sb) != 0)
        return ds__say(msg, len, DS_ERR_IO, "cannot determine the file's size");
    const uint64_t size = (uint64_t)sb.st_size;
    get(&st, magic, 8);
    get(&st, hdr, sizeof hdr);
    if (!st.ok || memcmp(magic, CKPT_MAGIC, 8) != 0)
        return ds__say(msg, len, DS_ERR_FORMAT, "not a delayswarm checkpoint");
    if (hdr[1] != CKPT_ENDIAN)
        return ds__say(msg, len, DS_ERR_FORMAT, "written on a machine of another byte order");
    if (hdr[0] != DS_CHECKPOINT_VERSION)
        return ds__say(msg, len, DS_ERR_FORMAT,
                       "checkpoint format version %u; this build reads version %d only", hdr[0],
                       DS_CHECKPOINT_VERSION);
    for (size_t q = 0; q < NFIELDS; q++) {
        const field *fd = &fields[q];
        for (size_t e = 0; e < fd->count; e++) {
            uint64_t v = 0;
            get(&st, &v, 8);
            if (!st.ok)
                return ds__say(msg, len, DS_ERR_FORMAT, "truncated (%llu bytes)",
                               (unsigned long long)size);
            if (!decode(fd, field_addr(fd, p, tmp), e, v))
                return ds__say(msg, len, DS_ERR_FORMAT, "damaged: field %s = %llu is out of range",
                               fd->name, (unsigned long long)v);
        }
    }
    uint64_t want = expected_size(p, tmp->pairs.L, tmp->sig_links);
    if (want != size)
        return ds__say(msg, len, DS_ERR_FORMAT,
                       "truncated or damaged: %llu bytes where its header implies %llu",
                       (unsigned long long)size, (unsigned long long)want);
    if (!checksum_ok(f, size))
        return ds__say(msg, len, DS_ERR_FORMAT, "damaged: the checksum does not match");
    if (fseek(f, (long)(CKPT_HEAD + 8 * scalar_words()), SEEK_SET) != 0)
        return ds__say(msg, len, DS_ERR_IO, "cannot seek");
    return DS_OK;
}

/* The restored swarm from a checked header: the run recreated from its parameters (the delays
 * sampled again, or the matrix read), then the table's swarm fields and the arrays. */
static ds_status restore(FILE *f, ds_params *p, const struct ds_swarm *tmp, size_t max_memory,
                         ds_swarm **out, char *msg, size_t len) {
    ds_status rc;
    double *inputs[NINPUTS] = {NULL, NULL, NULL}; /* the matrices, the empirical samples */
    ds_swarm *s = NULL;
    stream st = {.f = f, .hash = 0, .ok = 1};
    const ds_history_kind hk = p->history;
    p->max_memory = max_memory;
    /* The ring is restored from the file, so the history rule only matters for its record. */
    p->history = DS_HISTORY_CONSTANT;
    for (int a = 0; a < NINPUTS; a++) {
        /* Smaller than the file, whose length is checked: bounded by the limit. */
        int overflow = 0;
        uint64_t cnt = array_len(a, p, tmp->pairs.L, tmp->sig_links, &overflow);
        if (!cnt)
            continue;
        if (cnt > ds_memory_limit(max_memory) / sizeof(double))
            return ds__say(msg, len, DS_ERR_TOO_BIG, "the %s alone exceeds the memory limit",
                           arrays[a].name);
        if (!(inputs[a] = malloc((size_t)cnt * sizeof(double)))) {
            for (int b = 0; b < a; b++)
                free(inputs[b]);
            return ds__say(msg, len, DS_ERR_NOMEM, "out of memory");
        }
        get(&st, inputs[a], (size_t)cnt * sizeof(double));
    }
    p->delay_matrix = inputs[0];
    p->graph_matrix = inputs[1];
    p->delay.samples = inputs[2];
    ds_param_id bad;
    char why[300];
    if (!st.ok) {
        rc = ds__say(msg, len, DS_ERR_IO, "read error");
        goto cleanup;
    }
    if (ds_params_check_field(p, &bad, why, sizeof why) != DS_OK) {
        rc = ds__say(msg, len, DS_ERR_FORMAT, "damaged: parameter %s: %s", ds_param_name(bad), why);
        goto cleanup;
    }
    if ((rc = ds_swarm_create(p, &s)) != DS_OK) {
        ds__say(msg, len, rc, "cannot recreate the run: %s", ds_strerror(rc));
        goto cleanup;
    }
    for (size_t q = 0; q < NFIELDS; q++) {
        const field *fd = &fields[q];
        if (fd->in != IN_SWARM)
            continue;
        size_t bytes = fd->count * (fd->type == T_F64 || fd->type == T_U64 ? 8
                                    : fd->type == T_SIZE                   ? sizeof(size_t)
                                                                           : sizeof(int));
        const unsigned char *src = (const unsigned char *)tmp + fd->off;
        unsigned char *dst = (unsigned char *)s + fd->off;
        if (!fd->verify)
            memcpy(dst, src, bytes);
        else if (memcmp(dst, src, bytes) != 0) {
            rc = ds__say(msg, len, DS_ERR_FORMAT, "damaged: field %s differs from the run's",
                         fd->name);
            goto cleanup;
        }
    }
    s->p.history = hk;
    /* An automatic window is resolved again from the next t_end (delayswarm.h). */
    s->window_pending = s->window_resolved && s->p.window_t1 < 0.0;
    for (int a = NINPUTS; a < NARRAYS; a++) { /* the inputs were read above */
        int overflow = 0;
        uint64_t cnt = array_len(a, &s->p, s->pairs.L, s->sig_links, &overflow);
        double *arr;
        memcpy(&arr, (unsigned char *)s + arrays[a].off, sizeof arr);
        get(&st, arr, (size_t)cnt * sizeof(double));
    }
    if (!st.ok) {
        rc = ds__say(msg, len, DS_ERR_IO, "read error");
        goto cleanup;
    }
    *out = s;
    s = NULL;
    rc = DS_OK;
cleanup:
    ds_swarm_free(s);
    for (int a = 0; a < NINPUTS; a++)
        free(inputs[a]);
    return rc;
}

ds_status ds_swarm_checkpoint_read(const char *path, size_t max_memory, ds_swarm **out, char *msg,
                                   size_t msg_len) {
    return ds_swarm_checkpoint_read_stencils(path, max_memory, DS_STENCILS_AUTO, out, msg, msg_len);
}

ds_status ds_swarm_checkpoint_read_stencils(const char *path, size_t max_memory,
                                            ds_stencils stencils, ds_swarm **out, char *msg,
                                            size_t msg_len) {
    if (msg && msg_len)
        msg[0] = '\0';
    if (!path || !out)
        return ds__say(msg, msg_len, DS_ERR_INVALID, "no file given");
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f && errno == ENOMEM) /* the machine's failure (stdio's buffer), not the file's */
        return ds__say(msg, msg_len, DS_ERR_NOMEM, "out of memory");
    if (!f)
        return ds__say(msg, msg_len, DS_ERR_IO, "cannot open it");
    ds_params p = ds_params_default();
    p.stencils = stencils; /* a choice of the loader, like max_memory: not in the file */
    struct ds_swarm tmp;
    memset(&tmp, 0, sizeof tmp);
    ds_status rc = read_header(f, &p, &tmp, msg, msg_len);
    if (rc == DS_OK)
        rc = restore(f, &p, &tmp, max_memory, out, msg, msg_len);
    fclose(f);
    return rc;
}

ds_status ds_swarm_checkpoint_load_limited(const char *path, size_t max_memory, ds_swarm **out) {
    return ds_swarm_checkpoint_read(path, max_memory, out, NULL, 0);
}

ds_status ds_swarm_checkpoint_load(const char *path, ds_swarm **out) {
    return ds_swarm_checkpoint_read(path, 0, out, NULL, 0);
}
