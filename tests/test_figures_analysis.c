/*
 * test_figures_analysis.c - the analysis figures (figures_analysis.c): the bifurcation figure,
 * the stability map and the mean-field run are written as PNG of the stated size, are not blank,
 * show the colours of their curves and cells, are written as SVG and PDF too, and bad input is
 * refused with nothing left behind.
 *
 * Each case works in a mkdtemp directory under the working directory; the last case checks that
 * it is empty, so a leaked ".tmp" fails the run. PNGs are decoded with libpng (DS_TEST_HAVE_PNG;
 * without it the decoding cases fail, saying why).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "testutil.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* A uniform image has luminance variance 0; one thin black line across a 1000-pixel image gives
 * about 60. Curves, labels and cells give thousands. */
#define MIN_VARIANCE 50.0
/* Pixels of a curve colour that must be present: a curve across a panel covers thousands; a
 * legend key alone covers about 40 (so a figure whose curves are missing fails). */
#define MIN_CURVE_PIXELS 400

static char dir[512];
static char why[512];

static int fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int fail(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    return 0;
}

static void path_in(char *buf, size_t len, const char *name) {
    snprintf(buf, len, "%s/%s", dir, name);
}

static int exists(const char *p) {
    struct stat sb;
    return stat(p, &sb) == 0;
}

typedef struct {
    int w, h;
    unsigned char *px; /* RGB, rows top to bottom */
} image;

static int load_png(const char *path, image *im) {
    im->px = tu_png_read(path, &im->w, &im->h, why, sizeof why);
    return im->px != NULL;
}

static double variance(const image *im) {
    double sum = 0.0, sum2 = 0.0, n = (double)im->w * im->h;
    for (size_t k = 0; k < (size_t)im->w * (size_t)im->h; k++) {
        const unsigned char *p = im->px + 3 * k;
        double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
        sum += l;
        sum2 += l * l;
    }
    return sum2 / n - (sum / n) * (sum / n);
}

/* Pixels within tol of (r, g, b) in every channel. */
static size_t count_colour(const image *im, int r, int g, int b, int tol) {
    size_t c = 0;
    for (size_t k = 0; k < (size_t)im->w * (size_t)im->h; k++) {
        const unsigned char *p = im->px + 3 * k;
        if (abs(p[0] - r) <= tol && abs(p[1] - g) <= tol && abs(p[2] - b) <= tol)
            c++;
    }
    return c;
}

static int starts_with(const char *path, const char *magic) {
    char buf[16] = {0};
    size_t len = strlen(magic);
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    size_t got = fread(buf, 1, len, fp);
    fclose(fp);
    return got == len && memcmp(buf, magic, len) == 0;
}

/* Checks a written PNG: size, variance, and colour counts (n pairs of colour and minimum). */
typedef struct {
    int r, g, b, tol;
    size_t min;
    const char *what;
} colour_need;

static int check_png(const char *p, int w, int h, const colour_need *need, size_t n) {
    image im;
    char tmp[640];
    snprintf(tmp, sizeof tmp, "%s.tmp", p);
    if (exists(tmp))
        return fail("%s left behind", tmp);
    if (!load_png(p, &im))
        return 0;
    int ok = 1;
    if (im.w != w || im.h != h)
        ok = fail("size %d x %d, want %d x %d", im.w, im.h, w, h);
    double v = variance(&im);
    if (ok && v < MIN_VARIANCE)
        ok = fail("blank: luminance variance %.3g", v);
    for (size_t i = 0; ok && i < n; i++) {
        size_t c = count_colour(&im, need[i].r, need[i].g, need[i].b, need[i].tol);
        if (c < need[i].min)
            ok = fail("%zu pixels of %s, want >= %zu", c, need[i].what, need[i].min);
    }
    free(im.px);
    return ok;
}

/* ---------------------------------------------------------------- fixtures */

static ds_bifurcation *bif[4];
static const double SIGMAS[4] = {0.0, 0.2, 0.4, 0.6};

static int make_bifurcations(void) {
    for (int i = 0; i < 4; i++) {
        ds_bifurcation_params bp = ds_bifurcation_params_default();
        bp.sigma = SIGMAS[i];
        bp.n_max = 2;
        if (ds_bifurcation_create(&bp, &bif[i]) != DS_OK)
            return fail("ds_bifurcation_create failed at sigma %g", SIGMAS[i]);
    }
    return 1;
}

