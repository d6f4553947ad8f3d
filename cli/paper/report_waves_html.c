/*
 * report_waves_html.c - the report's section "What the stable solutions are" (report.h; its steps
 * and readers in report_waves.c): the numbers of the verdict (report_waves_summarise), the
 * verdict in words computed from them (report_waves_verdict: nothing in it is fixed text but the
 * frame of the sentences), the figure (ds_plot_waves) and the page's part.
 *
 * The rules, each from the numbers read:
 *   - a realisation's wave is "stable" over [0, checked_to] when the continuation's loss is "none"
 *     (certified: no root in Re lambda > 0 but the trivial ones at every point with a spectrum);
 *     otherwise it stops being stable at sigma_c, by a fold, a Hopf point, a real root (a branch
 *     point), where the wave ceases to exist, or already at the start;
 *   - the ring's leading exponent lambda_1 (the largest of a run's K) counts as positive when
 *     lambda_1 - 2 se exceeds the neutral bound ln(t2 / t1) / (t2 - t1): the finite-time exponent
 *     over the window (t1, t2) of a tangent that grows linearly from t = 0, which is what a neutral
 *     direction of the ring (its symmetries, and the family of rings the agents' phases span)
 *     gives when a perturbation along the family drifts. Below that bound the ring has no
 *     exponentially growing direction the run could measure: it is attracting;
 *   - Fig. 2's transition is "a change of basins between two stable states" when every wave read
 *     is still certified stable one grid step of Fig. 2 above where P(ring) crosses 1/2, "the
 *     rotating wave losing stability" when none is, and "in part" otherwise.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "report.h"

#include "delayswarm.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int cmp_double(const void *a, const void *b) {
    double d = *(const double *)a - *(const double *)b;
    return (d > 0) - (d < 0);
}

/* The largest exponent of a run and its se. */
static double leading(const report_lyap *l, double *se) {
    size_t best = 0;
    for (size_t q = 1; q < l->k; q++)
        if (l->exp[q] > l->exp[best])
            best = q;
    *se = l->se[best];
    return l->exp[best];
}

static double neutral_bound(const report_lyap *l) {
    return l->t1 > 0 && l->t2 > l->t1 ? log(l->t2 / l->t1) / (l->t2 - l->t1) : NAN;
}

/* How the waves were lost, and sigma_c's range. */
static void summarise_waves(const report_waves *ws, report_waves_summary *s) {
    double sc[REPORT_WAVES_MAX];
    size_t m = 0;
    for (size_t k = 0; k < ws->nwaves; k++) {
        const report_wave *w = &ws->w[k];
        if (!w->read)
            continue;
        s->waves++;
        if (!strcmp(w->loss, "none")) {
            s->stable++;
            if (!(s->checked_to <= w->checked_to))
                s->checked_to = w->checked_to;
            continue;
        }
        s->lost++;
        s->fold += !strcmp(w->loss, "fold");
        s->hopf += !strcmp(w->loss, "hopf");
        s->real += !strcmp(w->loss, "real");
        s->ceases += !strcmp(w->loss, "ceases");
        s->start += !strcmp(w->loss, "start");
        if (isfinite(w->sigma_c))
            sc[m++] = w->sigma_c;
    }
    if (!m)
        return;
    qsort(sc, m, sizeof *sc, cmp_double);
    s->sc_min = sc[0];
    s->sc_max = sc[m - 1];
    s->sc_median = m % 2 ? sc[m / 2] : 0.5 * (sc[m / 2 - 1] + sc[m / 2]);
}

static void summarise_ring(const report_waves *ws, report_waves_summary *s) {
    for (size_t k = 0; k < ws->nlyap; k++) {
        const report_lyap *l = &ws->l[k];
        double se, l1 = l->read ? leading(l, &se) : NAN, nb = l->read ? neutral_bound(l) : NAN;
        if (!l->read || strcmp(l->state, "ring") != 0 || !isfinite(l1))
            continue;
        s->ring_runs++;
        s->ring_stayed += l->stayed == 1;
        s->ring_positive += l1 - 2 * (isfinite(se) ? se : 0) > nb;
        if (!(s->l1_max >= l1)) {
            s->l1_max = l1;
            s->l1_max_se = se;
            s->neutral = nb;
        }
        s->ring_sigma_lo = fmin(s->ring_sigma_lo, l->sigma);
        s->ring_sigma_hi = fmax(s->ring_sigma_hi, l->sigma);
    }
}

