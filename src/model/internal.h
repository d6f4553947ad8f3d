/*
 * internal.h - declarations shared between the library's translation units.
 *
 * Everything here has hidden visibility (the library is built with -fvisibility=hidden and only
 * DS_API symbols are exported); internal names carry the ds__ prefix so that a symbol's origin is
 * clear in a debugger. Tests link the static library and may call these directly.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_INTERNAL_H
#define DS_INTERNAL_H

#include "delayswarm.h"

#include <stdint.h>
#include <stddef.h>

/* ---------------------------------------------------------------- counter-based RNG */

/* Stream tags: different uses of one seed never share Philox keys. SWITCH: the delay switching
 * events and their new delays, MODULATION: the modulation phases (switching.c, modulation.c). */
enum {
    DS__TAG_INITIAL = 0x49430001u,
    DS__TAG_DELAY = 0x444c0001u,
    DS__TAG_NOISE = 0x4e5a0001u,
    DS__TAG_GRAPH = 0x47520001u /* the random communication graphs (graph.c) */
};
enum { DS__TAG_SWITCH = 0x53570001u, DS__TAG_MODULATION = 0x4d440001u };
/* LYAPUNOV: the tangent copies' initial vectors (lyapunov.c). */
enum { DS__TAG_LYAPUNOV = 0x4c590001u };

/* Four 32-bit words of Philox4x32-10 for counter (c0, c1, c2, c3) under (seed, tag). */
void ds__philox(uint64_t seed, uint32_t tag, const uint32_t ctr[4], uint32_t out[4]);
/* Two uniforms in the open interval (0, 1) with 53 random bits each. */
void ds__uniform2(uint64_t seed, uint32_t tag, const uint32_t ctr[4], double u[2]);
/* u[q] = ds__uniform2(seed, tag, base + q step)[0] for q < n, bit for bit on every instruction
 * set (ds__cpu_isa), several counters at a time: the draws of a row of pairs. */
void ds__uniform0_run(uint64_t seed, uint32_t tag, const uint32_t base[4], const uint32_t step[4],
                      size_t n, double *u);

/* ---------------------------------------------------------------- normal distribution */

double ds__norm_sf(double x); /* 1 - Phi(x), accurate in the upper tail (normal.c) */
double ds__norm_pdf(double x);
double ds__norm_isf(double p); /* x with 1 - Phi(x) = p, p in (0, 1) */

/* ---------------------------------------------------------------- delay laws */

/* The largest delay among `draws` independent draws from d, with high probability (a quantile
 * near 1 for unbounded laws, the support's end for bounded ones): sizes the memory estimate;
 * the run itself keeps the sample's largest delay. */
double ds__delay_upper_bound(const ds_delay_dist *d, double draws);

/* The samplers' delay at the uniform u in (0, 1), bit for bit the static draws' mapping (the law's
 * draw where it has one: the mixture by composition, the gamma by its interpolated quantile; else
 * its quantile): what the switching delays redraw at an event's uniform (NaN outside (0, 1)).
 * ds__delay_draw_max: the largest value it takes for u <= 1 - 2^-53 (the uniforms' largest),
 * at least the quantile there (the mixture: its components' largest, which the composition
 * reaches just below u = w or at u -> 1). */
double ds__delay_draw(const ds_delay_dist *d, double u);
double ds__delay_draw_max(const ds_delay_dist *d);

/* A row of links' delays, bit for bit the samplers' (several draws at a time, the law's quantile
 * formed once per row): tau[k] = ds_delay_dist_sample_pair(d, seed, i0 + k, j), or with directed
 * ds_delay_dist_sample_directed(d, seed, i0 + k, j), or with directed and transposed
 * ds_delay_dist_sample_directed(d, seed, j, i0 + k), for k < n. */
void ds__delay_row(const ds_delay_dist *d, uint64_t seed, int directed, int transposed, size_t j,
                   size_t i0, size_t n, double *tau);

/* ---------------------------------------------------------------- the parameter table */

