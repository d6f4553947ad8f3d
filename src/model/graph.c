/*
 * graph.c - the communication graphs: their parameter checks and their generators (Erdos-Renyi,
 * Watts-Strogatz, random regular, an explicit matrix), each a pure function of (graph seed, n,
 * parameters) through the counter-based generator (rng.c) with its own stream tag.
 *
 * Counters (word 3 tells the uses apart): Erdos-Renyi pair {j < i}: (j, i, 0, 1); Watts-Strogatz
 * edge (i, i + d): the rewiring decision (i, d, 0, 2), the targets (i, d, try, 3), two per
 * counter; the regular pairing's shuffle (position, round, try, 4). A uniform integer in [0, m)
 * is floor(u m) for a uniform u with 53 bits (bias below m / 2^53).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "graph.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { GEN_ER = 1, GEN_WS_DECIDE = 2, GEN_WS_TARGET = 3, GEN_REGULAR = 4 };
enum { REGULAR_TRIES = 100 };

const char *ds_graph_kind_name(ds_graph_kind kind) {
    static const char *const names[] = {"all", "er", "ws", "regular", "matrix"};
    return kind >= 0 && kind < DS_GRAPH_KIND_COUNT ? names[kind] : "unknown";
}

const char *ds_normalize_name(ds_normalize norm) {
    return norm == DS_NORMALIZE_N ? "n" : norm == DS_NORMALIZE_DEGREE ? "degree" : "unknown";
}

static void uniforms(uint64_t seed, uint32_t c0, uint32_t c1, uint32_t c2, uint32_t gen,
                     double u[2]) {
    const uint32_t ctr[4] = {c0, c1, c2, gen};
    ds__uniform2(seed, DS__TAG_GRAPH, ctr, u);
}

/* ---------------------------------------------------------------- a set of undirected edges */

/* Open addressing with linear probing and backward-shift deletion; key (u << 32 | v), u < v. */
typedef struct {
    uint64_t *slot;
    size_t mask;
} edge_set;

static const uint64_t EMPTY = UINT64_MAX;

static uint64_t key_of(size_t a, size_t b) {
    return a < b ? (uint64_t)a << 32 | b : (uint64_t)b << 32 | a;
}

static size_t hash_of(uint64_t k, size_t mask) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return (size_t)k & mask;
}

static int set_init(edge_set *s, size_t edges) {
    size_t cap = 16;
    while (cap < 2 * edges + 16)
        cap *= 2;
    s->mask = cap - 1;
    s->slot = malloc(cap * sizeof *s->slot);
    if (!s->slot)
        return 0;
    memset(s->slot, 0xff, cap * sizeof *s->slot);
    return 1;
}

static void set_clear(edge_set *s) {
    memset(s->slot, 0xff, (s->mask + 1) * sizeof *s->slot);
}

static int set_has(const edge_set *s, size_t a, size_t b) {
    uint64_t k = key_of(a, b);
    for (size_t h = hash_of(k, s->mask);; h = (h + 1) & s->mask) {
        if (s->slot[h] == k)
            return 1;
        if (s->slot[h] == EMPTY)
            return 0;
    }
}

static void set_add(edge_set *s, size_t a, size_t b) {
    uint64_t k = key_of(a, b);
    size_t h = hash_of(k, s->mask);
    while (s->slot[h] != EMPTY && s->slot[h] != k)
        h = (h + 1) & s->mask;
    s->slot[h] = k;
}

static void set_del(edge_set *s, size_t a, size_t b) {
    uint64_t k = key_of(a, b);
    size_t h = hash_of(k, s->mask);
    while (s->slot[h] != k) {
        if (s->slot[h] == EMPTY)
            return;
        h = (h + 1) & s->mask;
    }
    /* Backward shift: move up every later key of the run whose home is not between the hole and
     * itself, so no probe sequence is broken. */
    for (size_t j = (h + 1) & s->mask; s->slot[j] != EMPTY; j = (j + 1) & s->mask) {
        size_t home = hash_of(s->slot[j], s->mask);
        if (((j - home) & s->mask) >= ((j - h) & s->mask)) {
            s->slot[h] = s->slot[j];
            h = j;
        }
    }
    s->slot[h] = EMPTY;
}

/* ---------------------------------------------------------------- in-lists from edges */

void ds__graph_release(ds__graph *g) {
    if (!g)
        return;
    free(g->start);
    free(g->src);
    free(g->w);
    memset(g, 0, sizeof *g);
}

