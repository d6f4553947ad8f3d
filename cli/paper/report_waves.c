/*
 * report_waves.c - the steps and readers of the report's section "What the stable solutions are"
 * (report.h; the verdict, figure and page part in report_waves_html.c).
 *
 * Steps (planned by cmd_paper.c after Fig. 2, run as child processes like every step):
 *   - one `wave --continue sigma` per delay realisation of Fig. 2: realisation r of the sweep is
 *     delay seed r + 1 (docs/sweeps.md), and the continuation keeps each pair's uniform draw, so
 *     tau_ij(sigma) is the very realisation the sweep simulates at every sigma. From sigma = 0
 *     (the collapsed rotating state) to 0.5, its spectrum at every 5th point (a loss between two
 *     spectra is refined by bisection in the library). --quick: delay seeds 1 - 3, 11 points, the
 *     rightmost 6 roots (the certified count does not depend on how many are listed); --full:
 *     seeds 1 - 20, 51 points, 20 roots. Its JSON (stdout) goes to DIR/waves_S.json;
 *   - `simulate --lyapunov 8` of Fig. 2's runs (seed 1's start, t = 300) at some sigma: the 8
 *     largest exponents over the window (100, 300), the run's state classified over the same
 *     window. --quick: delay seed 1 at sigma = 0.1, 0.3, 0.5; --full: seeds 1 - 3 at sigma =
 *     0.05, 0.1, ..., 0.5. JSON to DIR/lyap_S_SIGMA.json.
 * Readers: the JSON by report_json.c's parser (keys by name; a missing key leaves the value
 * absent: NaN, 0 or ""), Fig. 2a's continuation curves from continuation.csv by column name.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const seed_words[] = {"1",  "2",  "3",  "4",  "5",  "6",  "7",
                                         "8",  "9",  "10", "11", "12", "13", "14",
                                         "15", "16", "17", "18", "19", "20"};
static const char *const lyap_quick[] = {"0.1", "0.3", "0.5"};
static const char *const lyap_full[] = {"0.05", "0.1",  "0.15", "0.2",  "0.25",
                                        "0.3",  "0.35", "0.4",  "0.45", "0.5"};
#define QUICK_WAVES 3
#define FULL_WAVES 20
#define FULL_LYAP_SEEDS 3
#define NQ (sizeof lyap_quick / sizeof lyap_quick[0])
#define NF (sizeof lyap_full / sizeof lyap_full[0])

size_t report_waves_nwaves(int full) {
    return full ? FULL_WAVES : QUICK_WAVES;
}

size_t report_waves_nsteps(int full) {
    return report_waves_nwaves(full) + (full ? FULL_LYAP_SEEDS * NF : NQ);
}

/* Lyapunov step j (0 ..): its delay seed's word and its sigma's. */
static void lyap_of(size_t j, int full, const char **seed, const char **sigma) {
    *seed = seed_words[full ? j / NF : 0];
    *sigma = full ? lyap_full[j % NF] : lyap_quick[j];
}

void report_waves_file(size_t k, int full, char *buf, size_t len) {
    size_t nw = report_waves_nwaves(full);
    if (k < nw) {
        snprintf(buf, len, "waves_%s.json", seed_words[k]);
        return;
    }
    const char *seed, *sigma;
    lyap_of(k - nw, full, &seed, &sigma);
    snprintf(buf, len, "lyap_%s_%s.json", seed, sigma);
}

size_t report_waves_words(size_t k, int full, const char *agents, const char **words, size_t max) {
    size_t nw = report_waves_nwaves(full), n = 0;
    const char *w[32];
    if (k < nw) {
        const char *wave[] = {"wave",
                              "-N",
                              agents,
                              "--delay-seed",
                              seed_words[k],
                              "--sigma",
                              "0",
                              "--continue",
                              "sigma",
                              "--to",
                              "0.5",
                              "--points",
                              full ? "51" : "11",
                              "--stability-every",
                              "5",
                              "--roots",
                              full ? "20" : "6",
                              "--json",
                              "--quiet",
                              NULL};
        memcpy(w, wave, sizeof wave);
    } else {
        const char *seed, *sigma;
        lyap_of(k - nw, full, &seed, &sigma);
        const char *sim[] = {"simulate", "-N",       agents,    "--delay-seed",
                             seed,       "--sigma",  sigma,     "--t-end",
                             "300",      "--window", "100:300", "--lyapunov",
                             "8",        "--json",   "--quiet", NULL};
        memcpy(w, sim, sizeof sim);
    }
    for (; w[n] && n < max; n++)
        words[n] = w[n];
    if (n < max)
        words[n] = NULL;
    return n;
}

/* ---------------------------------------------------------------- readers */

/* The whole file (at most REPORT_MAX_FILE bytes) parsed; NULL when absent or not JSON. */
static json *parse_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 1 << 16, n = 0;
    char *text = malloc(cap);
    for (size_t got; text && (got = fread(text + n, 1, cap - 1 - n, f)) > 0;) {
        n += got;
        if (n + 1 == cap) {
            char *t = (long)cap < REPORT_MAX_FILE ? realloc(text, 2 * cap) : NULL;
            if (!t) {
                free(text);
                text = NULL;
                break;
            }
            text = t;
            cap *= 2;
        }
    }
    fclose(f);
    if (!text)
        return NULL;
    text[n] = '\0';
    char msg[128];
    json *j = json_parse(text, msg, sizeof msg);
    free(text);
    return j;
}

static void copy_str(char *dst, size_t len, const json *j) {
    snprintf(dst, len, "%s", json_str(j));
}