/* How a ds_params field is stored: a number, or an enum stored as its name. */
typedef enum {
    DS__PT_F64,
    DS__PT_U64,
    DS__PT_SIZE,
    DS__PT_INT,
    DS__PT_DELAY_KIND, /* ds_delay_kind_name */
    DS__PT_HISTORY,    /* ds_history_kind_name */
    DS__PT_GRAPH,      /* ds_graph_kind_name */
    DS__PT_NORMALIZE,  /* ds_normalize_name */
    DS__PT_NOISE_KIND, /* ds_noise_kind_name */
    DS__PT_VELOCITY,   /* ds_initial_velocity_name */
    DS__PT_STENCILS    /* ds_stencils_name */
} ds__ptype;

typedef struct {
    const char *name; /* H5MD parameters attribute, and the JSON key unless json says otherwise */
    const char *json; /* the JSON key where it differs (the summary's older names); NULL: name */
    ds__ptype type;
    size_t off;     /* in ds_params */
    unsigned kinds; /* bit k: a parameter of ds_delay_kind k only; 0: of every run */
} ds__param_field;

/* Every resolved parameter of a run, in file order (src/model/param_table.c). */
extern const ds__param_field ds__param_fields[];
extern const size_t ds__nparam_fields;
/* The JSON (and sweep signature) name of the row at offset off in ds_params; NULL if none. */
const char *ds__param_key(size_t off);
/* Whether row f belongs to the run of p (its law's parameters only). */
int ds__param_applies(const ds__param_field *f, const ds_params *p);
/* An enum row's value as its name (ds_delay_kind_name, ...); NULL for a numeric row. */
const char *ds__param_text(const ds__param_field *f, const ds_params *p);
/* A numeric row's value as a double (u64 seeds above 2^53 lose bits: use the type). */
double ds__param_number(const ds__param_field *f, const ds_params *p);

/* ---------------------------------------------------------------- teams over chunks */

/* Threads of a team over nc chunks for `threads` (0: OpenMP's default), at least 1, at most nc
 * (chunks.c). */
size_t ds__chunks_team(size_t nc, int threads);
/* Chunk c of a sum, run by thread t (0 .. team - 1, for per-thread buffers) of the team. */
typedef void ds__chunk_fn(void *ctx, size_t c, int t);
/* Outputs [i0, i1) of a fold of the chunks' partial sums (each output in chunk order). */
typedef void ds__fold_fn(void *ctx, size_t i0, size_t i1);
/* fn(ctx, c, t) for every c < nc on a team of ds__chunks_team(nc, threads) threads, the chunks
 * handed out one at a time in any order; one thread: in order, without an OpenMP region. */
void ds__chunks_run(size_t nc, int threads, ds__chunk_fn *fn, void *ctx);
/* ds__chunks_run, then in the same team, once every chunk is done, fold over shares of
 * [0, nfold) (NULL: none). */
void ds__chunks_run_fold(size_t nc, int threads, ds__chunk_fn *fn, ds__fold_fn *fold, size_t nfold,
                         void *ctx);
/* ds__chunks_run with after(ctx, c, t) run for the chunks in increasing c, one at a time, each
 * once its fn is done (a fold streamed in chunk order). */
void ds__chunks_run_ordered(size_t nc, int threads, ds__chunk_fn *fn, ds__chunk_fn *after,
                            void *ctx);

/* ---------------------------------------------------------------- pair stencils and pair sum */

/*
 * The history of agent j is a ring of L slots of (x, y), stored twice (slots s and s + L hold the
 * same value), so consecutive slots never wrap. Index k of the step grid lives in slot k mod L.
 * A delay tau = (m + f) dt with m = floor(tau/dt) and f in [0, 1) is interpolated through the
 * indices k-m-2, k-m-1, k-m (nodes -2, -1, 0 relative to k-m), so the stencil of evaluation index
 * k starts at ring position head + off with head = k mod L and off = L - 2 - m.
 *
 * Time blocks. A pair with m >= DS__BLOCK ("long") reads, for the DS__BLOCK evaluation indices
 * e0 .. e0 + B - 1, only indices <= e0 + B - 1 - m < e0: its terms for a whole block are known
 * once index e0 - 1 is committed, and they are computed together, vectorised over the block's
 * time steps (one pair's stencil is the same at every step, so the B steps read B + 2
 * consecutive slots with the same three weights). The few "short" directed pairs (m < B) are
 * summed step by step from a list. L = floor(max tau/dt) + 3 + B, so a block can be recomputed
 * from the ring at any step inside it (restart from a checkpoint).
 *
 * Per pair only s = tau/dt is stored (8 bytes): m = (int32)s and f = s - m are recovered exactly
 * (s >= 0, so truncation is floor and the subtraction is exact), the same bits as storing them.
 */