static const colour_need BIF_NEED[] = {
    {0, 114, 178, 40, MIN_CURVE_PIXELS, "Hopf blue"},
    {213, 94, 0, 40, MIN_CURVE_PIXELS / 2, "pitchfork vermillion"},
    {0, 158, 115, 40, MIN_CURVE_PIXELS / 8, "global green"},
    {86, 180, 233, 30, 20, "exact Hopf and ZFH sky blue"},
};

/* ---------------------------------------------------------------- cases */

static int case_bif_png(void) {
    char p[600];
    path_in(p, sizeof p, "bif.png");
    if (!make_bifurcations())
        return 0;
    ds_status st = ds_plot_bifurcation(p, (const ds_bifurcation *const *)bif, 4, 0, 0);
    if (st != DS_OK)
        return fail("status %s", ds_strerror(st));
    /* Four panels side by side, 680 x 640 each, as in the paper. */
    int ok = check_png(p, 2720, 640, BIF_NEED, sizeof BIF_NEED / sizeof BIF_NEED[0]);
    remove(p);
    return ok;
}

static int case_bif_stated_size(void) {
    char p[600];
    path_in(p, sizeof p, "bif2.png");
    ds_status st = ds_plot_bifurcation(p, (const ds_bifurcation *const *)bif, 2, 1000, 500);
    if (st != DS_OK)
        return fail("status %s", ds_strerror(st));
    int ok = check_png(p, 1000, 500, BIF_NEED, 2);
    remove(p);
    return ok;
}

static int vector_case(const char *name, const char *magic) {
    char p[600];
    path_in(p, sizeof p, name);
    ds_status st = ds_plot_bifurcation(p, (const ds_bifurcation *const *)bif, 4, 0, 0);
    int ok = st == DS_OK ? 1 : fail("status %s", ds_strerror(st));
    if (ok && !starts_with(p, magic))
        ok = fail("%s does not start with %s", p, magic);
    remove(p);
    return ok;
}

static int case_bif_svg(void) {
    return vector_case("bif.svg", "<?xml");
}

static int case_bif_pdf(void) {
    return vector_case("bif.pdf", "%PDF");
}

/* A synthetic map: the left third 1 unstable root, the middle 0, the right 2; the cell colours
 * (grey, white, yellow) must cover about their share of the map. */
static int case_map_png(void) {
    enum { NA = 30, NM = 20 };
    double a[NA], mu[NM];
    int counts[NA * NM];
    char p[600];
    for (int k = 0; k < NA; k++)
        a[k] = 0.1 + 4.9 * k / (NA - 1);
    for (int i = 0; i < NM; i++)
        mu[i] = 0.1 + 3.9 * i / (NM - 1);
    for (int i = 0; i < NM; i++)
        for (int k = 0; k < NA; k++)
            counts[i * NA + k] = k < NA / 3 ? 1 : k < 2 * NA / 3 ? 0 : 2;
    ds_stability_map_plot mp = {
        .sigma = 0.0, .na = NA, .nmu = NM, .a = a, .mu = mu, .unstable = counts, .bif = bif[0]};
    path_in(p, sizeof p, "map.png");
    ds_status st = ds_plot_stability_map(p, &mp);
    if (st != DS_OK)
        return fail("status %s", ds_strerror(st));
    /* The map box is about 560 x 300 pixels (the legend band below it): a third of it is ~55000
     * pixels of each colour. */
    const colour_need need[] = {{222, 222, 222, 3, 40000, "grey cells (1 root)"},
                                {254, 227, 130, 3, 40000, "yellow cells (2 roots)"},
                                {0, 114, 178, 40, MIN_CURVE_PIXELS, "Hopf blue"},
                                {213, 94, 0, 40, MIN_CURVE_PIXELS / 2, "pitchfork vermillion"}};
    int ok = check_png(p, 760, 640, need, sizeof need / sizeof need[0]);
    /* No cell colour of counts that do not occur (4 roots: orange). */
    image im;
    if (ok && load_png(p, &im)) {
        size_t c = count_colour(&im, 235, 150, 95, 3);
        if (c > 0)
            ok = fail("%zu pixels of the 4-root colour, none expected", c);
        free(im.px);
    }
    remove(p);
    return ok;
}

