/*
 * switching.c - random switching of the delays (switching.h, docs/model.md "Time-varying
 * delays"): the event process, the checks and bounds of both time-varying mechanisms, and the
 * hooks that keep the time-block kernel exact while links switch.
 *
 * The event process of a link is a pure function of (delay_seed, link, window): time is cut in
 * windows [w, w + 1) / lambda; window w holds Poisson(1) events (inversion of one uniform) at
 * uniform times, each with its own uniform for the new delay. Independent Poisson counts with
 * uniform positions in disjoint windows are a Poisson process of rate lambda. So the delay at any
 * step index is found by looking at a few windows (expected about two), never by replaying the
 * run: a restart rebuilds the state for its step from the seed alone.
 *
 * The kernel. A time block computes the long pairs' terms of B steps at once with each pair's
 * stencil fixed over the block (internal.h). At a block start the links whose next event falls
 * inside the block are found in a calendar (buckets by block number, an intrusive list, no
 * allocation); those with an event at a step index inside (kb, kb + B - 1] are taken out of the
 * block kernel (stencil 0, which the kernel decodes as zero weights) and summed step by step with
 * the short links from ds__pairs' short list, which this file rebuilds at each block start
 * through the shared two-pass build (ds__short_rebuild, short_pairs.c)
 * (sorted by receiver then source, a canonical order, so the bits depend on the step index only).
 * After the step that commits index e, every link with an event at e has its term in D(t_e)
 * replaced: D += T_new - T_old, read from the committed ring, so the next predictor uses the new
 * delays (the step rule: step k uses the delays in effect at t_k in both stages). A block without
 * events costs one bucket visit; a block with events costs, per switching link, two quantiles'
 * worth of work at most and its per-step terms (a scalar loop, about 3 ns per directed link-step).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "switching.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

enum {
    NB = 1024, /* calendar buckets (block numbers modulo NB) */
    F_LISTED = 1,
    F_SHORT = 2,
    F_EXCL = 4,
    F_EVENT = 8 /* per-link flags */
};
#define NONE SIZE_MAX

struct ds__tv {
    ds__mod *mod; /* modulation; NULL for switching */
    /* switching */
    ds_delay_dist law;
    uint64_t seed;
    double rate, dt, tau_max; /* every redraw clamped to tau_max */
    int sym;
    size_t n, npairs, nlinks;
    const size_t *row_start; /* pp's */
    double *cur;             /* per link: the stencil after the events applied so far */
    uint64_t *next;          /* per link: index of its first event not yet applied */
    double *nexts;           /* and that event's stencil */
    size_t *bnext;           /* calendar: next link in the same bucket */
    unsigned char *flag;
    size_t bhead[NB];
    size_t *shortl, nshortl, capshortl; /* links listed as short (F_LISTED; F_SHORT if still) */
    size_t *ev, nev, capev;             /* links with an event in (kb, kb + B], ascending */
    size_t *elink, capent;              /* per short-list entry: its link */
    uint64_t *ekey;                     /* sort keys while building */
    size_t nkeys;                       /* of ekey, while building */
    size_t *fill;                       /* n: ds__short_rebuild's scratch */
    uint64_t kb;
    int synced;
};

/* ---------------------------------------------------------------- bounds */

static int tv_on(const ds_params *p) {
    return p->switch_rate > 0.0 || p->modulation_eps != 0.0;
}

/* The largest delay a redraw can give (a uniform is at most 1 - 2^-53): ds__delay_draw_max. */
double ds__switch_tau_max(const ds_delay_dist *d) {
    return ds__delay_draw_max(d);
}

double ds__switch_bytes(const ds_params *p) {
    double n = (double)p->n, links = n * (n - 1.0) * (p->asymmetric_draws ? 1.0 : 0.5);
    return links * 33.0 + sizeof(struct ds__tv);
}

/* ---------------------------------------------------------------- the event process */

/* Receiver, source and the counter words of link q. */
typedef struct {
    uint32_t recv, src, a, b, dir;
} ends;

static ends link_ends(const ds__tv *tv, size_t q) {
    size_t pq = q % tv->npairs, lo = 0, hi = tv->n - 1;
    while (hi - lo > 1) { /* the row j with row_start[j] <= pq < row_start[j + 1] */
        size_t mid = lo + (hi - lo) / 2;
        if (tv->row_start[mid] <= pq)
            lo = mid;
        else
            hi = mid;
    }
    uint32_t j = (uint32_t)lo, i = (uint32_t)(lo + 1 + (pq - tv->row_start[lo]));
    ends e;
    if (tv->sym)
        e = (ends){i, j, j, i, 0};
    else if (q < tv->npairs)
        e = (ends){i, j, i, j, 1};
    else
        e = (ends){j, i, j, i, 1};
    return e;
}

