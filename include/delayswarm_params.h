/*
 * delayswarm_params.h - the one registry of the model's parameters: one row per field of
 * ds_params that the files store, and one row per parameter id (ds_param_id) that has no field
 * of its own. It is public because ds_params and ds_param_id are: the enum, ds_param_name, the
 * library's table of named fields (ds__param_fields, ds_param_info_get), the checkpoint's field
 * rows, the sweep signature's model rows and the command line's id -> option map
 * (cli_param_option) all expand this one list, and nothing else spells a parameter's name.
 * Included by delayswarm_model.h; the columns are expanded only inside the library and the CLI.
 *
 * Each row is X(TAG, ID, NAME, OPTION, FIELD, TYPE, JSON, KINDS, CKPT, SIG):
 *   TAG    ID: an id with no field of its own (T_END, DELAY_LAW, WINDOW, ...); IDF: a field
 *          that defines its id (n: DS_PARAM_N); FLD: a field whose checks report under an id
 *          defined by another row (window_t2: DS_PARAM_WINDOW). The enum expands the ID and IDF
 *          rows only, in row order; the field tables the IDF and FLD rows only, in row order,
 *          which is the order of the files (H5MD "parameters", JSON summary, checkpoint).
 *   ID     the id its checks report under: DS_PARAM_##ID.
 *   NAME   the one spelling, as its words in parentheses: (delay, min). The mechanical rule
 *          gives its forms: words joined by '-' for the id's name (ds_param_name, the prefix of
 *          ds_params_check's messages) and the option, by '_' for the files (H5MD attributes,
 *          JSON keys, CSV columns, the sweep signature) and the Python keyword. A word must not
 *          be a macro where the list is expanded (every word is lower case).
 *   OPTION ID and IDF rows: the command line's option of the id: "" for "--" and NAME's dashed
 *          form, NULL for none, or the option itself ("--agents"). Ignored on FLD rows.
 *   FIELD  the ds_params member (IDF and FLD rows; the checkpoint's row name is its spelling,
 *          "delay.mu"); TYPE DS__PT_##TYPE (src/model/internal.h): how it is stored and written.
 *   JSON   0, or the key that the JSON summary and the sweep signature write in place of
 *          NAME: "N" for n only, the spelling of every sweep's signature (hashed: another key
 *          would make each earlier sweep a different one), CSV columns and JSON summaries, which
 *          the paper's report reads. ds_param_info.key.
 *   KINDS  the delay laws a field belongs to (DS__LAW bits of ds_delay_kind; 0: every run).
 *   CKPT   CK(MAX): a row of the checkpoint's field table, MAX the largest integer value a file
 *          may hold (0 for a double); NO: not stored there.
 *   SIG    S(P): the sweep signature's fixed parameter DS_SWEEP_P_##P; NO: not signed there.
 * Unused columns are written _ (or 0, NO).
 *
 * A new parameter is one row here plus its check (src/model/params.c or its coupling's), its
 * default (ds_params_default) and, for the command line, its option row (cli/options_tables.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DELAYSWARM_PARAMS_H
#define DELAYSWARM_PARAMS_H

/* The forms of NAME: DS__PARAM_DASHED (delay, min) is "delay-min", DS__PARAM_UNDER (delay, min)
 * "delay_min" (one to three words). */
#define DS__PARAM_PICK(a, b, c, d, ...) d
#define DS__PARAM_DASH1(a) #a
#define DS__PARAM_DASH2(a, b) #a "-" #b
#define DS__PARAM_DASH3(a, b, c) #a "-" #b "-" #c
#define DS__PARAM_UNDER1(a) #a
#define DS__PARAM_UNDER2(a, b) #a "_" #b
#define DS__PARAM_UNDER3(a, b, c) #a "_" #b "_" #c
#define DS__PARAM_IDENT1(a) a
#define DS__PARAM_IDENT2(a, b) a##_##b
#define DS__PARAM_IDENT3(a, b, c) a##_##b##_##c
/* DS__PARAM_IDENT (delay, min) is the identifier delay_min (a member name, CLI_PARAM). */
#define DS__PARAM_IDENT(...)                                                                       \
    DS__PARAM_PICK(__VA_ARGS__, DS__PARAM_IDENT3, DS__PARAM_IDENT2, DS__PARAM_IDENT1, _)           \
    (__VA_ARGS__)