void report_wave_read(const char *path, report_wave *w) {
    uint64_t seed = w->seed;
    memset(w, 0, sizeof *w);
    w->seed = seed;
    w->sigma_c = w->checked_to = NAN;
    json *root = parse_file(path);
    const json *c = json_get(root, "continuation"), *pts = json_get(c, "points");
    if (!c || !pts || pts->type != JSON_ARRAY) {
        json_free(root);
        return;
    }
    copy_str(w->end, sizeof w->end, json_get(c, "end"));
    copy_str(w->loss, sizeof w->loss, json_get(c, "loss"));
    w->sigma_c = json_num(json_get(c, "param_c"));
    const json *folds = json_get(c, "folds"), *hopf = json_get(c, "hopf");
    w->nfolds = folds && folds->type == JSON_ARRAY ? folds->n : 0;
    w->nhopf = hopf && hopf->type == JSON_ARRAY ? hopf->n : 0;
    for (size_t q = 0; q < pts->n && w->n < REPORT_WAVE_POINTS; q++) {
        const json *p = json_at(pts, q), *u = json_get(p, "unstable");
        w->sigma[w->n] = json_num(json_get(p, "param"));
        w->dr[w->n] = json_num(json_get(p, "mean_distance"));
        w->unstable[w->n] = u ? (int)json_num(u) : -1;
        if (u && !(w->checked_to >= w->sigma[w->n]))
            w->checked_to = w->sigma[w->n];
        w->n++;
    }
    w->read = w->loss[0] != '\0';
    json_free(root);
}

void report_lyap_read(const char *path, report_lyap *l) {
    memset(l, 0, sizeof *l);
    l->sigma = l->t1 = l->t2 = NAN;
    json *root = parse_file(path);
    const json *ly = json_get(root, "lyapunov"), *par = json_get(root, "parameters");
    const json *e = json_get(ly, "exponents"), *se = json_get(ly, "stderr");
    if (!e || !se || e->type != JSON_ARRAY || se->type != JSON_ARRAY) {
        json_free(root);
        return;
    }
    copy_str(l->state, sizeof l->state, json_get(root, "state"));
    const json *re = json_get(root, "ring_exits"), *ce = json_get(root, "compact_exits");
    l->stayed = re && ce ? json_num(re) == 0 && json_num(ce) == 0 : -1;
    l->sigma = json_num(json_get(par, "sigma"));
    double seed = json_num(json_get(par, "delay_seed"));
    l->seed = seed >= 0 ? (uint64_t)seed : 0;
    l->t1 = json_num(json_at(json_get(ly, "window"), 0));
    l->t2 = json_num(json_at(json_get(ly, "window"), 1));
    for (size_t q = 0; q < e->n && q < se->n && l->k < REPORT_LYAP_K; q++, l->k++) {
        l->exp[l->k] = json_num(json_at(e, q));
        l->se[l->k] = json_num(json_at(se, q));
    }
    l->read = l->k > 0 && isfinite(l->sigma);
    json_free(root);
}

/* Fig. 2a's two continuation curves (branch, sigma, mean_distance of continuation.csv). */
static void read_cont_curves(const char *path, report_waves *ws) {
    static const char *const names[] = {"branch", "sigma", "mean_distance"};
    static const char *const branch[2] = {"rotating-up", "ring-up"};
    char line[2048], *field[REPORT_MAX_FIELDS];
    int col[3];
    ws->ncont[0] = ws->ncont[1] = 0;
    FILE *f = report_csv_open(path, names, 3, col);
    if (!f)
        return;
    while (col[0] >= 0 && col[1] >= 0 && col[2] >= 0 && report_csv_line(f, line, sizeof line)) {
        size_t nf = report_csv_split(line, field, REPORT_MAX_FIELDS);
        if ((size_t)col[0] >= nf || (size_t)col[1] >= nf || (size_t)col[2] >= nf)
            continue;
        for (int b = 0; b < 2; b++)
            if (!strcmp(field[col[0]], branch[b]) && ws->ncont[b] < REPORT_CONT_POINTS) {
                ws->cont_sigma[b][ws->ncont[b]] = strtod(field[col[1]], NULL);
                ws->cont_dr[b][ws->ncont[b]++] = strtod(field[col[2]], NULL);
            }
    }
    fclose(f);
}

/* dir/name, malloc'ed (NULL when out of memory). */
static char *join(const char *dir, const char *name) {
    size_t len = strlen(dir) + strlen(name) + 2;
    char *p = malloc(len);
    if (p)
        snprintf(p, len, "%s/%s", dir, name);
    return p;
}

void report_waves_read(const char *dir, report_values *v) {
    report_waves *ws = &v->waves;
    size_t nw = report_waves_nwaves(v->full), ns = report_waves_nsteps(v->full);
    ws->nwaves = nw < REPORT_WAVES_MAX ? nw : REPORT_WAVES_MAX;
    ws->nlyap = ns - nw < REPORT_LYAP_MAX ? ns - nw : REPORT_LYAP_MAX;
    for (size_t k = 0; k < ws->nwaves + ws->nlyap; k++) {
        char name[64], *path;
        report_waves_file(k < ws->nwaves ? k : nw + k - ws->nwaves, v->full, name, sizeof name);
        if (!(path = join(dir, name)))
            continue;
        if (k < ws->nwaves) {
            ws->w[k].seed = k + 1;
            report_wave_read(path, &ws->w[k]);
        } else {
            report_lyap_read(path, &ws->l[k - ws->nwaves]);
        }
        free(path);
    }
    char *cont = join(dir, REPORT_CONTINUATION_CSV);
    if (cont)
        read_cont_curves(cont, ws);
    free(cont);
}
