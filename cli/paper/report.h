/*
 * report.h - the report page of `delayswarm paper`, built in three steps:
 *   1. cmd_paper.c plans the child commands (bifurcation, attractors, continue, sweep, movie) and
 *      runs them through childproc.h, each writing its result files into the output directory;
 *   2. report_read reads those files with proper readers (report_read.c, report_basins.c,
 *      report_transition.c, report_beyond.c) into a report_values: the sweep's results file with
 *      ds_results_read and ds_point_summaries, the CSVs by their header's column names
 *      (report_csv.c), and a real JSON parser (report_json.c) only for the two results that
 *      exist only as JSON (the ZFH points of bifurcation --json, the seeds and <dr> of
 *      attractors --json). Nothing is searched out of text;
 *   3. report_html.c renders report_values as index.html: its head and the table of verdicts,
 *      then every step's section (no computation beyond formatting and the verdicts'
 *      comparisons; HTML helpers in report_markup.c).
 * The steps' sections are one table (report_sections.c), a row per step id {name, read, html}:
 * report_read and report_sections_html walk it, so no reader or writer calls another.
 *
 * A value that could not be read is NAN (numbers), 0 (counts) or "" (states), and the page says
 * "not run" / "not measured" for it.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_REPORT_H
#define DS_CLI_REPORT_H

#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

/* ---------------------------------------------------------------- JSON (report_json.c) */

typedef enum { JSON_NULL, JSON_BOOL, JSON_NUMBER, JSON_STRING, JSON_ARRAY, JSON_OBJECT } json_type;

typedef struct json {
    json_type type;
    double num;         /* JSON_NUMBER; JSON_BOOL: 0 or 1 */
    char *str;          /* JSON_STRING */
    size_t n;           /* JSON_ARRAY / JSON_OBJECT: elements */
    struct json **item; /* elements */
    char **key;         /* JSON_OBJECT: their keys */
} json;

/* Parses one JSON document (RFC 8259; \u escapes outside ASCII become '?', nesting at most 64
 * deep); NULL on a syntax error (msg gets the offset) or when out of memory. */
json *json_parse(const char *text, char *msg, size_t msg_len);
void json_free(json *j);
/* The member `key` of an object, element i of an array; NULL when absent or of another type. */
const json *json_get(const json *obj, const char *key);
const json *json_at(const json *arr, size_t i);
/* The number (NAN when j is not a number), the string ("" when not a string). */
double json_num(const json *j);
const char *json_str(const json *j);

/* ---------------------------------------------------------------- values (report_read.c) */

#define REPORT_ZFH_SIGMAS 4  /* sigma = 0, 0.2, 0.4, 0.6: the bifurcation step's panels */
#define REPORT_MAX_STEPS 128 /* with --full's 50 steps of "What the stable solutions are" */
#define REPORT_BEYOND_EXPS                                                                         \
    8                          /* laws, graphs, laws on a graph, propulsion, repulsion, switching, \
                                  noise, signal speed */
#define REPORT_BEYOND_CURVES 4 /* curves per experiment at most */
#define REPORT_BEYOND_POINTS 64 /* points per curve at most */

typedef struct {
    const char *id;    /* file stem */
    const char *title; /* section heading */
    const char *what;  /* one sentence */
    char *cmdline;     /* as shown on the page (malloc'ed) */
    int rc;            /* exit code; -1: could not start */
    double seconds;
} report_step;

typedef struct {
    double sigma;
    int found;    /* the exact transform's status was "ok" */
    size_t count; /* ZFH points */
    double a, mu; /* the first (lower) point */
} report_zfh;

typedef struct {
    double sigma, p_ring, p_lo, p_hi;
} report_point;

typedef struct {
    int steps;      /* rows of the branch; 0: not run */
    int same;       /* every row in the state of the first */
    char state[32]; /* the first row's state */
    double last_sigma;
} report_branch;

/* One curve of "Beyond the paper": P(ring) with its interval, the mean <dr> and the mean
 * residence times in the ring and compact regimes per point. */