static int cmp_u64(const void *a, const void *b) {
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

static ds_status graph_alloc(ds__graph *g, size_t n, size_t links) {
    g->n = n;
    g->start = calloc(n + 1, sizeof *g->start);
    g->src = malloc((links ? links : 1) * sizeof *g->src);
    g->w = malloc((links ? links : 1) * sizeof *g->w);
    return g->start && g->src && g->w ? DS_OK : DS_ERR_NOMEM;
}

/* Undirected unit-weight edges (keys, any order) to in-lists. Sorted lexicographically, edge
 * (u, v) appends u to v's list and v to u's: receiver r meets its sources u < r first (edges
 * sorted by u), then its v > r ascending, so every list comes out sorted. */
static ds_status from_edges(size_t n, uint64_t *keys, size_t m, ds__graph *g) {
    qsort(keys, m, sizeof *keys, cmp_u64);
    if (graph_alloc(g, n, 2 * m) != DS_OK)
        return DS_ERR_NOMEM;
    for (size_t e = 0; e < m; e++) {
        g->start[(keys[e] >> 32) + 1]++;
        g->start[(keys[e] & 0xffffffffu) + 1]++;
    }
    for (size_t i = 0; i < n; i++)
        g->start[i + 1] += g->start[i];
    size_t *fill = malloc(n * sizeof *fill);
    if (!fill)
        return DS_ERR_NOMEM;
    memcpy(fill, g->start, n * sizeof *fill);
    for (size_t e = 0; e < m; e++) {
        size_t u = keys[e] >> 32, v = keys[e] & 0xffffffffu;
        g->src[fill[v]] = (uint32_t)u;
        g->w[fill[v]++] = 1.0;
        g->src[fill[u]] = (uint32_t)v;
        g->w[fill[u]++] = 1.0;
    }
    free(fill);
    g->symmetric = 1;
    return DS_OK;
}

/* ---------------------------------------------------------------- Erdos-Renyi */

static int er_link(uint64_t seed, double p, size_t j, size_t i) {
    double u[2];
    uniforms(seed, (uint32_t)j, (uint32_t)i, 0, GEN_ER, u);
    return u[0] < p; /* u in (0, 1): p = 0 never, p = 1 always */
}

/* One Bernoulli draw per pair, rows in parallel (a count pass, then a fill pass into each row's
 * place): the same edges for any thread count. */
static ds_status build_er(const ds_params *p, ds__graph *g) {
    const size_t n = p->n;
    size_t *cnt = calloc(n + 1, sizeof *cnt);
    if (!cnt)
        return DS_ERR_NOMEM;
#pragma omp parallel for schedule(dynamic, 16)
    for (size_t j = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++)
            cnt[j + 1] += (size_t)er_link(p->graph_seed, p->graph_p, j, i);
    for (size_t j = 0; j < n; j++)
        cnt[j + 1] += cnt[j];
    uint64_t *keys = malloc((cnt[n] ? cnt[n] : 1) * sizeof *keys);
    ds_status st = DS_ERR_NOMEM;
    if (keys) {
#pragma omp parallel for schedule(dynamic, 16)
        for (size_t j = 0; j < n; j++)
            for (size_t i = j + 1, q = cnt[j]; i < n; i++)
                if (er_link(p->graph_seed, p->graph_p, j, i))
                    keys[q++] = key_of(j, i);
        st = from_edges(n, keys, cnt[n], g);
    }
    free(keys);
    free(cnt);
    return st;
}

/* ---------------------------------------------------------------- Watts-Strogatz */

/* The lattice edge (i, i + d) in slot (d - 1) n + i; rewiring as in Watts and Strogatz (1998) and
 * NetworkX's watts_strogatz_graph: d outer, i inner, each edge at most once, the target by
 * rejection (expected n / (n - 1 - deg i) draws; an agent linked to all keeps its edge). */
static ds_status build_ws(const ds_params *p, ds__graph *g) {
    const size_t n = p->n, h = p->graph_k / 2, m = n * h;
    uint64_t *keys = malloc((m ? m : 1) * sizeof *keys);
    size_t *deg = malloc(n * sizeof *deg);
    edge_set set = {0};
    ds_status st = DS_ERR_NOMEM;
    if (!keys || !deg || !set_init(&set, m))
        goto cleanup;
    for (size_t d = 1; d <= h; d++)
        for (size_t i = 0; i < n; i++) {
            keys[(d - 1) * n + i] = key_of(i, (i + d) % n);
            set_add(&set, i, (i + d) % n);
        }
    for (size_t i = 0; i < n; i++)
        deg[i] = 2 * h;
    for (size_t d = 1; d <= h && p->graph_beta > 0.0; d++)
        for (size_t i = 0; i < n; i++) {
            double u[2];
            uniforms(p->graph_seed, (uint32_t)i, (uint32_t)d, 0, GEN_WS_DECIDE, u);
            if (!(u[0] < p->graph_beta) || deg[i] >= n - 1)
                continue;
            size_t v = (i + d) % n, w = n;
            for (uint32_t t = 0; w == n; t++) {
                uniforms(p->graph_seed, (uint32_t)i, (uint32_t)d, t, GEN_WS_TARGET, u);
                for (int q = 0; q < 2 && w == n; q++) {
                    size_t c = (size_t)(u[q] * (double)n);
                    if (c != i && !set_has(&set, i, c))
                        w = c;
                }
            }
            set_del(&set, i, v);
            set_add(&set, i, w);
            deg[v]--;
            deg[w]++;
            keys[(d - 1) * n + i] = key_of(i, w);
        }
    st = from_edges(n, keys, m, g);
cleanup:
    free(set.slot);
    free(deg);
    free(keys);
    return st;
}

/* ---------------------------------------------------------------- random regular */

/* One try of the pairing algorithm: the free half-edges ("stubs") shuffled (Fisher-Yates) and
 * paired in order; a pair that would make a loop or a double link goes back, in the order met.
 * A round that links nothing ends the try unless some two distinct leftover agents are still
 * unlinked (Steger and Wormald; NetworkX's random_regular_graph). Returns 1 when every stub is
 * paired, the edges in set. */
static int regular_try(size_t n, size_t k, uint64_t seed, uint32_t try, edge_set *set,
                       uint32_t *stubs) {
    size_t P = n * k;
    set_clear(set);
    for (size_t q = 0; q < P; q++)
        stubs[q] = (uint32_t)(q / k);
    for (uint32_t round = 0; P > 0; round++) {
        for (size_t q = P - 1; q > 0; q--) {
            double u[2];
            uniforms(seed, (uint32_t)q, round, try, GEN_REGULAR, u);
            size_t r = (size_t)(u[0] * (double)(q + 1));
            uint32_t t = stubs[q];
            stubs[q] = stubs[r];
            stubs[r] = t;
        }
        size_t back = 0, linked = 0;
        for (size_t q = 0; q + 1 < P; q += 2) {
            uint32_t a = stubs[q], b = stubs[q + 1];
            if (a != b && !set_has(set, a, b)) {
                set_add(set, a, b);
                linked++;
            } else {
                stubs[back++] = a;
                stubs[back++] = b;
            }
        }
        P = back;
        if (linked == 0 || round == UINT32_MAX) {
            int suitable = 0;
            for (size_t x = 0; x < P && !suitable; x++)
                for (size_t y = x + 1; y < P && !suitable; y++)
                    suitable = stubs[x] != stubs[y] && !set_has(set, stubs[x], stubs[y]);
            if (!suitable || round == UINT32_MAX)
                return 0;
        }
    }
    return 1;
}

/* The k-regular graph, or for k > (n - 1) / 2 the complement of an (n - 1 - k)-regular one (the
 * pairing works best on sparse graphs). *tries gets the number of tries used; DS_ERR_INVALID
 * when all REGULAR_TRIES failed. */
static ds_status build_regular(const ds_params *p, ds__graph *g, int *tries) {
    const size_t n = p->n;
    const int complement = p->graph_k > (n - 1) / 2;
    const size_t k = complement ? n - 1 - p->graph_k : p->graph_k, m = n * k / 2;
    uint32_t *stubs = malloc((n * k > 0 ? n * k : 1) * sizeof *stubs);
    edge_set set = {0};
    ds_status st = DS_ERR_NOMEM;
    if (!stubs || !set_init(&set, m))
        goto cleanup;
    st = DS_ERR_INVALID;
    for (*tries = 1; *tries <= REGULAR_TRIES; ++*tries)
        if (regular_try(n, k, p->graph_seed, (uint32_t)*tries, &set, stubs)) {
            st = DS_OK;
            break;
        }
    if (st != DS_OK || !g)
        goto cleanup;
    size_t links = complement ? n * (n - 1) - 2 * m : 2 * m, e = 0;
    st = DS_ERR_NOMEM;
    uint64_t *keys = malloc((links / 2 ? links / 2 : 1) * sizeof *keys);
    if (!keys)
        goto cleanup;
    for (size_t j = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++)
            if (set_has(&set, j, i) != complement)
                keys[e++] = key_of(j, i);
    st = from_edges(n, keys, e, g);
    free(keys);
cleanup:
    free(set.slot);
    free(stubs);
    return st;
}

/* ---------------------------------------------------------------- explicit matrix */

static ds_status build_matrix(const ds_params *p, ds__graph *g) {
    const size_t n = p->n;
    const double *A = p->graph_matrix;
    size_t links = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            links += i != j && A[i * n + j] > 0.0;
    if (graph_alloc(g, n, links) != DS_OK)
        return DS_ERR_NOMEM;
    g->symmetric = 1;
    for (size_t i = 0, e = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++) {
            if (i == j || !(A[i * n + j] > 0.0))
                continue;
            g->src[e] = (uint32_t)j;
            g->w[e++] = A[i * n + j];
            g->symmetric &= A[i * n + j] == A[j * n + i];
        }
        g->start[i + 1] = e;
    }
    return DS_OK;
}