static int case_meanfield_png(void) {
    ds_meanfield_params mp = ds_meanfield_params_default();
    ds_meanfield *m = NULL;
    ds_stop_reason why_stop;
    char p[600];
    mp.delay.sigma = 0.2;
    mp.swirl = 0.01;
    if (ds_meanfield_create(&mp, 100, &m) != DS_OK || ds_meanfield_integrate(m, &why_stop))
        return fail("mean-field run failed");
    path_in(p, sizeof p, "mf.png");
    ds_status st = ds_plot_meanfield(p, m, 0, 0);
    int ok = st == DS_OK ? 1 : fail("status %s", ds_strerror(st));
    const colour_need need[] = {{0, 114, 178, 40, MIN_CURVE_PIXELS, "trajectory blue"},
                                {213, 94, 0, 40, 100, "closed-form vermillion"}};
    if (ok)
        ok = check_png(p, 1100, 520, need, 2);
    remove(p);
    path_in(p, sizeof p, "mf.pdf");
    st = ds_plot_meanfield(p, m, 800, 400);
    if (ok && (st != DS_OK || !starts_with(p, "%PDF")))
        ok = fail("pdf: status %s", ds_strerror(st));
    remove(p);
    ds_meanfield_free(m);
    return ok;
}

typedef struct {
    const char *name;
    ds_status got, want;
} bad_case;

static int case_bad_input(void) {
    char p[600], tmp[640];
    path_in(p, sizeof p, "bad.png");
    snprintf(tmp, sizeof tmp, "%s.tmp", p);
    const ds_bifurcation *const *b = (const ds_bifurcation *const *)bif;
    const ds_bifurcation *null_panel[1] = {NULL};
    int counts[2] = {0, -1};
    double a2[2] = {1, 2}, adesc[2] = {2, 1}, mu1[1] = {1};
    ds_stability_map_plot neg = {.na = 2, .nmu = 1, .a = a2, .mu = mu1, .unstable = counts};
    ds_stability_map_plot desc = neg;
    desc.a = adesc;
    counts[1] = 0;
    ds_stability_map_plot okmap = neg;
    bad_case t[8];
    int n = 0;
    t[n++] = (bad_case){"NULL path", ds_plot_bifurcation(NULL, b, 1, 0, 0), DS_ERR_INVALID};
    t[n++] = (bad_case){"no panels", ds_plot_bifurcation(p, b, 0, 0, 0), DS_ERR_INVALID};
    t[n++] = (bad_case){"NULL panel", ds_plot_bifurcation(p, null_panel, 1, 0, 0), DS_ERR_INVALID};
    t[n++] = (bad_case){"negative size", ds_plot_bifurcation(p, b, 1, -5, 0), DS_ERR_INVALID};
    t[n++] = (bad_case){"descending grid", ds_plot_stability_map(p, &desc), DS_ERR_INVALID};
    counts[1] = -1;
    t[n++] = (bad_case){"negative count", ds_plot_stability_map(p, &neg), DS_ERR_INVALID};
    counts[1] = 0;
    t[n++] =
        (bad_case){"unknown extension", ds_plot_stability_map("x.gif", &okmap), DS_ERR_INVALID};
    t[n++] = (bad_case){"nonexistent directory",
                        ds_plot_bifurcation("/nonexistent/x.png", b, 1, 0, 0), DS_ERR_IO};
    for (int i = 0; i < n; i++)
        if (t[i].got != t[i].want)
            return fail("%s: %s, want %s", t[i].name, ds_strerror(t[i].got),
                        ds_strerror(t[i].want));
    if (exists(p) || exists(tmp) || exists("x.gif"))
        return fail("a refused figure left a file");
    return 1;
}

static const struct {
    const char *name;
    int (*run)(void);
} cases[] = {
    {"bifurcation figure: 4 panels side by side, PNG 2720 x 640, curves and ZFH drawn",
     case_bif_png},
    {"bifurcation figure: stated size 1000 x 500, 2 panels", case_bif_stated_size},
    {"bifurcation figure: SVG", case_bif_svg},
    {"bifurcation figure: PDF", case_bif_pdf},
    {"stability map: PNG 760 x 640, cells coloured by count, curves over them", case_map_png},
    {"mean-field figure: PNG 1100 x 520 and PDF", case_meanfield_png},
    {"bad input refused, nothing left behind", case_bad_input},
};

int main(void) {
    snprintf(dir, sizeof dir, "test_figures_analysis.XXXXXX");
    if (!mkdtemp(dir)) {
        tu_check(0, "mkdtemp in the working directory", "cannot create %s", dir);
        return tu_finish();
    }
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        why[0] = '\0';
        tu_check(cases[i].run(), cases[i].name, "%s", why);
    }
    for (int i = 0; i < 4; i++)
        ds_bifurcation_free(bif[i]);
    tu_check(rmdir(dir) == 0, "no files left behind", "%s is not empty", dir);
    return tu_finish();
}