typedef struct {
    size_t n; /* 0: not run or unreadable */
    double x[REPORT_BEYOND_POINTS], p[REPORT_BEYOND_POINTS], lo[REPORT_BEYOND_POINTS],
        hi[REPORT_BEYOND_POINTS], dr[REPORT_BEYOND_POINTS];
    double res_ring[REPORT_BEYOND_POINTS], res_compact[REPORT_BEYOND_POINTS];
} report_curve;

/* The basins step: every start's own sigma_1/2 (report_basins.c). */
#define REPORT_BASINS_MAX 64
typedef struct {
    size_t n;                             /* starts read; 0: not run or unreadable */
    double sigma_half[REPORT_BASINS_MAX]; /* NaN: never crosses */
    uint64_t seed[REPORT_BASINS_MAX];     /* their seeds */
    double min, median, max;              /* over the finite values */
    size_t finite;                        /* starts that cross */
} report_basins;

/* The transition beyond one start (report_transition.c): per coupling (Fig. 2d) or per N
 * (Fig. 2e) where the basin stability crosses 1/2, and the rows of the conventions table. */
#define REPORT_CROSS_MAX 32
typedef struct {
    size_t n;                                                  /* groups read; 0: not run */
    double x[REPORT_CROSS_MAX];                                /* the coupling or N */
    double sigma_half[REPORT_CROSS_MAX], se[REPORT_CROSS_MAX]; /* NaN: no crossing */
    double p_min[REPORT_CROSS_MAX], p_max[REPORT_CROSS_MAX], sigma_max[REPORT_CROSS_MAX];
} report_crossings;

#define REPORT_CONVENTIONS 9
typedef struct {
    int read;               /* its per-IC CSV was read */
    size_t starts;          /* rows read */
    double seed1, seed1_se; /* seed 1's sigma_1/2 (-inf: the ring at every sigma, +inf: no
                               upward crossing otherwise) and its se */
    double median;          /* over the starts, ordered so (a start without a crossing is below
                               every crossing when all its runs end in the ring, else above) */
} report_convention;

/* "What the stable solutions are" (report_waves.c, report_waves_html.c): the rotating wave of
 * Fig. 2's delay realisations continued in sigma (one `wave --continue sigma --json` per
 * realisation) and the Lyapunov exponents of Fig. 2's runs (`simulate --lyapunov --json`). */
#define REPORT_WAVES_MAX 32    /* realisations continued */
#define REPORT_WAVE_POINTS 128 /* points kept per branch */
#define REPORT_LYAP_MAX 48     /* simulate --lyapunov runs */
#define REPORT_LYAP_K 8        /* exponents kept per run */
#define REPORT_CONT_POINTS 64  /* points of each of Fig. 2a's continuation curves */
typedef struct {
    int read;               /* its JSON was parsed */
    uint64_t seed;          /* the delay seed: Fig. 2's realisation r is r + 1 */
    char end[16], loss[16]; /* ds_wave_cont_end_name, ds_wave_loss_name ("none": stable at
                               every point with a spectrum) */
    double sigma_c;         /* where it stops being stable; NaN when loss is "none" */
    double checked_to;      /* the largest sigma with a spectrum (NaN: none) */
    size_t nfolds, nhopf;
    size_t n; /* points kept */
    double sigma[REPORT_WAVE_POINTS], dr[REPORT_WAVE_POINTS];
    int unstable[REPORT_WAVE_POINTS]; /* certified count, -1 where no spectrum */
} report_wave;
typedef struct {
    int read;
    uint64_t seed; /* delay seed */
    double sigma;
    char state[16]; /* simulate's classification over the exponents' window */
    int stayed;     /* the run never left the ring or compact regime it was in over the
                       window (ring_exits and compact_exits 0); -1: not in the JSON */
    size_t k;       /* exponents read (<= REPORT_LYAP_K) */
    double exp[REPORT_LYAP_K], se[REPORT_LYAP_K];
    double t1, t2; /* the window */
} report_lyap;
typedef struct {
    size_t nwaves, nlyap; /* planned (files looked for) */
    report_wave w[REPORT_WAVES_MAX];
    report_lyap l[REPORT_LYAP_MAX];
    size_t ncont[2]; /* Fig. 2a's continuation curves: rotating-up, ring-up */
    double cont_sigma[2][REPORT_CONT_POINTS], cont_dr[2][REPORT_CONT_POINTS];
} report_waves;