static double initial_stencil(const ds__tv *tv, const ends *e) {
    double t = tv->sym ? ds_delay_dist_sample_pair(&tv->law, tv->seed, e->recv, e->src)
                       : ds_delay_dist_sample_directed(&tv->law, tv->seed, e->recv, e->src);
    return t / tv->dt;
}

/* Window w's events in time order: times and the uniforms of their new delays; the count. */
static int window_events(const ds__tv *tv, const ends *e, uint64_t w, double *times, double *u1) {
    uint32_t ctr[4] = {e->a, e->b, (uint32_t)w,
                       (uint32_t)((w >> 32) & 0xFFFFFFu) | (uint32_t)e->dir << 31};
    double u[2];
    ds__uniform2(tv->seed, DS__TAG_SWITCH, ctr, u);
    /* Poisson(1) by inversion; a 53-bit uniform never passes about 19. */
    int c = 0;
    double pk = exp(-1.0), cdf = pk;
    while (u[0] > cdf && c < 62) {
        c++;
        pk /= (double)c;
        cdf += pk;
    }
    for (int r = 0; r < c; r++) {
        ctr[3] =
            (uint32_t)((w >> 32) & 0xFFFFFFu) | (uint32_t)(r + 1) << 24 | (uint32_t)e->dir << 31;
        ds__uniform2(tv->seed, DS__TAG_SWITCH, ctr, u);
        double t = ((double)w + u[0]) / tv->rate, v = u[1];
        int q = r; /* insertion by time; equal times keep the draw order */
        while (q > 0 && times[q - 1] > t) {
            times[q] = times[q - 1];
            u1[q] = u1[q - 1];
            q--;
        }
        times[q] = t;
        u1[q] = v;
    }
    return c;
}

static uint64_t event_index(const ds__tv *tv, double t) {
    return (uint64_t)ceil(t / tv->dt);
}

/* An event's new stencil: the static draws' mapping at its uniform (ds__delay_draw). */
static double event_stencil(const ds__tv *tv, double u) {
    double t = ds__delay_draw(&tv->law, u);
    return (t < tv->tau_max ? t : tv->tau_max) / tv->dt;
}

static uint64_t window_of(const ds__tv *tv, uint64_t k) {
    return (uint64_t)floor((double)k * tv->dt * tv->rate);
}

/* The first index > k at which the link has events, and the stencil of the last of them (two
 * events within one step: the later one is in effect). */
static void next_event(const ds__tv *tv, const ends *e, uint64_t k, uint64_t *index, double *s) {
    double times[64], u1[64], ub = 0.5;
    uint64_t best = 0;
    int found = 0;
    /* Windows before w0 end at least 1/lambda >= dt before t_k: their events are in effect. */
    uint64_t w = window_of(tv, k);
    for (w = w ? w - 1 : 0;; w++) {
        /* A window starting after t_(best+1) holds no event at index best. */
        if (found && (double)w / tv->rate > (double)(best + 1) * tv->dt)
            break;
        int c = window_events(tv, e, w, times, u1), r = 0;
        for (; r < c; r++) {
            uint64_t ke = event_index(tv, times[r]);
            if (ke <= k)
                continue;
            if (found && ke != best)
                break;
            found = 1;
            best = ke;
            ub = u1[r];
        }
        if (r < c)
            break;
    }
    *index = best;
    *s = event_stencil(tv, ub);
}

static double stencil_at(const ds__tv *tv, const ends *e, uint64_t k) {
    double times[64], u1[64];
    /* Windows after w1 start at least 1/lambda >= dt after t_k: none of theirs is in effect. */
    for (uint64_t w = window_of(tv, k) + 1;; w--) {
        int c = window_events(tv, e, w, times, u1);
        for (int r = c - 1; r >= 0; r--)
            if (event_index(tv, times[r]) <= k)
                return event_stencil(tv, u1[r]);
        if (w == 0)
            return initial_stencil(tv, e);
    }
}

double ds__switch_stencil_at(const ds__tv *tv, size_t link, uint64_t k) {
    ends e = link_ends(tv, link);
    return stencil_at(tv, &e, k);
}