ds_status ds__graph_build(const ds_params *p, ds__graph *g, char *msg, size_t len) {
    memset(g, 0, sizeof *g);
    ds_status st = DS_ERR_INVALID;
    int tries = 0;
    switch (p->graph) {
    case DS_GRAPH_ER:
        st = build_er(p, g);
        break;
    case DS_GRAPH_WS:
        st = build_ws(p, g);
        break;
    case DS_GRAPH_REGULAR:
        st = build_regular(p, g, &tries);
        if (st == DS_ERR_INVALID)
            ds__say(msg, len, st,
                    "k: no random %zu-regular graph on %zu agents found in %d tries of the "
                    "pairing algorithm (graph seed %llu); another seed may succeed",
                    p->graph_k, p->n, REGULAR_TRIES, (unsigned long long)p->graph_seed);
        break;
    case DS_GRAPH_MATRIX:
        st = build_matrix(p, g);
        break;
    default:
        break;
    }
    if (st != DS_OK)
        ds__graph_release(g);
    return st;
}

ds_status ds_params_adjacency(const ds_params *p, double *A, char *msg, size_t len) {
    if (!p || !A || p->n < 2)
        return ds__say(msg, len, DS_ERR_INVALID, "at least 2 agents are needed");
    ds_param_id field = DS_PARAM_NONE;
    ds_status st = ds__graph_check(p, &field, msg, len);
    if (st != DS_OK)
        return st;
    const size_t n = p->n;
    for (size_t k = 0; k < n * n; k++)
        A[k] = (k / n == k % n || p->graph != DS_GRAPH_ALL) ? 0.0 : 1.0;
    if (p->graph == DS_GRAPH_ALL)
        return DS_OK;
    ds__graph g;
    if ((st = ds__graph_build(p, &g, msg, len)) != DS_OK)
        return st;
    for (size_t i = 0; i < n; i++)
        for (size_t e = g.start[i]; e < g.start[i + 1]; e++)
            A[i * n + g.src[e]] = g.w[e];
    ds__graph_release(&g);
    return DS_OK;
}