typedef struct {
    int full;
    double wall;
    report_step steps[REPORT_MAX_STEPS];
    size_t nsteps;
    report_zfh zfh[REPORT_ZFH_SIGMAS];
    double rot_seed, ring_seed, rot_dr, ring_dr; /* Fig. 1 */
    double ring_dr_se;    /* ring_dr's batch-means standard error from fig1_ring.h5 (NaN: none) */
    report_point *points; /* Fig. 2 per sigma, malloc'ed */
    size_t npoints;
    report_branch br_rot, br_ring; /* continuation branches rotating-up, ring-up */
    char movie_state[2][32];       /* the movie's panels (sigma = 0.1, 0.3) */
    double movie_dr[2];
    report_curve beyond[REPORT_BEYOND_EXPS][REPORT_BEYOND_CURVES]; /* "Beyond the paper" */
    report_basins basins;                                          /* Fig. 2c */
    report_crossings plane, sizes;                                 /* Fig. 2d, Fig. 2e */
    uint64_t paperlike_seed;                    /* the start of "Fig. 2 for a paper-like start" */
    report_convention conv[REPORT_CONVENTIONS]; /* "Conventions that move the transition" */
    report_waves waves;                         /* "What the stable solutions are" */
} report_values;

/* The file names of the steps' results inside the output directory. */
#define REPORT_BIFURCATION_JSON "bifurcation.json"
#define REPORT_ATTRACTORS_JSON "fig1.json"
#define REPORT_RING_H5 "fig1_ring.h5" /* the ring run of Fig. 1b, frames every 10 steps */
#define REPORT_CONTINUATION_CSV "continuation.csv"
#define REPORT_SWEEP_H5 "fig2.h5"
#define REPORT_MOVIE_CSV "movie.csv"
#define REPORT_FIG1_VIEW "fig1_view.html"  /* `view` of Fig. 1's two runs */
#define REPORT_BASINS_CSV "basins_ics.csv" /* sweep --per-ic-csv; the figures in basins/ */

/* Sets every measured value to "absent". */
void report_values_init(report_values *v);
void report_values_free(report_values *v);
/* Reads every result file present in dir into v, row by row of the sections' table
 * (report_sections.c; absent or unreadable files leave their values absent: the page then says
 * so). */
void report_read(const char *dir, report_values *v);

/* ---------------------------------------------------------------- CSV (report_csv.c) */

/* CSV helpers of the readers: splits a line (changed in place, line end cut) at commas into at
 * most max fields, returning their number; opens a CSV and finds the named columns in its header
 * line (col[k] = -1 when missing), NULL when it cannot be opened or has no header. */
#define REPORT_MAX_FIELDS 64
size_t report_csv_split(char *line, char **field, size_t max);
FILE *report_csv_open(const char *path, const char *const *names, size_t nnames, int *col);
/* The next whole line of f into line (cap bytes): 1, or 0 at the end of the file. A line that
 * does not fit (no line end within cap - 1 bytes) is read to its end and skipped, never split
 * into rows; one longer than REPORT_MAX_FILE bytes (/dev/zero under a child's output name) ends
 * the reading. slurp() refuses a file beyond REPORT_MAX_FILE bytes. */
#define REPORT_MAX_FILE ((long)64 << 20)
int report_csv_line(FILE *f, char *line, size_t cap);

/* ---------------------------------------------------------------- the steps' readers
 * (report_read.c) */

/* The parts, for tests: each reads one file. */
void report_read_zfh(const char *path, report_values *v);
void report_read_attractors(const char *path, report_values *v);
/* ring_dr_se from the ring run's <dr>(t) series (REPORT_RING_H5): the frames in the run's window
 * (its last fifth, the attractors' window) cut into REPORT_BATCHES consecutive batches, the
 * standard deviation of the batch means over sqrt(REPORT_BATCHES); left NaN when the file, its
 * series or enough frames (2 a batch) are missing. */
void report_read_ring_series(const char *path, report_values *v);
#define REPORT_BATCHES 10
void report_read_branch(const char *path, const char *branch, report_branch *b);
void report_read_sweep(const char *path, report_values *v);
void report_read_movie(const char *path, report_values *v);