#define DS__BLOCK 16

typedef struct {
    size_t n;      /* agents */
    size_t npad;   /* n rounded up to a multiple of 8 */
    size_t L;      /* ring slots */
    size_t npairs; /* n (n - 1) / 2 */
    double *s;     /* per pair (j < i, row j, i ascending): tau_ij / dt; zero padding either side */
    double *s_t;   /* tau_ji / dt when delays are asymmetric; NULL when symmetric */
    size_t *row_start; /* n + 1: first pair index of row j */
    size_t nchunks;    /* fixed by n alone, so sums are grouped identically for any thread count */
    size_t *chunk_row; /* nchunks + 1: rows [chunk_row[c], chunk_row[c + 1]) */
    double *partial;   /* npartial * npad * 2B when nchunks > 1: per chunk block sums */
    /* Buffers in partial: nchunks, or one per thread of the pair sum when the fold is streamed
     * (stream; ds__pairs_long says how), nchunks > DS__STREAM_FROM (large N: many chunks). */
    size_t npartial;
    unsigned char stream;
    double *block; /* npad * 2B, 64-byte aligned: block[2B i + 2t + c], the long pairs' sum
                      for receiver i at index e0 + t, component c */
    double *lanes; /* n * 2B, 64-byte aligned: row sums between column tiles */
    /* Short directed pairs (m < B), by receiver (short_start, n + 1), sources ascending. */
    size_t nshort;
    size_t *short_start;
    uint32_t *short_src;
    int64_t *short_off; /* doubled ring offset 2 (L - 2 - m) */
    double *short_w;    /* 3 per entry: Lagrange weights of nodes -2, -1, 0 */
    /* Those with m = 0, whose stencil reads index k itself (see swarm.c). */
    size_t nzero;
    uint32_t *zero_recv, *zero_src;
    double *zero_w; /* weight of node 0 */
    /* The short pairs again, as tiles for the vectorised per-step kernel: per block of 8
     * receivers (tile_start, npad / 8 + 1), sources ascending, one tile per (source, ring offset)
     * with the lanes (receivers) that read it; tile_w: 24 per tile, the 8 lanes' weights of nodes
     * -2, -1, 0 (zero in lanes not in tile_mask). NULL when the list serves (too few receivers per
     * tile, a graph, or stencils that change). */
    size_t ntiles;
    size_t *tile_start;
    uint32_t *tile_src;
    int64_t *tile_off; /* doubled ring offset 2 (L - 2 - m), as short_off */
    uint8_t *tile_mask;
    double *tile_w;
    /* Window tiles (short_tiles.c): the short pairs again when the receivers of a block differ in
     * delay step and the tiles above would not pay; NULL otherwise. */
    struct ds__wtiles *wtiles;
    /* Every pair has the same delay, symmetric: s[q] == fixed_s for all q. The sums then take the
     * O(N) path of pairs_fixed.c (equal up to rounding, not bit for bit). Set by ds__pairs_init;
     * whoever changes a stencil afterwards (switching, modulation) clears it. */
    int fixed;
    double fixed_s;
    /* Regenerated stencils (pairs_regen.c): s and s_t stay NULL, the kernels read a per-thread
     * buffer of a few rows at a time; NULL when the stencils are stored. */
    struct ds__regen *regen;
    /* Set only on the kernels' view of a later sub-range of a chunk's rows: add to acc as it is
     * (it holds the chunk's earlier rows) instead of zeroing it first. */
    unsigned char keep_acc;
    /* One run split across processes (ds_swarm_set_split, split.c): ds__pairs_long computes only
     * this process's chunks and the transport folds them into block; NULL in one process. */
    struct ds__split *split;
    /* Stored stencils held: rows [rows_lo, rows_hi), 0 and n but in a split creation
     * (ds__pairs_init_split), whose row_start then gives the held rows' places in s (the others'
     * entries are not used). */
    size_t rows_lo, rows_hi;
} ds__pairs;