/* ---------------------------------------------------------------- checks */

static ds_status bad(ds_param_id *field, ds_param_id id) {
    *field = id;
    return DS_ERR_INVALID;
}

static ds_status check_matrix(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    const size_t n = p->n;
    const double *A = p->graph_matrix;
    if (!A)
        return ds__say(msg, len, bad(field, DS_PARAM_GRAPH), "no adjacency matrix given");
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++) {
            double a = A[i * n + j];
            if (i == j)
                continue;
            if (!isfinite(a) || a < 0.0)
                return ds__say(msg, len, bad(field, DS_PARAM_GRAPH),
                               "matrix: every link weight must be finite and >= 0, got %g in "
                               "row %zu, column %zu",
                               a, i + 1, j + 1);
            if (!p->allow_asymmetric && a != A[j * n + i])
                return ds__say(msg, len, bad(field, DS_PARAM_GRAPH),
                               "matrix: not symmetric (A_ij = %g in row %zu, column %zu differs "
                               "from A_ji = %g); allow_asymmetric accepts a directed graph",
                               a, i + 1, j + 1, A[j * n + i]);
        }
    return DS_OK;
}

static ds_status check_k(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    const size_t n = p->n, k = p->graph_k;
    if (p->graph == DS_GRAPH_WS && (k % 2 || k < 2 || k > n - 1))
        return ds__say(msg, len, bad(field, DS_PARAM_GRAPH),
                       "k: the ring lattice needs an even k between 2 and n - 1 = %zu, got %zu",
                       n - 1, k);
    if (p->graph == DS_GRAPH_REGULAR) {
        if (k < 1 || k > n - 1)
            return ds__say(msg, len, bad(field, DS_PARAM_GRAPH),
                           "k: must be between 1 and n - 1 = %zu, got %zu", n - 1, k);
        if ((double)n * (double)k > 4294967295.0)
            return ds__say(msg, len, bad(field, DS_PARAM_GRAPH),
                           "k: n k = %g half-links exceed the generator's 2^32", (double)n * k);
        if ((n * k) % 2)
            return ds__say(msg, len, bad(field, DS_PARAM_GRAPH),
                           "k: no %zu-regular graph on %zu agents exists (n k must be even)", k, n);
    }
    return DS_OK;
}