/* Fig. 2's crossing of 1/2, its first ring and grid step. */
static void summarise_fig2(const report_values *v, report_waves_summary *s) {
    const report_point *p = v->points;
    for (size_t q = 0; q < v->npoints; q++) {
        if (p[q].p_ring > 0 && isnan(s->first_ring))
            s->first_ring = p[q].sigma;
        if (q && isnan(s->sigma_half) && p[q - 1].p_ring < 0.5 && p[q].p_ring >= 0.5)
            s->sigma_half = p[q - 1].sigma + (0.5 - p[q - 1].p_ring) /
                                                 (p[q].p_ring - p[q - 1].p_ring) *
                                                 (p[q].sigma - p[q - 1].sigma);
    }
    s->grid = v->npoints > 1 ? p[1].sigma - p[0].sigma : NAN;
}

void report_waves_summarise(const report_values *v, report_waves_summary *s) {
    memset(s, 0, sizeof *s);
    s->sc_min = s->sc_median = s->sc_max = s->checked_to = NAN;
    s->l1_max = s->l1_max_se = s->neutral = NAN;
    s->ring_sigma_lo = INFINITY;
    s->ring_sigma_hi = -INFINITY;
    s->sigma_half = s->first_ring = s->grid = NAN;
    summarise_waves(&v->waves, s);
    summarise_ring(&v->waves, s);
    summarise_fig2(v, s);
    double at = s->sigma_half + (isfinite(s->grid) ? s->grid : 0);
    for (size_t k = 0; k < v->waves.nwaves && isfinite(at); k++) {
        const report_wave *w = &v->waves.w[k];
        if (w->read && (!strcmp(w->loss, "none") ? w->checked_to >= at : w->sigma_c > at))
            s->stable_at_half++;
    }
}

/* ---------------------------------------------------------------- the verdict */

typedef struct {
    char *buf;
    size_t len, used;
} text;