void ds__switch_next(const ds__tv *tv, size_t link, uint64_t k, uint64_t *index, double *s) {
    ends e = link_ends(tv, link);
    next_event(tv, &e, k, index, s);
}

int ds__switch_window(const ds__tv *tv, size_t link, uint64_t w, double *times, double *delays) {
    ends e = link_ends(tv, link);
    int c = window_events(tv, &e, w, times, delays);
    for (int r = 0; r < c; r++)
        delays[r] = event_stencil(tv, delays[r]) * tv->dt;
    return c;
}

const ds__mod *ds__tv_mod(const ds__tv *tv) {
    return tv ? tv->mod : NULL;
}

size_t ds__tv_links(const ds__tv *tv) {
    return tv ? tv->nlinks : 0;
}

/* ---------------------------------------------------------------- create and free */

void ds__tv_free(ds__tv *tv) {
    if (!tv)
        return;
    ds__mod_free(tv->mod);
    free(tv->cur);
    free(tv->next);
    free(tv->nexts);
    free(tv->bnext);
    free(tv->flag);
    free(tv->shortl);
    free(tv->ev);
    free(tv->elink);
    free(tv->ekey);
    free(tv->fill);
    free(tv);
}

/* pp's ring widened to the bound: the short list's offsets 2 (L - 2 - m) move with L. */
static void widen_ring(ds__pairs *pp, double tau_max, double dt) {
    size_t L = (size_t)(int32_t)(tau_max / dt) + 3 + DS__BLOCK;
    if (L <= pp->L)
        return;
    for (size_t e = 0; e < pp->nshort; e++)
        pp->short_off[e] += 2 * (int64_t)(L - pp->L);
    pp->L = L;
}

ds_status ds__tv_create(const ds_params *p, ds__pairs *pp, ds__tv **out) {
    *out = NULL;
    if (!tv_on(p))
        return DS_OK;
    ds__pairs_stencils_change(pp);
    ds__tv *tv = calloc(1, sizeof *tv);
    if (!tv)
        return DS_ERR_NOMEM;
    ds_status st = DS_ERR_NOMEM;
    if (p->modulation_eps != 0.0) {
        if ((st = ds__mod_create(p, pp, &tv->mod)) != DS_OK)
            goto fail;
        *out = tv;
        return DS_OK;
    }
    tv->law = p->delay;
    tv->seed = p->delay_seed;
    tv->rate = p->switch_rate;
    tv->dt = p->dt;
    tv->tau_max = ds__switch_tau_max(&p->delay);
    tv->sym = !p->asymmetric_draws;
    tv->n = pp->n;
    tv->npairs = pp->npairs;
    tv->nlinks = pp->npairs * (tv->sym ? 1 : 2);
    tv->row_start = pp->row_start;
    if (!(tv->tau_max / p->dt <= (double)(INT32_MAX - 4 - DS__BLOCK))) {
        st = DS_ERR_INVALID;
        goto fail;
    }
    const size_t nl = tv->nlinks;
    tv->cur = malloc(nl * sizeof *tv->cur);
    tv->next = malloc(nl * sizeof *tv->next);
    tv->nexts = malloc(nl * sizeof *tv->nexts);
    tv->bnext = malloc(nl * sizeof *tv->bnext);
    tv->flag = calloc(nl, 1);
    tv->fill = malloc((tv->n ? tv->n : 1) * sizeof *tv->fill);
    if (!tv->cur || !tv->next || !tv->nexts || !tv->bnext || !tv->flag || !tv->fill)
        goto fail;
    widen_ring(pp, tv->tau_max, p->dt);
    *out = tv;
    return DS_OK;
fail:
    ds__tv_free(tv);
    return st;
}

/* ---------------------------------------------------------------- the block hooks */

static void set_kernel_stencil(ds__tv *tv, ds__pairs *pp, size_t q, double s) {
    if (q < tv->npairs)
        pp->s[q] = s;
    else
        pp->s_t[q - tv->npairs] = s;
}

static void calendar_push(ds__tv *tv, size_t q) {
    size_t b = (size_t)((tv->next[q] - 1) / DS__BLOCK) % NB;
    tv->bnext[q] = tv->bhead[b];
    tv->bhead[b] = q;
}