/* The split of a run (split.c): the transport, this process's chunks, and their partial sums
 * (split_partial, (hi - lo) * npad * 2B doubles); status: the first failure of fn, reported by
 * the step. */
struct ds__split {
    ds_split_fn fn;
    void *ctx;
    ds_split_info info;
    double *partial;
    ds_status status;
};
/* Drops the split (one process again). */
void ds__split_release(ds__pairs *pp);

/* Quadratic Lagrange weights for nodes -2, -1, 0 at position -f. */
static inline void ds__lagrange3(double f, double w[3]) {
    w[0] = -0.5 * f * (1.0 - f);
    w[1] = f * (2.0 - f);
    w[2] = 0.5 * (1.0 - f) * (2.0 - f);
}

/* The short directed pairs' lists (short_pairs.c). A pass over a sum's short pairs (m < B)
 * calls ds__short_add for each, every receiver's sources ascending, the same pairs in the same
 * order on every pass. */
typedef struct ds__short_sink ds__short_sink;
typedef void ds__short_pass_fn(const void *ctx, ds__short_sink *sink);
/* Receiver recv hears source src through stencil s (s >= 0, (int32)s < B), its weights times a
 * (1: the Lagrange weights exactly). */
void ds__short_add(ds__short_sink *sink, size_t recv, size_t src, double s, double a);
/* pp's short and zero lists (pp->n, pp->L set) from two passes: one counts, one fills. */
ds_status ds__short_build(ds__pairs *pp, ds__short_pass_fn *pass, const void *ctx);
/* The same two passes into pp's arrays as they are (short_start of n + 1 entries, the entry and
 * zero arrays sized by the caller for every entry the passes give), fill (n entries) the
 * scratch: no allocation, so no failure. */
void ds__short_rebuild(ds__pairs *pp, size_t *fill, ds__short_pass_fn *pass, const void *ctx);
/* Entry e's doubled ring offset and weights (times a) from stencil s. */
void ds__short_stencil(ds__pairs *pp, size_t e, double s, double a);
/* The zero list from the short list (capacity already held), pp->nzero set. */
void ds__short_zeros(ds__pairs *pp);

/* Fills pp from a delay function; tau(ctx, i, j) is the delay with which i receives from j.
 * Sets pp->L = (largest delay in steps) + 3 + DS__BLOCK ring slots. Delays must be finite and >= 0.
 * tau is called from several OpenMP threads at once and must be safe for that (a pure function of
 * i, j). If rowsum is not NULL (n doubles), rowsum[j] = sum of tau(i, j) over i = j+1 .. n-1 in
 * that order, so a caller gets the delay mean without sampling again. */
ds_status ds__pairs_init(ds__pairs *pp, size_t n, double dt, int symmetric,
                         double (*tau)(const void *ctx, size_t i, size_t j), const void *ctx,
                         double *rowsum);
/* tau(ctx, i, j) for i in [i0, i0 + n) (transposed: tau(ctx, j, i)) into out[0 .. n): a row of
 * delays at once, bit for bit those of tau (ds__delay_row). */
typedef void ds__tau_row_fn(const void *ctx, size_t j, size_t i0, size_t n, int transposed,
                            double *out);
/* out[k] = tau(ctx, i0 + k, j) (transposed: tau(ctx, j, i0 + k)) for k < n, through tau_row
 * when it is not NULL (the same values, faster), else pair by pair. */
void ds__delays_row(double (*tau)(const void *ctx, size_t i, size_t j), ds__tau_row_fn *tau_row,
                    const void *ctx, size_t j, size_t i0, size_t n, int transposed, double *out);
/* The cancel callback of the ds_swarm_create_cb running in this thread ({NULL, NULL}: none), for
 * the set-up's long passes: read once before a parallel loop (its threads do not see it), then
 * ds__cancel_poll(&c, &stop) in each unit of work: nonzero once stop is set, by this or another
 * thread, when c.fn returned nonzero. */
typedef struct {
    ds_cancel_fn fn;
    void *ctx;
} ds__cancel;
ds__cancel ds__setup_cancel(void);
ds__cancel ds__setup_cancel_set(ds__cancel c); /* this thread's; returns the previous one */
int ds__cancel_poll(const ds__cancel *c, int *stop);
/* ds__pairs_init with the delays read along rows through tau_row (NULL: tau pair by pair): the
 * same stencils, faster, on `threads` OpenMP threads (<= 0: OpenMP's default; the stencils do not
 * depend on it). DS_ERR_INTERRUPTED when ds__setup_cancel's callback asks. */