#define DS__PARAM_DASHED(...)                                                                      \
    DS__PARAM_PICK(__VA_ARGS__, DS__PARAM_DASH3, DS__PARAM_DASH2, DS__PARAM_DASH1, _)(__VA_ARGS__)
#define DS__PARAM_UNDER(...)                                                                       \
    DS__PARAM_PICK(__VA_ARGS__, DS__PARAM_UNDER3, DS__PARAM_UNDER2, DS__PARAM_UNDER1, _)           \
    (__VA_ARGS__)

/* The law bits of KINDS (ds_param_info.kinds). */
#define DS__LAW(kind) (1u << (kind))
#define DS__LAW_GAUSS DS__LAW(DS_DELAY_TRUNC_GAUSS)
#define DS__LAW_SHIFTED                                                                            \
    (DS__LAW(DS_DELAY_GAMMA) | DS__LAW(DS_DELAY_LOGNORMAL) | DS__LAW(DS_DELAY_EXPONENTIAL))
#define DS__LAW_GF (DS__LAW_GAUSS | DS__LAW(DS_DELAY_FIXED))
#define DS__LAW_GM (DS__LAW_GAUSS | DS__LAW(DS_DELAY_MIXTURE))
#define DS__LAW_U DS__LAW(DS_DELAY_UNIFORM)
#define DS__LAW_G DS__LAW(DS_DELAY_GAMMA)
#define DS__LAW_L DS__LAW(DS_DELAY_LOGNORMAL)
#define DS__LAW_E DS__LAW(DS_DELAY_EXPONENTIAL)
#define DS__LAW_M DS__LAW(DS_DELAY_MIXTURE)