/* The short flag of link q from its current stencil; listed once while short. */
static void update_short(ds__tv *tv, size_t q) {
    if ((int32_t)tv->cur[q] < DS__BLOCK) {
        tv->flag[q] |= F_SHORT;
        if (!(tv->flag[q] & F_LISTED)) {
            tv->flag[q] |= F_LISTED;
            tv->shortl[tv->nshortl++] = q;
        }
    } else {
        tv->flag[q] &= (unsigned char)~F_SHORT;
    }
}

/* Room for nlinks links on the per-step list (their entries and m = 0 entries), nev event links
 * and nshort listed short links. pp's arrays are reallocated in place (ds__pairs_release frees
 * them); a failure leaves every array valid and at least its old size. */
static ds_status reserve(ds__tv *tv, ds__pairs *pp, size_t nlinks, size_t nev, size_t nshort) {
    size_t ent = nlinks * (tv->sym ? 2 : 1);
    if (ent > tv->capent) {
        size_t c = ent + ent / 2 + 16;
        void *a[8] = {pp->short_src, pp->short_off, pp->zero_recv, pp->zero_src,
                      pp->zero_w,    tv->elink,     tv->ekey,      pp->short_w};
        const size_t sz[8] = {sizeof *pp->short_src, sizeof *pp->short_off,  sizeof *pp->zero_recv,
                              sizeof *pp->zero_src,  sizeof *pp->zero_w,     sizeof *tv->elink,
                              sizeof *tv->ekey,      3 * sizeof *pp->short_w};
        int ok = 1;
        for (int x = 0; x < 8; x++) {
            void *q = ok ? realloc(a[x], c * sz[x]) : NULL;
            ok = q != NULL;
            a[x] = q ? q : a[x];
        }
        pp->short_src = a[0];
        pp->short_off = a[1];
        pp->zero_recv = a[2];
        pp->zero_src = a[3];
        pp->zero_w = a[4];
        tv->elink = a[5];
        tv->ekey = a[6];
        pp->short_w = a[7];
        if (!ok)
            return DS_ERR_NOMEM;
        tv->capent = c;
    }
    if (nev > tv->capev) {
        size_t c = nev + nev / 2 + 16, *q = realloc(tv->ev, c * sizeof *q);
        if (!q)
            return DS_ERR_NOMEM;
        tv->ev = q;
        tv->capev = c;
    }
    if (nshort > tv->capshortl) {
        size_t c = nshort + nshort / 2 + 16, *q = realloc(tv->shortl, c * sizeof *q);
        if (!q)
            return DS_ERR_NOMEM;
        tv->shortl = q;
        tv->capshortl = c;
    }
    return DS_OK;
}