ds_status ds__pairs_init_rows(ds__pairs *pp, size_t n, double dt, int symmetric,
                              double (*tau)(const void *ctx, size_t i, size_t j),
                              ds__tau_row_fn *tau_row, const void *ctx, double *rowsum,
                              int threads);
void ds__pairs_release(ds__pairs *pp);
/* Frees pp's arrays (stencils, rows, chunks, sums, short, zero and tile lists; pairs_layout.c),
 * not its regeneration or split, and sets them NULL. */
void ds__pairs_free_arrays(ds__pairs *pp);
/* The stencils or the short list will change after init (switching, modulation): drops the paths
 * that depend on them staying as built (the fixed delay, the short tiles). */
void ds__pairs_stencils_change(ds__pairs *pp);
/* malloc for the set-up's large arrays (the stencils, the history ring; pairs_layout.c), freed
 * with free, not zeroed: from 8 MB on 2 MB aligned and advised to be backed by transparent huge
 * pages (Linux, MADV_HUGEPAGE: 512 times fewer page faults at first touch, which cost a fifth
 * and more of the set-up's CPU time in 4 KB pages, docs/benchmarks.md), 64-byte aligned below.
 * NULL when out of memory. */
void *ds__alloc_huge(size_t bytes);
/* The chunks of rows for npairs pairs of npad receivers below the large-N rule (pairs_layout.c):
 * the number a graph's links (links.c) take. */
size_t ds__pairs_chunks_for(size_t npairs, size_t npad);
/* The number of chunks of rows ds__pairs_init uses for n agents (for memory estimates). */
size_t ds__pairs_nchunks(size_t n);
/* More chunks than this: the fold of their partial sums is streamed (pairs.c). */
#define DS__STREAM_FROM 8
/* Bytes of the chunks' partial sums of n agents on `threads` threads (0: OpenMP's default). */
double ds__pairs_partial_bytes(size_t n, int threads);
/* A streamed fold's buffers for `threads` threads from now on (nothing otherwise). */
ds_status ds__pairs_partial_reserve(ds__pairs *pp, int threads);
/* Tests: stream the fold of every pairs initialised from now on with more than one chunk (1), or
 * only where the rule says (0). */
void ds__pairs_force_stream(int on);

/* Long pairs' sums for the indices e0 .. e0 + B - 1 into pp->block; head0 = e0 mod L. Reads the
 * ring at indices <= e0 - 1 only. */
void ds__pairs_long(ds__pairs *pp, const double *hist, size_t head0, int threads);
/* out[2i..2i+1] += the short pairs' terms at the index in slot head: through the tiles on the
 * dispatched instruction-set path when there are tiles, else the list; the same bits either way
 * (per receiver sources ascending, each term (w0 h0 + w1 h1) + w2 h2 added to the running sum). */
void ds__pairs_short(const ds__pairs *pp, const double *hist, size_t head, double *out,
                     int threads);
/* The list path alone (tests compare the tiles with it). */
void ds__pairs_short_list(const ds__pairs *pp, const double *hist, size_t head, double *out,
                          int threads);
/* The tile kernels: receiver blocks [q0, q1) (8 receivers each) of out, hh = hist + 2 head. */
void ds__tiles_scalar(const ds__pairs *pp, const double *hh, size_t q0, size_t q1, double *out);
void ds__tiles_avx2(const ds__pairs *pp, const double *hh, size_t q0, size_t q1, double *out);
void ds__tiles_avx512(const ds__pairs *pp, const double *hh, size_t q0, size_t q1, double *out);
/* out[2i..2i+1] = sum_{j != i} r_j(t_k - tau_ij) at the index in slot head: the long block
 * starting there (its first step) plus the short terms, the same bits as the stepping sum. */
void ds__pairsum(ds__pairs *pp, const double *hist, size_t head, double *out, int threads);

/* Window tiles (short_tiles.c): built by ds__pairs_init when the tiles above are not (stored
 * stencils, at least 4 entries per tile; DS_ERR_NOMEM, else DS_OK with or without tiles); freed
 * (pp->wtiles NULL) by ds__wtiles_free; ds__wtiles_count gives their number (0: none). The per-step
 * sum through them, hh = hist + 2 head: 1 when done (the list's bits), 0 when the list must serve
 * (no window tiles, or the portable path). */