/* ---------------------------------------------------------------- basins (report_basins.c) */

/* The starts' sigma_1/2 from the --per-ic-csv file (columns by name) into v->basins. */
void report_basins_read(const char *path, report_values *v);
/* Its paragraph under extension A's figure; the measured text and verdict of the transition row
 * for seed 1's crossing cross of Fig. 2b, bracketed by [lo, hi] (where the points' Wilson
 * intervals cross 1/2; hi NaN: none above); the basins' own row, a finding. */
void report_basins_html(FILE *f, const report_values *v);
void report_basins_verdict(const report_values *v, double cross, double lo, double hi, char *meas,
                           size_t mlen, char *verdict, size_t vlen);
void report_basins_finding(const report_values *v, char *meas, size_t mlen, char *finding,
                           size_t flen);

/* ---------------------------------------------------------------- transition (report_transition.c)
 */

#define REPORT_PLANE_CSV                                                                           \
    "plane_points.csv" /* the steps' points CSVs; figures in plane/, sizes/                        \
                        */
#define REPORT_SIZES_CSV "sizes_points.csv"
/* The conventions' sweeps, 0 .. n - 1 (0: the paper's); file names conv_ID_WHAT; the argument
 * vector as report_beyond_words (its per-IC CSV and results file at those paths). */
size_t report_conventions_count(void);
/* 0 for a row too costly for --quick (the page says "in --full only"). */
int report_conventions_planned(size_t k, int full);
void report_conventions_file(size_t k, const char *what, char *buf, size_t len);
size_t report_conventions_words(size_t k, int full, const char *ics, const char *output,
                                const char **words, size_t max);
void report_conventions_read(const char *dir, report_values *v);
void report_crossings_read(const char *path, const char *group, report_crossings *c);
/* The start whose sigma_1/2 in v->basins lies closest to the paper's 0.2 (1 when none
 * crosses). */
uint64_t report_paperlike_choose(const report_values *v);
/* The sections' figures and texts, the conventions' table with its commands. */
void report_plane_html(FILE *f, const report_values *v);
void report_sizes_html(FILE *f, const report_values *v);
void report_paperlike_html(FILE *f, const report_values *v);
void report_conventions_html(FILE *f, const report_values *v);

/* ---------------------------------------------------------------- beyond (report_beyond.c) */

/* The sweeps of the section "Beyond the paper", one per curve, numbered 0 .. n - 1. */
size_t report_beyond_nsweeps(void);
/* Sweep k's file name inside the output directory: beyond_ID_C_WHAT ("points.csv",
 * "results.h5"). */
void report_beyond_file(size_t k, const char *what, char *buf, size_t len);
/* Sweep k's argument vector (without the program name) into words (NULL-terminated when it
 * fits in max), with its points CSV and results file at those paths; returns its length. */
size_t report_beyond_words(size_t k, int full, const char *points, const char *output,
                           const char **words, size_t max);
/* Reads every sweep's points CSV present in dir into v->beyond (absent: the curve is empty). */
void report_beyond_read(const char *dir, report_values *v);
/* One figure per experiment, dir/beyond_ID.png, .svg and .pdf at a single column; 0, or -1 if one
 * could not be drawn. */
int report_beyond_figures(const char *dir, const report_values *v);
/* The section: per experiment its text, figure, P(ring) = 1/2 crossings and table. */
void report_beyond_html(FILE *f, const report_values *v);

/* ---------------------------------------------------------------- waves (report_waves*.c) */

/* The section's steps: k < report_waves_nwaves(full) continues realisation k (delay seed k + 1)
 * with `wave`, the others run `simulate --lyapunov`; each writes its JSON on stdout into
 * DIR/report_waves_file(k). agents is -N's word (the page: "50", Fig. 2's N; tests: fewer). */
size_t report_waves_nwaves(int full);
size_t report_waves_nsteps(int full);
void report_waves_file(size_t k, int full, char *buf, size_t len);
size_t report_waves_words(size_t k, int full, const char *agents, const char **words, size_t max);
/* Every planned JSON present in dir, and Fig. 2a's continuation curves (continuation.csv), into
 * v->waves; one JSON alone into *w or *l (for tests). */