static int cmp_u64(const void *a, const void *b) {
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

static int cmp_size(const void *a, const void *b) {
    size_t x = *(const size_t *)a, y = *(const size_t *)b;
    return x < y ? -1 : x > y;
}

/* Weights and offset of short-list entry e from its link's current stencil; the m = 0 list. */
static void refresh_entries(ds__tv *tv, ds__pairs *pp) {
    for (size_t e = 0; e < pp->nshort; e++)
        ds__short_stencil(pp, e, tv->cur[tv->elink[e]], 1.0);
    ds__short_zeros(pp);
}

/* The sorted keys (receiver, source) of the short list as one pass of ds__short_rebuild: each
 * entry's link into elink (entry e is key e: the keys are in the list's order). */
static void short_pass(const void *ctx, ds__short_sink *sink) {
    const ds__tv *tv = ctx;
    const uint64_t n = tv->n;
    for (size_t e = 0; e < tv->nkeys; e++) {
        uint64_t key = tv->ekey[e];
        uint32_t recv = (uint32_t)(key / n), src = (uint32_t)(key % n);
        uint32_t lo = recv < src ? recv : src, hi = recv < src ? src : recv;
        size_t q = tv->row_start[lo] + (hi - lo - 1);
        if (!tv->sym && recv < src)
            q += tv->npairs; /* direction j <- i of pair (j, i): s_t */
        tv->elink[e] = q;
        ds__short_add(sink, recv, src, tv->cur[q], 1.0);
    }
}

/* pp's short list: the listed short links not excluded, and the excluded ones, as directed
 * entries sorted by (receiver, source). Capacity reserved by the caller. */
static void build_entries(ds__tv *tv, ds__pairs *pp) {
    size_t m = 0, keep = 0;
    for (size_t x = 0; x < tv->nshortl; x++) { /* compaction: drop links no longer short */
        size_t q = tv->shortl[x];
        if (tv->flag[q] & F_SHORT)
            tv->shortl[keep++] = q;
        else
            tv->flag[q] &= (unsigned char)~F_LISTED;
    }
    tv->nshortl = keep;
    const uint64_t n = tv->n;
    for (int pass = 0; pass < 2; pass++) {
        size_t cnt = pass ? tv->nev : tv->nshortl;
        for (size_t x = 0; x < cnt; x++) {
            size_t q = pass ? tv->ev[x] : tv->shortl[x];
            if ((tv->flag[q] & F_EXCL) != (pass ? F_EXCL : 0))
                continue; /* an excluded short link is listed once, from ev */
            ends e = link_ends(tv, q);
            tv->ekey[m++] = (uint64_t)e.recv * n + e.src; /* the link follows from the key */
            if (tv->sym)
                tv->ekey[m++] = (uint64_t)e.src * n + e.recv;
        }
    }
    qsort(tv->ekey, m, sizeof *tv->ekey, cmp_u64);
    tv->nkeys = m;
    ds__short_rebuild(pp, tv->fill, short_pass, tv);
}

/* Every link's state for step k from the seed alone (the first block, and after a restart). */
static ds_status full_sync(ds__tv *tv, ds__pairs *pp, uint64_t k, int threads) {
    const uint64_t kb = k - k % DS__BLOCK, end = kb + DS__BLOCK;
    const size_t nl = tv->nlinks;
#ifdef _OPENMP
    int nt = threads > 0 ? threads : omp_get_max_threads();
#else
    (void)threads;
#endif
    /* A quantile or two per link: in parallel, each link on its own. */
#pragma omp parallel for schedule(dynamic, 256) num_threads(nt) if (nt > 1 && nl > 1024)
    for (size_t q = 0; q < nl; q++) {
        ends e = link_ends(tv, q);
        double s = stencil_at(tv, &e, kb);
        next_event(tv, &e, kb, &tv->next[q], &tv->nexts[q]);
        unsigned char f = tv->next[q] < end ? F_EXCL | F_EVENT : tv->next[q] == end ? F_EVENT : 0;
        set_kernel_stencil(tv, pp, q, f & F_EXCL ? 0.0 : s);
        tv->cur[q] = s;
        while (tv->next[q] <= k) { /* a restart inside the block: its past events */
            tv->cur[q] = tv->nexts[q];
            next_event(tv, &e, tv->next[q], &tv->next[q], &tv->nexts[q]);
        }
        tv->flag[q] = (unsigned char)(f | ((int32_t)tv->cur[q] < DS__BLOCK ? F_SHORT : 0));
    }
    size_t nshort = 0, nev = 0, nexcl = 0;
    for (size_t q = 0; q < nl; q++) {
        nshort += (tv->flag[q] & F_SHORT) != 0;
        nev += (tv->flag[q] & F_EVENT) != 0;
        nexcl += (tv->flag[q] & F_EXCL) != 0;
    }
    if (reserve(tv, pp, nshort + nexcl, nev, nshort + nev) != DS_OK)
        return DS_ERR_NOMEM;
    for (size_t b = 0; b < NB; b++)
        tv->bhead[b] = NONE;
    tv->nshortl = tv->nev = 0;
    for (size_t q = 0; q < nl; q++) {
        if (tv->flag[q] & F_SHORT) {
            tv->flag[q] |= F_LISTED;
            tv->shortl[tv->nshortl++] = q;
        }
        if (tv->flag[q] & F_EVENT)
            tv->ev[tv->nev++] = q;
        if (tv->next[q] > end) /* else pushed when its last event of the block is applied */
            calendar_push(tv, q);
    }
    build_entries(tv, pp);
    tv->kb = kb;
    tv->synced = 1;
    return DS_OK;
}

/* The next block from the calendar: only the links with an event in it are touched. */
static ds_status next_block(ds__tv *tv, ds__pairs *pp, uint64_t kb) {
    const uint64_t end = kb + DS__BLOCK, blk = kb / DS__BLOCK;
    const size_t b = (size_t)(blk % NB);
    size_t due = 0;
    for (size_t q = tv->bhead[b]; q != NONE; q = tv->bnext[q])
        due += (tv->next[q] - 1) / DS__BLOCK == blk;
    if (reserve(tv, pp, tv->nshortl + due, due, tv->nshortl + due) != DS_OK)
        return DS_ERR_NOMEM;
    for (size_t x = 0; x < tv->nev; x++) { /* last block's event links back in the kernel */
        size_t q = tv->ev[x];
        tv->flag[q] &= (unsigned char)~(F_EXCL | F_EVENT);
        set_kernel_stencil(tv, pp, q, tv->cur[q]);
    }
    tv->nev = 0;
    size_t q = tv->bhead[b];
    tv->bhead[b] = NONE;
    while (q != NONE) {
        size_t nx = tv->bnext[q];
        if ((tv->next[q] - 1) / DS__BLOCK == blk)
            tv->ev[tv->nev++] = q;
        else
            calendar_push(tv, q);
        q = nx;
    }
    if (tv->nev > 1) /* ev may be NULL when no link ever switches */
        qsort(tv->ev, tv->nev, sizeof *tv->ev, cmp_size);
    for (size_t x = 0; x < tv->nev; x++) {
        size_t l = tv->ev[x];
        tv->flag[l] |= F_EVENT;
        if (tv->next[l] < end) {
            tv->flag[l] |= F_EXCL;
            set_kernel_stencil(tv, pp, l, 0.0);
        }
    }
    build_entries(tv, pp);
    tv->kb = kb;
    return DS_OK;
}

ds_status ds__tv_block(ds__tv *tv, ds__pairs *pp, uint64_t k, int threads, int *skip) {
    *skip = tv->mod != NULL;
    if (tv->mod)
        return DS_OK;
    const uint64_t kb = k - k % DS__BLOCK;
    if (tv->synced && k == kb && kb == tv->kb + DS__BLOCK)
        return next_block(tv, pp, kb);
    return full_sync(tv, pp, k, threads);
}

int ds__tv_initial_sum(ds__tv *tv, ds__pairs *pp, const double *hist, double *D, int threads) {
    if (!tv->mod)
        return 0;
    memset(pp->block, 0, pp->npad * 2 * DS__BLOCK * sizeof *pp->block);
    memset(D, 0, pp->n * 2 * sizeof *D);
    ds__mod_sum(tv->mod, pp, hist, 0, 0, D, threads);
    return 1;
}

void ds__tv_step(ds__tv *tv, ds__pairs *pp, const double *hist, size_t head, uint64_t k, double *Dp,
                 int threads) {
    if (tv->mod)
        ds__mod_sum(tv->mod, pp, hist, head, k + 1, Dp, threads);
}

/* Term of one direction at the index in slot head (hh = hist + 2 head), as ds__pairs_short. */
static void term(const ds__pairs *pp, const double *hh, uint32_t src, double s, double t[2]) {
    int32_t m = (int32_t)s;
    double w[3];
    ds__lagrange3(s - (double)m, w);
    const double *h = hh + (size_t)src * 4 * pp->L + 2 * ((int64_t)pp->L - 2 - m);
    t[0] = (w[0] * h[0] + w[1] * h[2]) + w[2] * h[4];
    t[1] = (w[0] * h[1] + w[1] * h[3]) + w[2] * h[5];
}

void ds__tv_after(ds__tv *tv, ds__pairs *pp, const double *hist, size_t head, uint64_t k,
                  double *Dp) {
    if (tv->mod)
        return;
    const uint64_t e = k + 1, end = tv->kb + DS__BLOCK;
    const double *hh = hist + 2 * head;
    int changed = 0;
    for (size_t x = 0; x < tv->nev; x++) {
        size_t q = tv->ev[x];
        if (tv->next[q] > e)
            continue;
        ends en = link_ends(tv, q);
        double old = tv->cur[q], to[2], tn[2];
        while (tv->next[q] <= e) {
            tv->cur[q] = tv->nexts[q];
            next_event(tv, &en, tv->next[q], &tv->next[q], &tv->nexts[q]);
        }
        for (int dir = 0; dir < (tv->sym ? 2 : 1); dir++) {
            uint32_t recv = dir ? en.src : en.recv, src = dir ? en.recv : en.src;
            term(pp, hh, src, old, to);
            term(pp, hh, src, tv->cur[q], tn);
            Dp[2 * (size_t)recv] += tn[0] - to[0];
            Dp[2 * (size_t)recv + 1] += tn[1] - to[1];
        }
        update_short(tv, q);
        if (tv->next[q] > end)
            calendar_push(tv, q);
        changed = 1;
    }
    if (changed)
        refresh_entries(tv, pp);
}