ds_status ds__wtiles_build(ds__pairs *pp);
void ds__wtiles_free(ds__pairs *pp);
size_t ds__wtiles_count(const ds__pairs *pp);
int ds__wtiles_short(const ds__pairs *pp, const double *hh, double *out, int threads);
/* The fixed-delay path (pp->fixed, pairs_fixed.c), called by ds__pairs_long and ds__pairs_short:
 * the block of the long common delay, or zeros when it is short; the short common delay's terms
 * added to out at the index in slot head (nothing when it is long). Serial, O(N B) per block. */
void ds__fixed_long(ds__pairs *pp, const double *hist, size_t head0);
void ds__fixed_short(const ds__pairs *pp, const double *hist, size_t head, double *out);

/* The plain reference: per pair, stencil from tau and modulo indexing of absolute index k. */
void ds__pairsum_ref(size_t n, const double *tau, double dt, const double *hist, size_t L,
                     uint64_t k, double *out);

/*
 * Instruction-set paths of the long-pair kernel. Every path performs the same floating-point
 * operations in the same order for every output (per receiver: rows j < i in increasing j, then
 * its own row's sum over i > j in increasing i; each pair's nodes added as s = fma(w2, h2,
 * fma(w1, h1, fma(w0, h0, s))); time steps are independent lanes), so all paths give identical
 * bits.
 */
enum { DS__ISA_SCALAR = 0, DS__ISA_AVX2 = 1, DS__ISA_AVX512 = 2, DS__ISA_COUNT = 3 };
/* The path of every kernel (cpu.c): the best this CPU supports (AVX2 and AVX-512F with FMA), or
 * the forced one. */
int ds__cpu_isa(void);
/* Tests and benchmarks: force a path (-1: automatic). Returns 0 if the CPU lacks it. */
int ds__cpu_force_isa(int isa);
int ds__cpu_isa_supported(int isa);
const char *ds__cpu_isa_name(int isa);
/* The fused Heun step's path (heun.c, no FMA needed): the best this CPU has, never forced. */
int ds__cpu_step_isa(void);
int ds__cpu_step_isa_supported(int isa);
/* One chunk of rows [r0, r1) into acc (npad * 2B, receiver-major, zeroed by the kernel unless
 * pp->keep_acc). Per receiver i the chunk's additions come in this order: rows j < i of the call
 * in increasing j, then (for r0 <= i < r1) its own row's sum; so rows [r0, r) followed by rows
 * [r, r1) with keep_acc set give the bits of one call for [r0, r1). */
typedef void ds__rows_fn(const ds__pairs *pp, const double *hist, size_t head0, size_t r0,
                         size_t r1, double *acc);
void ds__rows_scalar(const ds__pairs *pp, const double *hist, size_t head0, size_t r0, size_t r1,
                     double *acc);
void ds__rows_avx2(const ds__pairs *pp, const double *hist, size_t head0, size_t r0, size_t r1,
                   double *acc);
void ds__rows_avx512(const ds__pairs *pp, const double *hist, size_t head0, size_t r0, size_t r1,
                     double *acc);

/* ---------------------------------------------------------------- regenerated stencils */

/* ds__pairs_init without the stencil arrays (pairs_regen.c): one pass over the pairs for the
 * ring length, rowsum and the short-pair lists (the same lists, bit for bit), then buffers of a
 * few rows per thread (for up to `threads` threads, 0: OpenMP's default) from which every block
 * recomputes the stencils with tau, which must stay valid (and pure) while pp lives. */
typedef struct {
    int rank, size;
    ds_split_gather_fn gather;
    void *ctx;
} ds__scan_split;
/* With sc (size > 1; NULL: one process) the pass is split by rows across the processes and
 * merged through sc->gather, collective: the same lists, rowsum and ring length. */
/* Where the set-up's pass (ds__pairs_scan) draws the delays: tau (and tau_row, NULL: tau pair by
 * pair, the same values) with ctx, dt, symmetric; with stored stencils s (and s_t when not
 * symmetric) not NULL, the stencils of row j (i = j + 1 .. n - 1) go to s + at[j] onwards. */