/* clang-format off */
#define DS_PARAM_REGISTRY(X)                                                                       \
  /* TAG  ID                NAME                 OPTION           FIELD             TYPE        JSON      KINDS            CKPT                       SIG */ \
    X(ID,  NONE,            (parameters),        NULL,            _,                _,          0,        0,               NO,                        NO)  \
    X(IDF, N,               (n),                 "--agents",      n,                SIZE,       "N",      0,               CK(UINT32_MAX),            S(AGENTS)) \
    X(IDF, A,               (a),                 "--coupling",    a,                F64,        0,        0,               CK(0),                     S(COUPLING)) \
    X(IDF, DELAY_KIND,      (delay, kind),       "--delay-law",   delay.kind,       DELAY_KIND, 0,        0,               CK(DS_DELAY_KIND_COUNT - 1), NO) \
    X(IDF, MU,              (mu),                "",              delay.mu,         F64,        0,        DS__LAW_GF,      CK(0),                     S(MU)) \
    X(IDF, SIGMA,           (sigma),             "",              delay.sigma,      F64,        0,        DS__LAW_GAUSS,   CK(0),                     S(SIGMA)) \
    X(IDF, DELAY_MIN,       (delay, min),        "",              delay.lower,      F64,        0,        DS__LAW_GM,      CK(0),                     S(DELAY_MIN)) \
    X(IDF, DELAY_MAX,       (delay, max),        "",              delay.upper,      F64,        0,        DS__LAW_GM,      CK(0),                     S(DELAY_MAX)) \
    X(ID,  DELAY_LAW,       (delay, law),        "",              _,                _,          0,        0,               NO,                        NO)  \
    X(FLD, DELAY_LAW,       (lo),                _,               delay.lo,         F64,        0,        DS__LAW_U,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (hi),                _,               delay.hi,         F64,        0,        DS__LAW_U,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (shape),             _,               delay.shape,      F64,        0,        DS__LAW_G,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (scale),             _,               delay.scale,      F64,        0,        DS__LAW_G,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (m),                 _,               delay.m,          F64,        0,        DS__LAW_L,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (s),                 _,               delay.s,          F64,        0,        DS__LAW_L,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (mean),              _,               delay.mean,       F64,        0,        DS__LAW_E,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (shift),             _,               delay.shift,      F64,        0,        DS__LAW_SHIFTED, CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (w),                 _,               delay.w,          F64,        0,        DS__LAW_M,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (mu1),               _,               delay.mu1,        F64,        0,        DS__LAW_M,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (sigma1),            _,               delay.sigma1,     F64,        0,        DS__LAW_M,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (mu2),               _,               delay.mu2,        F64,        0,        DS__LAW_M,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (sigma2),            _,               delay.sigma2,     F64,        0,        DS__LAW_M,       CK(0),                     NO)  \
    X(FLD, DELAY_LAW,       (nsamples),          _,               delay.nsamples,   SIZE,       0,        DS__LAW(DS_DELAY_EMPIRICAL), CK(1000000000ull), NO) \
    X(ID,  DELAY_MATRIX,    (delays),            "",              _,                _,          0,        0,               NO,                        NO)  \
    X(FLD, DELAY_MATRIX,    (allow, asymmetric), _,               allow_asymmetric, INT,        0,        0,               CK(1),                     NO)  \
    X(IDF, ASYMMETRIC_DRAWS, (asymmetric, draws), "--delay-draws", asymmetric_draws, INT,       0,        0,               CK(2),                     NO)  \
    X(ID,  INITIAL,         (initial),           "",              _,                _,          0,        0,               NO,                        NO)  \
    X(IDF, ALPHA,           (alpha),             "",              alpha,            F64,        0,        0,               CK(0),                     NO)  \
    X(IDF, BETA,            (beta),              "",              beta,             F64,        0,        0,               CK(0),                     NO)  \
    X(IDF, REPULSION,       (repulsion),         "",              repulsion,        F64,        0,        0,               CK(0),                     NO)  \
    X(IDF, REPULSION_LENGTH, (repulsion, length), "",             repulsion_length, F64,        0,        0,               CK(0),                     NO)  \
    X(FLD, REPULSION,       (repulsion, delayed), _,              repulsion_delayed, INT,       0,        0,               CK(1),                     NO)  \
    X(IDF, GRAPH,           (graph),             "",              graph,            GRAPH,      0,        0,               CK(DS_GRAPH_KIND_COUNT - 1), NO) \
    X(FLD, GRAPH,           (graph, p),          _,               graph_p,          F64,        0,        0,               CK(0),                     NO)  \
    X(FLD, GRAPH,           (graph, k),          _,               graph_k,          SIZE,       0,        0,               CK(UINT32_MAX),            NO)  \
    X(FLD, GRAPH,           (graph, beta),       _,               graph_beta,       F64,        0,        0,               CK(0),                     NO)  \
    X(FLD, GRAPH,           (graph, seed),       _,               graph_seed,       U64,        0,        0,               CK(UINT64_MAX),            NO)  \
    X(IDF, NORMALIZE,       (normalize),         "",              normalize,        NORMALIZE,  0,        0,               CK(DS_NORMALIZE_DEGREE),   NO)  \
    X(IDF, SWITCH_RATE,     (switch, rate),      "",              switch_rate,      F64,        0,        0,               CK(0),                     NO)  \
    X(ID,  MODULATION,      (modulation),        "",              _,                _,          0,        0,               NO,                        NO)  \
    X(FLD, MODULATION,      (modulation, eps),   _,               modulation_eps,   F64,        0,        0,               CK(0),                     NO)  \
    X(FLD, MODULATION,      (modulation, omega), _,               modulation_omega, F64,        0,        0,               CK(0),                     NO)  \
    X(IDF, NOISE,           (noise),             "",              noise,            F64,        0,        0,               CK(0),                     NO)  \
    X(FLD, NOISE,           (noise, kind),       _,               noise_kind,       NOISE_KIND, 0,        0,               CK(DS_NOISE_HEADING),      NO)  \
    X(FLD, NOISE,           (noise, seed),       _,               noise_seed,       U64,        0,        0,               CK(UINT64_MAX),            NO)  \
    X(IDF, SIGNAL_SPEED,    (signal, speed),     "",              signal_speed,     F64,        0,        0,               CK(0),                     NO)  \
    X(FLD, SIGNAL_SPEED,    (signal, explicit),  _,               signal_explicit,  INT,        0,        0,               CK(1),                     NO)  \
    X(IDF, SIGNAL_RANGE,    (signal, range),     "",              signal_range,     F64,        0,        0,               CK(0),                     NO)  \
    X(IDF, DT,              (dt),                "",              dt,               F64,        0,        0,               CK(0),                     S(DT)) \
    X(FLD, NONE,            (seed),              _,               seed,             U64,        0,        0,               CK(UINT64_MAX),            S(SEED)) \
    X(FLD, NONE,            (delay, seed),       _,               delay_seed,       U64,        0,        0,               CK(UINT64_MAX),            S(DELAY_SEED)) \
    X(IDF, BOX,             (box),               "",              box,              F64,        0,        0,               CK(0),                     S(BOX)) \
    X(IDF, INITIAL_VELOCITY, (initial, velocity), "",             initial_velocity, VELOCITY,   0,        0,               CK(DS_VELOCITY_UNIFORM),   NO)  \
    X(IDF, HISTORY,         (history),           "",              history,          HISTORY,    0,        0,               CK(DS_HISTORY_ZERO),       NO)  \
    X(ID,  WINDOW,          (window),            "",              _,                _,          0,        0,               NO,                        NO)  \
    X(FLD, WINDOW,          (window, t1),        _,               window_t1,        F64,        0,        0,               CK(0),                     S(WINDOW_T1)) \
    X(FLD, WINDOW,          (window, t2),        _,               window_t2,        F64,        0,        0,               CK(0),                     S(WINDOW_T2)) \
    X(ID,  T_END,           (t, end),            "",              _,                _,          0,        0,               NO,                        S(T_END)) \
    X(IDF, THREADS,         (threads),           "",              threads,          INT,        0,        0,               CK(DS_MAX_THREADS),        NO)  \
    X(FLD, NONE,            (max, memory),       _,               max_memory,       SIZE,       0,        0,               NO,                        NO)  \
    X(IDF, STENCILS,        (stencils),          "",              stencils,         STENCILS,   0,        0,               NO,                        NO)  \
    X(ID,  RING_FRACTION,   (ring, fraction),    "",              _,                _,          0,        0,               NO,                        S(RING_FRACTION)) \
    X(ID,  SPEED_TOL,       (speed, tol),        "",              _,                _,          0,        0,               NO,                        S(SPEED_TOL)) \
    X(ID,  ALIGNMENT,       (alignment),         "",              _,                _,          0,        0,               NO,                        S(ALIGNMENT))
/* clang-format on */

/* Expansion helpers. The TAG column: DS__PARAM_ID_##TAG(x) is x on the rows that define an id
 * (ID, IDF) and nothing on the others; DS__PARAM_FIELD_##TAG(x) is x on the field rows (IDF,
 * FLD). The CKPT and SIG columns: DS__PARAM_CK_##CKPT is "1, MAX" or "0, 0", DS__PARAM_SIG_##SIG
 * "1, P" or "0, NONE" (a flag to paste on, then the value; forward through one more macro so
 * that the comma separates arguments). */
#define DS__PARAM_ID_ID(...) __VA_ARGS__
#define DS__PARAM_ID_IDF(...) __VA_ARGS__
#define DS__PARAM_ID_FLD(...)
#define DS__PARAM_FIELD_ID(...)
#define DS__PARAM_FIELD_IDF(...) __VA_ARGS__
#define DS__PARAM_FIELD_FLD(...) __VA_ARGS__
#define DS__PARAM_CK_CK(max) 1, max
#define DS__PARAM_CK_NO 0, 0
#define DS__PARAM_SIG_S(p) 1, p
#define DS__PARAM_SIG_NO 0, NONE

#endif /* DELAYSWARM_PARAMS_H */