void report_waves_read(const char *dir, report_values *v);
void report_wave_read(const char *path, report_wave *w);
void report_lyap_read(const char *path, report_lyap *l);

/* The verdict's numbers, computed from v->waves and Fig. 2's points (report_waves_html.c). */
typedef struct {
    size_t waves;  /* realisations whose continuation was read */
    size_t stable; /* certified stable at every point with a spectrum */
    size_t lost, fold, hopf, real, ceases, start; /* lost stability, and how */
    double sc_min, sc_median, sc_max;             /* sigma_c over the lost ones (NaN: none) */
    double checked_to;                            /* the smallest checked_to over the stable ones */
    size_t ring_runs;                             /* Lyapunov runs that ended in the ring */
    size_t ring_positive; /* of them, lambda_1 - 2 se above the neutral bound */
    size_t ring_stayed;   /* of them, runs that stayed in the ring over the whole window */
    double l1_max, l1_max_se, neutral;   /* the largest lambda_1 of a ring run, its se, and the
                                            neutral bound ln(t2/t1)/(t2 - t1) of its window */
    double ring_sigma_lo, ring_sigma_hi; /* sigma range of the ring runs */
    double sigma_half;     /* Fig. 2's P(ring) crossing of 1/2 (linear between points; NaN) */
    double first_ring;     /* smallest sigma with P(ring) > 0 (NaN: none) */
    double grid;           /* Fig. 2's sigma spacing */
    size_t stable_at_half; /* realisations whose wave is stable up to sigma_half + grid */
} report_waves_summary;
void report_waves_summarise(const report_values *v, report_waves_summary *s);
/* The verdict in words (HTML) into buf; "" when nothing was read. Its transition sentence says
 * "a change of basins between two stable states" or "the rotating wave losing stability" (or
 * "in part") as the numbers decide. */
void report_waves_verdict(const report_waves_summary *s, char *buf, size_t len);
/* The section's figure, dir/waves.png and .pdf (ds_plot_waves); 0, or -1 if it could not be
 * drawn. */
int report_waves_figure(const char *dir, const report_values *v);
/* The whole section. */
void report_waves_html(FILE *f, const report_values *v);

/* ---------------------------------------------------------------- markup (report_markup.c) */

/* Writes s with &, <, > and " escaped. */
void report_html_escape(FILE *f, const char *s);
/* The page's figures are drawn at a journal's column width (inches) and shown at that size
 * (CSS inches, 96 px each; a screen narrower than a figure scales it down, except a phone's,
 * up to 640 px, where a figure wider than a single column keeps its size and scrolls). */
#define REPORT_SINGLE_IN 3.4
#define REPORT_DOUBLE_IN 7.0
/* A figure STEM.png (STEM relative to the page) shown width_in CSS inches wide, alt escaped, a
 * click opening STEM.pdf; class "fig", and "wide" beside it for one wider than a single
 * column. */
void report_figure(FILE *f, const char *stem, const char *alt, double width_in);
/* Writes body (the page's sections, as the writers made them) to f ready for a phone's reflow
 * (report_html.c's style): every <table> whose first row is of <th> cells gets the class
 * "cards" and every <td> of one column after it data-label="its column's header" (the header's
 * tags dropped, a quote as &quot;; a cell spanning columns gets none), so that on a phone each
 * row is a card of its cells named by their columns; an inline <code> is kept on one line
 * (class "nw"; one longer than a phone's line each word in a span of that class), so that an
 * option or a number is never broken at a hyphen. Tables are not nested, and a table without a
 * header row, or code with markup inside, is copied as it is (tests/report_paper.sh fails on a
 * table that is not "cards"). */
void report_html_reflow(FILE *f, const char *body);

/* ---------------------------------------------------------------- sections (report_sections.c) */

/* The steps' sections of the page, in step order, row by row of the sections' table: a section
 * per step (a failed step says so), the conventions' table once at its first step, "Beyond the
 * paper" after every step. */
void report_sections_html(FILE *f, const report_values *v);

/* ---------------------------------------------------------------- page (report_html.c) */

/* Writes the whole page; returns 0, or -1 when a write failed. */
int report_html_write(FILE *f, const report_values *v);

#endif /* DS_CLI_REPORT_H */