static void add(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void add(text *t, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    int w = t->used < t->len ? vsnprintf(t->buf + t->used, t->len - t->used, fmt, ap) : 0;
    va_end(ap);
    if (w > 0)
        t->used = t->used + (size_t)w < t->len ? t->used + (size_t)w : t->len;
}

/* "k of n (95% interval lo - hi)" */
static void fraction(text *t, size_t k, size_t n) {
    double lo, hi;
    ds_wilson_interval(k, n, 1.96, &lo, &hi);
    add(t, "%zu of %zu (a fraction %.2f, 95%% Wilson interval %.2f - %.2f)", k, n,
        n ? (double)k / (double)n : NAN, lo, hi);
}

static void verdict_wave(text *t, const report_waves_summary *s) {
    add(t,
        "<p><b>The rotating wave.</b> Continued from the collapsed rotating state at &sigma; = 0 "
        "in %zu of Fig. 2's delay realisations, it is certified stable at every point with a "
        "spectrum up to &sigma; = 0.5 in ",
        s->waves);
    fraction(t, s->stable, s->waves);
    if (s->stable && isfinite(s->checked_to))
        add(t, " (the last spectrum of each at &sigma; &ge; %.3f)", s->checked_to);
    if (s->lost)
        add(t,
            "; it stops being stable in %zu (%zu at a fold, %zu at a Hopf point, %zu where a real "
            "root crosses, %zu where it ceases to exist, %zu unstable from the start), at "
            "&sigma;<sub>c</sub> from %.3f to %.3f, median %.3f",
            s->lost, s->fold, s->hopf, s->real, s->ceases, s->start, s->sc_min, s->sc_max,
            s->sc_median);
    add(t, ".</p>\n");
}

static void verdict_ring(text *t, const report_waves_summary *s) {
    if (!s->ring_runs) {
        add(t, "<p><b>The ring.</b> No Lyapunov run ended in the ring: its stability is not "
               "measured here.</p>\n");
        return;
    }
    add(t,
        "<p><b>The ring.</b> %zu Lyapunov runs of Fig. 2 ended in the ring (&sigma; from %.2f to "
        "%.2f); their largest leading exponent is &lambda;<sub>1</sub> = %.4f &plusmn; %.4f, "
        "against the neutral bound %.4f of a direction that drifts linearly over the window. ",
        s->ring_runs, s->ring_sigma_lo, s->ring_sigma_hi, s->l1_max, s->l1_max_se, s->neutral);
    if (!s->ring_positive)
        add(t, "No run has an exponent above that bound by two standard errors: apart from its "
               "neutral directions (the symmetries and the family of rings) every exponent is "
               "negative or zero within its error");
    else
        add(t,
            "%zu of them %s an exponent above the bound by more than two standard errors: the "
            "motion on the ring is weakly chaotic there",
            s->ring_positive, s->ring_positive == 1 ? "has" : "have");
    add(t, "; %zu of the %zu runs stayed in the ring over the whole window", s->ring_stayed,
        s->ring_runs);
    if (s->ring_stayed == s->ring_runs)
        add(t, ", so the ring is %s.</p>\n",
            s->ring_positive ? "an attractor (a chaotic one), not a state losing stability"
                             : "attracting: a stable state");
    else
        add(t, ": the ring is not shown to be attracting.</p>\n");
}

/* The ring counts as an attractor when every run that ended in it stayed in it. */
static int ring_attracts(const report_waves_summary *s) {
    return s->ring_runs && s->ring_stayed == s->ring_runs;
}

/* The sigma ranges: which states are stable where. */
static void verdict_ranges(text *t, const report_waves_summary *s) {
    int ring_ok = ring_attracts(s);
    double lost_at = s->lost ? s->sc_min : INFINITY;
    double from = isfinite(s->first_ring) ? s->first_ring : 0;
    add(t, "<p><b>By &sigma;.</b> ");
    if (from > 0)
        add(t, "Below &sigma; = %.3f every run of Fig. 2 ends rotating (P(ring) = 0). ", from);
    if (lost_at > from) {
        add(t, "From &sigma; = %.3f ", from);
        if (isfinite(lost_at))
            add(t, "to %.3f", lost_at);
        else
            add(t, "to 0.5");
        add(t, " the rotating wave is certified stable in all %zu realisations continued",
            s->waves);
        if (ring_ok)
            add(t,
                " and the ring is an attractor (measured at &sigma; = %.2f - %.2f): two "
                "coexisting attractors (bistability)",
                s->ring_sigma_lo, s->ring_sigma_hi);
        add(t, ". ");
    }
    if (isfinite(lost_at))
        add(t,
            "From &sigma; = %.3f on the wave has lost stability in %zu of %zu realisations (the "
            "last of them at %.3f); there the ring%s.",
            lost_at, s->lost, s->waves, s->sc_max,
            ring_ok ? " is the attractor left" : "'s stability is not established");
    add(t, "</p>\n");
}

static void verdict_transition(text *t, const report_waves_summary *s) {
    if (!isfinite(s->sigma_half)) {
        add(t, "<p><b>Fig. 2's transition.</b> P(ring | &sigma;) of Fig. 2 does not cross 1/2 "
               "(or was not read): no transition to explain.</p>\n");
        return;
    }
    double at = s->sigma_half + (isfinite(s->grid) ? s->grid : 0);
    add(t, "<p><b>Fig. 2's transition</b> (P(ring) crosses 1/2 at &sigma; &asymp; %.3f) is ",
        s->sigma_half);
    int ring_ok = ring_attracts(s);
    const char *two = !ring_ok           ? ""
                      : s->ring_positive ? " between two attractors (the stable wave and the "
                                           "weakly chaotic ring)"
                                         : " between two stable states";
    if (s->stable_at_half == s->waves)
        add(t,
            "<b>a change of basins%s</b>: one grid step above it (&sigma; = %.3f) the rotating "
            "wave is still certified stable in all %zu realisations continued%s, so the runs "
            "that end in the ring leave a stable wave's basin, not a wave that has lost "
            "stability.</p>\n",
            two, at, s->waves,
            ring_ok ? ", and the ring is an attractor"
                    : " (the ring's own stability is not established)");
    else if (s->stable_at_half == 0)
        add(t,
            "<b>the rotating wave losing stability</b>: by &sigma; = %.3f it has lost "
            "stability in all %zu realisations continued (&sigma;<sub>c</sub> median "
            "%.3f).</p>\n",
            at, s->waves, s->sc_median);
    else
        add(t,
            "<b>in part the rotating wave losing stability</b>: by &sigma; = %.3f it has "
            "lost stability in %zu of %zu realisations, and in the others the runs change "
            "basins while the wave is stable.</p>\n",
            at, s->waves - s->stable_at_half, s->waves);
}

void report_waves_verdict(const report_waves_summary *s, char *buf, size_t len) {
    text t = {buf, len, 0};
    if (len)
        buf[0] = '\0';
    if (!s->waves)
        return;
    verdict_wave(&t, s);
    verdict_ring(&t, s);
    verdict_ranges(&t, s);
    verdict_transition(&t, s);
}

/* ---------------------------------------------------------------- the figure */

/* The figure's arrays from v (static: the figure is drawn once, in one thread). */
int report_waves_figure(const char *dir, const report_values *v) {
    const report_waves *ws = &v->waves;
    static double stable_to[REPORT_WAVES_MAX], sc[REPORT_WAVES_MAX];
    static double px[256], pp[256], plo[256], phi[256], ex[REPORT_LYAP_MAX], ey[REPORT_LYAP_MAX],
        ese[REPORT_LYAP_MAX];
    ds_wave_branch_curve wc[REPORT_WAVES_MAX];
    size_t nw = 0, ne = 0, np = 0;
    report_waves_summary s;
    report_waves_summarise(v, &s);
    for (size_t k = 0; k < ws->nwaves; k++)
        if (ws->w[k].read) {
            const report_wave *w = &ws->w[k];
            int lost = strcmp(w->loss, "none") != 0;
            sc[nw] = lost ? w->sigma_c : NAN;
            stable_to[nw] = lost ? w->sigma_c : w->checked_to;
            wc[nw++] = (ds_wave_branch_curve){w->n, w->sigma, w->dr, w->unstable};
        }
    for (size_t k = 0; k < ws->nlyap; k++)
        if (ws->l[k].read && !strcmp(ws->l[k].state, "ring")) {
            ex[ne] = ws->l[k].sigma;
            ey[ne] = leading(&ws->l[k], &ese[ne]);
            ne++;
        }
    for (size_t q = 0; q < v->npoints && np < 256; q++, np++) {
        px[np] = v->points[q].sigma;
        pp[np] = v->points[q].p_ring;
        plo[np] = v->points[q].p_lo;
        phi[np] = v->points[q].p_hi;
    }
    if (!nw && !ne)
        return 0;
    ds_probability_curve pr = {"P(ring)", np, px, pp, plo, phi};
    ds_plot_line cont[2] = {{"rotating-up", ws->ncont[0], ws->cont_sigma[0], ws->cont_dr[0]},
                            {"ring-up", ws->ncont[1], ws->cont_sigma[1], ws->cont_dr[1]}};
    ds_wave_plot wp = {.xmax = 0.5,
                       .p_ring = np ? &pr : NULL,
                       .nwaves = nw,
                       .stable_to = stable_to,
                       .sigma_c = sc,
                       .waves = wc,
                       .nexp = ne,
                       .exp_x = ex,
                       .exp_y = ey,
                       .exp_se = ese,
                       .neutral = isfinite(s.neutral) ? s.neutral : 0,
                       .cont = cont,
                       .ncont = 2};
    /* At the page's double column (REPORT_DOUBLE_IN, the aspect of ds_plot_waves's default
     * 1800 x 2000) in the three formats: the PNG at DS_FIGURE_DPI, the SVG and PDF in points, so
     * that its text has the page's size on paper as the other figures' (report_figure). */
    const double w_in = REPORT_DOUBLE_IN, h_in = REPORT_DOUBLE_IN * 2000.0 / 1800.0;
    const char *ext[] = {"png", "svg", "pdf"};
    int failed = 0;
    for (int e = 0; e < 3; e++) {
        size_t len = strlen(dir) + 16;
        char *path = malloc(len);
        if (!path)
            return -1;
        double per_in = e == 0 ? DS_FIGURE_DPI : 72.0;
        wp.width = (int)(w_in * per_in + 0.5);
        wp.height = (int)(h_in * per_in + 0.5);
        snprintf(path, len, "%s/waves.%s", dir, ext[e]);
        failed |= ds_plot_waves(path, &wp) != DS_OK;
        free(path);
    }
    return failed ? -1 : 0;
}

/* ---------------------------------------------------------------- the page */

static void wave_table(FILE *f, const report_waves *ws) {
    fprintf(f, "<div class=\"tw\"><table><tr><th>delay seed</th><th>branch end</th><th>stability "
               "lost</th><th>&sigma;<sub>c</sub></th><th>folds</th><th>Hopf points</th><th>last "
               "spectrum at &sigma;</th></tr>\n");
    for (size_t k = 0; k < ws->nwaves; k++) {
        const report_wave *w = &ws->w[k];
        if (!w->read) {
            fprintf(f,
                    "<tr><td>%llu</td><td colspan=\"6\" class=\"na\">not run or unreadable"
                    "</td></tr>\n",
                    (unsigned long long)w->seed);
            continue;
        }
        fprintf(f, "<tr><td>%llu</td><td>%s</td><td>%s</td>", (unsigned long long)w->seed, w->end,
                strcmp(w->loss, "none") ? w->loss : "no (stable throughout)");
        if (isfinite(w->sigma_c))
            fprintf(f, "<td>%.4f</td>", w->sigma_c);
        else
            fprintf(f, "<td>&mdash;</td>");
        fprintf(f, "<td>%zu</td><td>%zu</td><td>%.3f</td></tr>\n", w->nfolds, w->nhopf,
                w->checked_to);
    }
    fprintf(f, "</table></div>\n");
}

static void lyap_table(FILE *f, const report_waves *ws) {
    fprintf(f, "<div class=\"tw\"><table><tr><th>&sigma;</th><th>delay seed</th><th>state</th>"
               "<th>&lambda;<sub>1</sub> &plusmn; se</th><th>the other exponents</th>"
               "<th>window</th></tr>\n");
    for (size_t k = 0; k < ws->nlyap; k++) {
        const report_lyap *l = &ws->l[k];
        if (!l->read)
            continue;
        double se, l1 = leading(l, &se);
        fprintf(f, "<tr><td>%.3g</td><td>%llu</td><td>%s</td><td>%.4f &plusmn; %.4f</td><td>",
                l->sigma, (unsigned long long)l->seed, l->state, l1, se);
        double e[REPORT_LYAP_K];
        memcpy(e, l->exp, l->k * sizeof *e);
        qsort(e, l->k, sizeof *e, cmp_double);
        for (size_t q = 1; q < l->k; q++) /* descending, after lambda_1 */
            fprintf(f, "%s%.4f", q > 1 ? ", " : "", e[l->k - 1 - q]);
        fprintf(f, "</td><td>(%g, %g)</td></tr>\n", l->t1, l->t2);
    }
    fprintf(f, "</table></div>\n");
}

static void commands(FILE *f, const report_values *v) {
    fprintf(f, "<p>The commands of this section:</p>\n<pre>");
    for (size_t q = 0; q < v->nsteps; q++)
        if (!strcmp(v->steps[q].id, "waves") || !strcmp(v->steps[q].id, "lyap")) {
            report_html_escape(f, v->steps[q].cmdline);
            fprintf(f, "%s\n", v->steps[q].rc ? "   (failed)" : "");
        }
    fprintf(f, "</pre>\n");
}

void report_waves_html(FILE *f, const report_values *v) {
    const report_waves *ws = &v->waves;
    report_waves_summary s;
    static char verdict[8192];
    report_waves_summarise(v, &s);
    report_waves_verdict(&s, verdict, sizeof verdict);
    fprintf(f,
            "<h2>What the stable solutions are</h2>\n<p>The paper ends on "
            "\"it is unclear what the stable solutions are\". For %zu of Fig. 2's delay "
            "realisations (delay seeds 1 - %zu, N = 50, a = 2, &mu; = 2) the rotating state is "
            "continued as a rotating wave in &sigma; from 0 to 0.5 with the pairs' uniform draws "
            "kept, so &tau;<sub>ij</sub>(&sigma;) is the realisation the sweep simulates; its "
            "spectrum (the linearisation's rightmost roots and a certified count of unstable "
            "ones) is computed at every 5th point, and a loss of stability between two spectra "
            "is refined (docs/analysis.md, \"Rotating waves\"). The ring is not a relative "
            "equilibrium (its agents circle both ways): its stability comes from the Lyapunov "
            "exponents of Fig. 2's own runs (<code>simulate --lyapunov 8</code>, the window "
            "(100, 300)).</p>\n",
            ws->nwaves, ws->nwaves);
    if (!s.waves && !s.ring_runs) {
        fprintf(f, "<p class=\"bad\">No continuation or Lyapunov run could be read.</p>\n");
        commands(f, v);
        return;
    }
    report_figure(f, "waves", "The stable solutions", REPORT_DOUBLE_IN);
    fputs(verdict, f);
    wave_table(f, ws);
    lyap_table(f, ws);
    commands(f, v);
    fprintf(f, "<p>Data: <code>waves_S.json</code> (each continuation: its points, folds, Hopf "
               "points, loss and &sigma;<sub>c</sub>), <code>lyap_S_SIGMA.json</code> (each run, "
               "its exponents and their standard errors), in this directory.</p>\n");
}