static ds_status check_prob(double v, const char *key, ds_param_id *field, char *msg, size_t len) {
    if (!(v >= 0.0 && v <= 1.0))
        return ds__say(msg, len, bad(field, DS_PARAM_GRAPH), "%s: must be in [0, 1], got %g", key,
                       v);
    return DS_OK;
}

ds_status ds__graph_check(const ds_params *p, ds_param_id *field, char *msg, size_t len) {
    if (p->graph < 0 || p->graph >= DS_GRAPH_KIND_COUNT)
        return ds__say(msg, len, bad(field, DS_PARAM_GRAPH), "unknown graph kind %d",
                       (int)p->graph);
    if (p->normalize != DS_NORMALIZE_N && p->normalize != DS_NORMALIZE_DEGREE)
        return ds__say(msg, len, bad(field, DS_PARAM_NORMALIZE),
                       "must be n (a/N) or degree (a/k_i), got %d", (int)p->normalize);
    ds_status st = DS_OK;
    switch (p->graph) {
    case DS_GRAPH_ER:
        return check_prob(p->graph_p, "p", field, msg, len);
    case DS_GRAPH_WS:
        if ((st = check_k(p, field, msg, len)) != DS_OK)
            return st;
        return check_prob(p->graph_beta, "beta", field, msg, len);
    case DS_GRAPH_REGULAR: {
        if ((st = check_k(p, field, msg, len)) != DS_OK)
            return st;
        /* Drawn only where create would not refuse the run's size anyway (the pairing needs
         * about 40 bytes per half-link). */
        int tries;
        if ((double)p->n * (double)p->graph_k * 40.0 > (double)ds_memory_limit(p->max_memory))
            return DS_OK;
        st = build_regular(p, NULL, &tries);
        if (st == DS_ERR_INVALID)
            return ds__say(msg, len, bad(field, DS_PARAM_GRAPH),
                           "k: no random %zu-regular graph on %zu agents found in %d tries of "
                           "the pairing algorithm (graph seed %llu); another seed may succeed",
                           p->graph_k, p->n, REGULAR_TRIES, (unsigned long long)p->graph_seed);
        return DS_OK; /* out of memory here is create's to report */
    }
    case DS_GRAPH_MATRIX:
        return check_matrix(p, field, msg, len);
    default:
        return DS_OK;
    }
}

double ds__graph_expected_links(const ds_params *p) {
    double n = (double)p->n, all = n * (n - 1.0);
    switch (p->graph) {
    case DS_GRAPH_ER:
        return p->graph_p >= 0.0 && p->graph_p <= 1.0 ? p->graph_p * all : all;
    case DS_GRAPH_WS:
    case DS_GRAPH_REGULAR:
        return fmin(all, n * (double)p->graph_k);
    case DS_GRAPH_MATRIX: {
        double c = 0.0;
        if (p->graph_matrix)
            for (size_t q = 0; q < p->n * p->n; q++)
                c += q % (p->n + 1) != 0 && p->graph_matrix[q] > 0.0;
        return c;
    }
    default:
        return all;
    }
}