typedef struct {
    double (*tau)(const void *ctx, size_t i, size_t j);
    ds__tau_row_fn *tau_row;
    const void *ctx;
    double dt;
    int symmetric;
    double *s, *s_t;
    const size_t *at;
} ds__scan_src;
/* The pass over the pairs of pp (pp->n set; pairs_scan.c): one draw per pair and direction on
 * `threads` threads; sets pp->L (largest stencil + 3 + B), pp->fixed and fixed_s (one delay for
 * every symmetric pair) and the short lists (those of a serial pass in row order), rowsum[j]
 * (NULL: none) the row's delays added in order, and stores the stencils where src says. With sc
 * (size > 1) only rows [r0, r1) are drawn here, the rest comes from the other processes through
 * sc->gather (collective; the processes' rows contiguous in rank order): the same results. Errors:
 * DS_ERR_INVALID (a NaN, negative or too long delay), DS_ERR_NOMEM, DS_ERR_INTERRUPTED (the
 * set-up's cancel callback, in any process), the gather's status. */
ds_status ds__pairs_scan(ds__pairs *pp, const ds__scan_src *src, size_t r0, size_t r1,
                         const ds__scan_split *sc, double *rowsum, int threads);
/* ds__pairs_init_rows as process sc->rank of sc->size (sc NULL or size 1: one process, the
 * same), collective: the stencils drawn and stored only for the rows of this process's chunks
 * (ds_split_first_chunk), pp->rows_lo .. rows_hi, the rest of the pass (ring length, short
 * lists, row sums) merged from every process through sc->gather. The same pp otherwise. */
ds_status ds__pairs_init_split(ds__pairs *pp, size_t n, double dt, int symmetric,
                               double (*tau)(const void *ctx, size_t i, size_t j),
                               ds__tau_row_fn *tau_row, const void *ctx, double *rowsum,
                               int threads, const ds__scan_split *sc);
/* The rows [*r0, *r1) of chunks [lo, hi) of n agents (ds__pairs_nchunks(n) chunks; pairs_layout.c),
 * as ds__pairs_init's chunk_row: for the memory estimate of a split process. */
void ds__pairs_chunk_rows(size_t n, size_t lo, size_t hi, size_t *r0, size_t *r1);
/* tau_row (NULL: tau pair by pair) gives the same delays as tau, faster. */
ds_status ds__pairs_init_regen(ds__pairs *pp, size_t n, double dt, int symmetric,
                               double (*tau)(const void *ctx, size_t i, size_t j),
                               ds__tau_row_fn *tau_row, const void *ctx, double *rowsum,
                               int threads, const ds__scan_split *sc);
/* The block buffers, chunks and partial sums of pp->n agents (pp->npairs, row_start set), as
 * ds__pairs_init sets them (pairs_layout.c). */
ds_status ds__pairs_sums_init(ds__pairs *pp);
/* Chunk rows [r0, r1) through `rows`, regenerating them into buffer b a few rows at a time. */
void ds__pairs_regen_rows(const ds__pairs *pp, ds__rows_fn *rows, int b, const double *hist,
                          size_t head0, size_t r0, size_t r1, double *acc);
/* Buffers for the pair sum on `threads` threads (0: OpenMP's default) from now on; nothing
 * with stored stencils. */
ds_status ds__pairs_regen_reserve(ds__pairs *pp, int threads);
/* How many threads' buffers pp's regeneration holds (the pair sum uses at most that many). */
int ds__pairs_regen_buffers(const ds__pairs *pp);
void ds__pairs_regen_free(struct ds__regen *g);
/* Tests: rows per sub-range for the pairs initialised from now on (0: automatic, 8 MB). */
void ds__pairs_regen_force_rows(size_t rows);
/* Bytes ds__pairs_init_regen allocates beyond ds__pairs_init's sums, for the estimate. */
double ds__pairs_regen_bytes(size_t n, int symmetric, int threads);

/* Formats a one-line reason into msg (if msg and len), returns st: `return ds__say(msg, len,
 * DS_ERR_FORMAT, "line %zu: ...", line);` */
ds_status ds__say(char *msg, size_t len, ds_status st, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

#endif /* DS_INTERNAL_H */
