/*
 * test_plot.c - figures: ds_plot_snapshots and the ds__fig layer write complete, correctly sized,
 * non-blank PNG/SVG/PDF files and RGB frames, refuse bad input without leaving files behind, keep
 * the final name free of partial output, leave the caller's PLplot stream alone, and neither exit
 * nor write to stdout.
 *
 * Every case works in a fresh mkdtemp directory under the working directory and removes what it
 * wrote; the last case checks that the directory is empty, so a leaked ".tmp" fails the run.
 * PNGs are decoded with libpng; without it (DS_TEST_HAVE_PNG unset) the decoding cases fail.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "delayswarm.h"
#include "plot.h"
#include "testutil.h"

#include <plplot.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

/* A figure that shows anything has luminance variance far above this (8-bit units squared): a
 * uniform image has exactly 0 (PNG is lossless, and the white background is exact), and a single
 * one-pixel black line across an 800 x 800 image already gives about 800/640000 * 255^2 = 81. */
#define MIN_VARIANCE 10.0
/* Pixels of a snapshot colour that must be present: one disc of the default size covers ~70. */
#define MIN_COLOUR_PIXELS 20

static char dir[512];
static char why[512]; /* the failing case's reason */

static int fail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int fail(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    return 0;
}

/* Paths here are short; a truncated one would only make a case fail, never pass. */
static void path_in(char *buf, size_t len, const char *name) {
    if (snprintf(buf, len, "%s/%s", dir, name) >= (int)len)
        buf[0] = '\0';
}

static int exists(const char *p) {
    struct stat sb;
    return stat(p, &sb) == 0;
}

static int tmp_exists(const char *p) {
    char t[700];
    if (snprintf(t, sizeof t, "%s.tmp", p) >= (int)sizeof t)
        return 1;
    return exists(t);
}

/* ---------------------------------------------------------------- inputs */

enum { SW_N = 40, SW_NSNAP = 3 };

typedef struct {
    double pos[SW_NSNAP * SW_N * 2];
    double vel[SW_N * 2];
    double times[SW_NSNAP];
    ds_snapshot_plot plot;
} swarm_fixture;

/* A rotating ring that drifts, so the three snapshots do not hide each other. */
static void make_swarm(swarm_fixture *f, int width, int height) {
    const double pi = 3.14159265358979323846;
    for (size_t s = 0; s < SW_NSNAP; s++) {
        f->times[s] = 10.0 * (double)s;
        for (size_t i = 0; i < SW_N; i++) {
            double phi = 2.0 * pi * (double)i / SW_N + 0.3 * (double)s;
            f->pos[(s * SW_N + i) * 2] = 2.5 * (double)s + cos(phi);
            f->pos[(s * SW_N + i) * 2 + 1] = 0.3 * (double)s + sin(phi);
            if (s == SW_NSNAP - 1) {
                f->vel[2 * i] = -sin(phi);
                f->vel[2 * i + 1] = cos(phi);
            }
        }
    }
    f->plot = (ds_snapshot_plot){SW_N,  SW_NSNAP, f->pos, f->vel, f->times, "Ring, a = 2, #gt = 2",
                                 width, height};
}

/* ---------------------------------------------------------------- images */

typedef struct {
    int w, h;
    unsigned char *px; /* RGB, rows top to bottom */
} image;

static int load_png(const char *path, image *im) {
    im->px = tu_png_read(path, &im->w, &im->h, why, sizeof why);
    return im->px != NULL;
}

/* Luminance variance over columns [x0, x1). */
static double variance(const image *im, int x0, int x1) {
    double sum = 0.0, sum2 = 0.0, cnt = 0.0;
    for (int y = 0; y < im->h; y++)
        for (int x = x0; x < x1; x++) {
            const unsigned char *p = im->px + 3 * ((size_t)y * (size_t)im->w + (size_t)x);
            double l = 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
            sum += l;
            sum2 += l * l;
            cnt += 1.0;
        }
    return cnt > 0.0 ? sum2 / cnt - (sum / cnt) * (sum / cnt) : 0.0;
}

/* Pixels that are clearly red, green and blue (the first three series colours). */
/* Pixels within 30 per channel of the first three series colours (Okabe-Ito vermillion,
 * bluish green, blue). */
static void count_rgb(const image *im, size_t counts[3]) {
    counts[0] = counts[1] = counts[2] = 0;
    for (size_t k = 0; k < (size_t)im->w * (size_t)im->h; k++) {
        const unsigned char *p = im->px + 3 * k;
        for (size_t s = 0; s < 3; s++) {
            ds__colour c = ds__colour_series(s);
            if (abs(p[0] - c.r) <= 30 && abs(p[1] - c.g) <= 30 && abs(p[2] - c.b) <= 30)
                counts[s]++;
        }
    }
}

static int starts_with(const char *path, const char *magic) {
    char buf[16] = {0};
    size_t len = strlen(magic), got;
    FILE *fp = fopen(path, "rb");
    if (fp == NULL)
        return 0;
    got = fread(buf, 1, len, fp);
    fclose(fp);
    return got == len && memcmp(buf, magic, len) == 0;
}

/* ---------------------------------------------------------------- ds_plot_snapshots cases */

static int png_size(int width, int height, int want_w, int want_h) {
    swarm_fixture f;
    char p[600];
    image im;
    ds_status st;
    int ok;

    make_swarm(&f, width, height);
    path_in(p, sizeof p, "size.png");
    st = ds_plot_snapshots(p, &f.plot);
    if (st != DS_OK)
        return fail("ds_plot_snapshots: %s", ds_strerror(st));
    ok = load_png(p, &im);
    remove(p);
    if (!ok)
        return 0;
    free(im.px);
    if (im.w != want_w || im.h != want_h)
        return fail("PNG is %d x %d, want %d x %d", im.w, im.h, want_w, want_h);
    return 1;
}

static int case_png_default_size(void) {
    return png_size(0, 0, 800, 800);
}

static int case_png_stated_size(void) {
    return png_size(640, 480, 640, 480);
}

static int case_png_not_blank(void) {
    swarm_fixture f;
    char p[600];
    image im;
    size_t c[3];
    double var;
    ds_status st;

    make_swarm(&f, 0, 0);
    path_in(p, sizeof p, "blank.png");
    st = ds_plot_snapshots(p, &f.plot);
    if (st != DS_OK)
        return fail("ds_plot_snapshots: %s", ds_strerror(st));
    if (!load_png(p, &im)) {
        remove(p);
        return 0;
    }
    remove(p);
    var = variance(&im, 0, im.w);
    count_rgb(&im, c);
    free(im.px);
    if (!(var > MIN_VARIANCE))
        return fail("luminance variance %.2f <= %.1f", var, MIN_VARIANCE);
    if (c[0] < MIN_COLOUR_PIXELS || c[1] < MIN_COLOUR_PIXELS || c[2] < MIN_COLOUR_PIXELS)
        return fail("red/green/blue pixels %zu/%zu/%zu, want >= %d each", c[0], c[1], c[2],
                    MIN_COLOUR_PIXELS);
    return 1;
}

static int vector_magic(const char *name, const char *magic1, const char *magic2) {
    swarm_fixture f;
    char p[600];
    ds_status st;
    int ok;

    make_swarm(&f, 0, 0);
    path_in(p, sizeof p, name);
    st = ds_plot_snapshots(p, &f.plot);
    if (st != DS_OK)
        return fail("ds_plot_snapshots: %s", ds_strerror(st));
    ok = starts_with(p, magic1) || (magic2 != NULL && starts_with(p, magic2));
    if (tmp_exists(p))
        ok = fail("%s.tmp left behind", p);
    else if (!ok)
        fail("%s does not start with %s", p, magic1);
    remove(p);
    return ok;
}

static int case_svg_magic(void) {
    return vector_magic("snap.svg", "<?xml", "<svg");
}

static int case_pdf_magic(void) {
    return vector_magic("snap.pdf", "%PDF", NULL);
}

static int case_uppercase_extension(void) {
    return vector_magic("snap.PNG", "\x89PNG", NULL);
}

static int case_final_name_no_tmp(void) {
    swarm_fixture f;
    char p[600];
    ds_status st;
    int ok = 1;

    make_swarm(&f, 0, 0);
    path_in(p, sizeof p, "final.png");
    st = ds_plot_snapshots(p, &f.plot);
    if (st != DS_OK)
        return fail("ds_plot_snapshots: %s", ds_strerror(st));
    if (!starts_with(p, "\x89PNG"))
        ok = fail("final name is not a PNG");
    if (tmp_exists(p))
        ok = fail(".tmp left behind after success");
    remove(p);
    return ok;
}

/* An existing file under the final name survives a failed call and is replaced by a good one. */
static int case_existing_file_kept_on_failure(void) {
    swarm_fixture f;
    char p[600];
    FILE *fp;
    ds_status st;
    int ok = 1;

    make_swarm(&f, 0, 0);
    path_in(p, sizeof p, "existing.png");
    fp = fopen(p, "wb");
    if (fp == NULL)
        return fail("cannot create %s", p);
    fputs("old", fp);
    fclose(fp);
    f.pos[5] = NAN;
    st = ds_plot_snapshots(p, &f.plot);
    if (st != DS_ERR_INVALID)
        ok = fail("NaN input gave %s", ds_strerror(st));
    else if (!starts_with(p, "old"))
        ok = fail("existing file changed by a failed call");
    f.pos[5] = 0.5;
    st = ds_plot_snapshots(p, &f.plot);
    if (ok && (st != DS_OK || !starts_with(p, "\x89PNG")))
        ok = fail("second call: %s, file not replaced", ds_strerror(st));
    if (tmp_exists(p))
        ok = fail(".tmp left behind");
    remove(p);
    return ok;
}

/* Bad inputs, one field broken per row; each must give DS_ERR_INVALID and create nothing. */
typedef enum {
    BAD_EXT_JPG,
    BAD_EXT_NONE,
    BAD_EXT_DIR_DOT,
    BAD_NULL_PATH,
    BAD_NULL_PLOT,
    BAD_N0,
    BAD_NSNAP0,
    BAD_NULL_POS,
    BAD_NULL_VEL,
    BAD_NULL_TIMES,
    BAD_NAN_POS,
    BAD_INF_POS,
    BAD_NAN_VEL,
    BAD_NAN_TIME,
    BAD_NEG_WIDTH,
    BAD_HUGE_WIDTH,
    BAD_OVERFLOW_POS
} bad_kind;

static const struct {
    const char *name;
    bad_kind kind;
} bad_cases[] = {
    {"invalid: extension .jpg", BAD_EXT_JPG},
    {"invalid: no extension", BAD_EXT_NONE},
    {"invalid: dot only in directory name", BAD_EXT_DIR_DOT},
    {"invalid: NULL path", BAD_NULL_PATH},
    {"invalid: NULL plot", BAD_NULL_PLOT},
    {"invalid: n == 0", BAD_N0},
    {"invalid: nsnap == 0", BAD_NSNAP0},
    {"invalid: NULL pos", BAD_NULL_POS},
    {"invalid: NULL vel", BAD_NULL_VEL},
    {"invalid: NULL times", BAD_NULL_TIMES},
    {"invalid: NaN position", BAD_NAN_POS},
    {"invalid: infinite position", BAD_INF_POS},
    {"invalid: NaN velocity", BAD_NAN_VEL},
    {"invalid: NaN time", BAD_NAN_TIME},
    {"invalid: negative width", BAD_NEG_WIDTH},
    {"invalid: width above the limit", BAD_HUGE_WIDTH},
    {"invalid: positions whose span overflows", BAD_OVERFLOW_POS},
};

static int run_bad_case(bad_kind kind) {
    swarm_fixture f;
    char p[600], p_jpg[600], p_none[600], p_dir[600];
    const char *path;
    const ds_snapshot_plot *plot;
    ds_status st;
    int ok = 1;

    make_swarm(&f, 0, 0);
    path_in(p, sizeof p, "bad.png");
    path_in(p_jpg, sizeof p_jpg, "bad.jpg");
    path_in(p_none, sizeof p_none, "bad");
    /* The only dot is in a directory name. */
    snprintf(p_dir, sizeof p_dir, "%s/sub.png/bad", dir);
    path = p;
    plot = &f.plot;
    switch (kind) {
    case BAD_EXT_JPG:
        path = p_jpg;
        break;
    case BAD_EXT_NONE:
        path = p_none;
        break;
    case BAD_EXT_DIR_DOT:
        path = p_dir;
        break;
    case BAD_NULL_PATH:
        path = NULL;
        break;
    case BAD_NULL_PLOT:
        plot = NULL;
        break;
    case BAD_N0:
        f.plot.n = 0;
        break;
    case BAD_NSNAP0:
        f.plot.nsnap = 0;
        break;
    case BAD_NULL_POS:
        f.plot.pos = NULL;
        break;
    case BAD_NULL_VEL:
        f.plot.vel = NULL;
        break;
    case BAD_NULL_TIMES:
        f.plot.times = NULL;
        break;
    case BAD_NAN_POS:
        f.pos[2 * SW_N + 7] = NAN;
        break;
    case BAD_INF_POS:
        f.pos[0] = INFINITY;
        break;
    case BAD_NAN_VEL:
        f.vel[3] = NAN;
        break;
    case BAD_NAN_TIME:
        f.times[2] = NAN;
        break;
    case BAD_NEG_WIDTH:
        f.plot.width = -5;
        break;
    case BAD_HUGE_WIDTH:
        f.plot.width = DS__FIG_MAX_SIZE + 1;
        break;
    case BAD_OVERFLOW_POS:
        f.pos[0] = -1.7e308;
        f.pos[2] = 1.7e308;
        break;
    }
    st = ds_plot_snapshots(path, plot);
    if (st != DS_ERR_INVALID)
        ok = fail("got %s, want DS_ERR_INVALID", ds_strerror(st));
    if (path != NULL && (exists(path) || tmp_exists(path))) {
        ok = fail("files left behind for %s", path);
        remove(path);
    }
    return ok;
}

static int io_case(const char *path) {
    swarm_fixture f;
    ds_status st;

    make_swarm(&f, 0, 0);
    st = ds_plot_snapshots(path, &f.plot);
    if (st != DS_ERR_IO)
        return fail("got %s, want DS_ERR_IO", ds_strerror(st));
    if (exists(path) || tmp_exists(path))
        return fail("files left behind for %s", path);
    return 1;
}

static int case_io_nonexistent_dir(void) {
    return io_case("/nonexistent/x.png");
}

/* Unlike a read-only directory this fails for root too. */
static int case_io_parent_is_file(void) {
    char f[600], p[700];
    FILE *fp;
    int ok;

    path_in(f, sizeof f, "plainfile");
    fp = fopen(f, "wb");
    if (fp == NULL)
        return fail("cannot create %s", f);
    fclose(fp);
    snprintf(p, sizeof p, "%s/x.svg", f);
    ok = io_case(p);
    remove(f);
    return ok;
}

/* PLplot prompts and prints on stdout in some paths; a figure must not. */
static int case_no_stdout(void) {
    swarm_fixture f;
    char p[600], cap[600];
    int saved, fd, ok = 1;
    struct stat sb;
    ds_status st1, st2, st3;

    make_swarm(&f, 0, 0);
    path_in(p, sizeof p, "quiet.png");
    path_in(cap, sizeof cap, "stdout.txt");
    fflush(stdout);
    fd = open(cap, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    saved = dup(STDOUT_FILENO);
    if (fd < 0 || saved < 0 || dup2(fd, STDOUT_FILENO) < 0)
        return fail("cannot redirect stdout");
    close(fd);
    st1 = ds_plot_snapshots(p, &f.plot);
    st2 = ds_plot_snapshots("/nonexistent/x.pdf", &f.plot);
    f.times[0] = NAN;
    st3 = ds_plot_snapshots(p, &f.plot);
    fflush(stdout);
    dup2(saved, STDOUT_FILENO);
    close(saved);
    if (st1 != DS_OK || st2 != DS_ERR_IO || st3 != DS_ERR_INVALID)
        ok = fail("statuses %s / %s / %s", ds_strerror(st1), ds_strerror(st2), ds_strerror(st3));
    else if (stat(cap, &sb) != 0 || sb.st_size != 0)
        ok = fail("%lld bytes written to stdout", (long long)sb.st_size);
    remove(cap);
    remove(p);
    return ok;
}

/* ---------------------------------------------------------------- ds__fig cases */

enum { SC_N = 12 };

/* Two panels like a bifurcation diagram: means with error bars and a fitted line on the left,
 * a dashed threshold and labelled points on the right. Also used for the RGB comparison. */
static ds_status draw_two_panels(ds__fig *fig) {
    double x[SC_N], y[SC_N], lo[SC_N], hi[SC_N];
    ds_status st;

    for (int i = 0; i < SC_N; i++) {
        x[i] = 0.5 + 0.25 * i;
        y[i] = 0.4 + 0.2 * sin(1.3 * x[i]) + 0.1 * x[i];
        lo[i] = y[i] - 0.05 - 0.01 * i;
        hi[i] = y[i] + 0.05 + 0.01 * i;
    }
    st = ds__fig_panel(fig, 0.0, 4.0, 0.0, 1.2, "#gs", "<#gDr>", "left: #gt#d0#u = 2", 0);
    if (st == DS_OK)
        st = ds__fig_errorbars_y(fig, SC_N, x, lo, hi, DS__GREY);
    if (st == DS_OK)
        st = ds__fig_line(fig, SC_N, x, y, ds__colour_series(2), 0);
    if (st == DS_OK)
        st = ds__fig_points(fig, SC_N, x, y, ds__colour_series(0), 8.0);
    if (st == DS_OK)
        st = ds__fig_panel(fig, -1.0, 1.0, -1.0, 1.0, "x", "y", "right", 1);
    if (st == DS_OK)
        st = ds__fig_line(fig, 2, (const double[]){-1.0, 1.0}, (const double[]){0.2, 0.2},
                          DS__BLACK, 1);
    if (st == DS_OK)
        st = ds__fig_points(fig, 3, (const double[]){-0.5, 0.0, 0.5},
                            (const double[]){-0.5, 0.0, 0.5}, ds__colour_series(1), 14.0);
    if (st == DS_OK)
        st = ds__fig_arrows(fig, 1, (const double[]){0.0}, (const double[]){-0.6},
                            (const double[]){1.0}, (const double[]){0.0}, 0.5, DS__BLACK);
    if (st == DS_OK)
        st = ds__fig_text(fig, DS__COORD_PANEL, 0.05, 0.9, 0.0, "#gm = 1.5", DS__BLACK);
    if (st == DS_OK)
        st = ds__fig_text(fig, DS__COORD_WORLD, 0.5, 0.5, 0.5, "P", ds__colour_series(3));
    return st;
}

static int case_fig_two_panels(void) {
    ds__fig *fig = NULL;
    char p[600];
    image im;
    size_t c[3];
    double vl, vr;
    ds_status st;

    path_in(p, sizeof p, "panels.png");
    st = ds__fig_open(&fig, p, 1200, 500, 2, 1);
    if (st == DS_OK)
        st = draw_two_panels(fig);
    if (st != DS_OK) {
        ds__fig_close(fig, 0);
        return fail("drawing: %s", ds_strerror(st));
    }
    st = ds__fig_close(fig, 1);
    if (st != DS_OK)
        return fail("close: %s", ds_strerror(st));
    if (!load_png(p, &im)) {
        remove(p);
        return 0;
    }
    remove(p);
    vl = variance(&im, 0, im.w / 2);
    vr = variance(&im, im.w / 2, im.w);
    count_rgb(&im, c);
    free(im.px);
    if (im.w != 1200 || im.h != 500)
        return fail("PNG is %d x %d, want 1200 x 500", im.w, im.h);
    if (!(vl > MIN_VARIANCE) || !(vr > MIN_VARIANCE))
        return fail("panel variances %.2f / %.2f, want > %.1f", vl, vr, MIN_VARIANCE);
    if (c[0] < MIN_COLOUR_PIXELS || c[1] < MIN_COLOUR_PIXELS || c[2] < MIN_COLOUR_PIXELS)
        return fail("red/green/blue pixels %zu/%zu/%zu", c[0], c[1], c[2]);
    return 1;
}

/* While a figure is open only the .tmp exists; the final name appears at close(keep). */
static int case_fig_tmp_then_final(void) {
    ds__fig *fig = NULL;
    char p[600];
    ds_status st;
    int ok = 1;

    path_in(p, sizeof p, "life.svg");
    st = ds__fig_open(&fig, p, 300, 200, 1, 1);
    if (st != DS_OK)
        return fail("open: %s", ds_strerror(st));
    if (exists(p) || !tmp_exists(p))
        ok = fail("while open: final %d, tmp %d", exists(p), tmp_exists(p));
    st = ds__fig_panel(fig, 0, 1, 0, 1, "x", "y", NULL, 0);
    if (ok && st != DS_OK)
        ok = fail("panel: %s", ds_strerror(st));
    if (ok && (exists(p) || !tmp_exists(p)))
        ok = fail("after drawing: final %d, tmp %d", exists(p), tmp_exists(p));
    st = ds__fig_close(fig, 1);
    if (ok && st != DS_OK)
        ok = fail("close: %s", ds_strerror(st));
    if (ok && (!starts_with(p, "<?xml") && !starts_with(p, "<svg")))
        ok = fail("final file is not SVG");
    if (ok && tmp_exists(p))
        ok = fail("tmp left after close");
    remove(p);
    return ok;
}

static int case_fig_close_discard(void) {
    ds__fig *fig = NULL;
    char p[600];
    ds_status st;

    path_in(p, sizeof p, "discard.pdf");
    st = ds__fig_open(&fig, p, 300, 200, 1, 1);
    if (st == DS_OK)
        st = ds__fig_panel(fig, 0, 1, 0, 1, "x", "y", "t", 0);
    if (st != DS_OK) {
        ds__fig_close(fig, 0);
        return fail("drawing: %s", ds_strerror(st));
    }
    st = ds__fig_close(fig, 0);
    if (st != DS_OK)
        return fail("close(keep = 0): %s", ds_strerror(st));
    if (exists(p) || tmp_exists(p))
        return fail("files left after close(keep = 0)");
    return 1;
}

/* Misuse is refused without spoiling the figure, which still closes into a good file. */
static int case_fig_state_errors(void) {
    ds__fig *fig = NULL;
    char p[600];
    double x[2] = {0.0, 1.0}, y[2] = {0.0, NAN};
    ds_status st, e1, e2, e3, e4, e5, e6;

    path_in(p, sizeof p, "state.png");
    st = ds__fig_open(&fig, p, 400, 300, 1, 1);
    if (st != DS_OK)
        return fail("open: %s", ds_strerror(st));
    e1 = ds__fig_line(fig, 2, x, x, DS__BLACK, 0);
    e2 = ds__fig_panel(fig, 1.0, 0.0, 0.0, 1.0, NULL, NULL, NULL, 0);
    st = ds__fig_panel(fig, 0.0, 1.0, 0.0, 1.0, NULL, NULL, NULL, 0);
    e3 = ds__fig_panel(fig, 0.0, 1.0, 0.0, 1.0, NULL, NULL, NULL, 0);
    e4 = ds__fig_line(fig, 2, x, y, DS__BLACK, 0);
    e5 = ds__fig_points(fig, 2, x, x, DS__BLACK, -1.0);
    e6 = ds__fig_text(fig, DS__COORD_PANEL, 0.5, 0.5, 2.0, "x", DS__BLACK);
    if (st == DS_OK)
        st = ds__fig_line(fig, 2, x, x, DS__BLACK, 0);
    if (st == DS_OK)
        st = ds__fig_close(fig, 1);
    else
        ds__fig_close(fig, 0);
    remove(p);
    if (e1 != DS_ERR_STATE || e2 != DS_ERR_INVALID || e3 != DS_ERR_STATE || e4 != DS_ERR_INVALID ||
        e5 != DS_ERR_INVALID || e6 != DS_ERR_INVALID)
        return fail("got %d %d %d %d %d %d", e1, e2, e3, e4, e5, e6);
    if (st != DS_OK)
        return fail("figure spoiled by refused calls: %s", ds_strerror(st));
    return 1;
}

static int case_fig_open_invalid(void) {
    ds__fig *fig = (ds__fig *)&fig; /* must be reset to NULL */
    unsigned char px[3];
    char p[600];
    ds_status e1, e2, e3, e4, e5;

    path_in(p, sizeof p, "geom.png");
    e1 = ds__fig_open(&fig, p, 0, 100, 1, 1);
    e2 = ds__fig_open(&fig, p, 100, 100, 0, 1);
    e3 = ds__fig_open(&fig, p, 100, 100, 1, DS__FIG_MAX_PANELS + 1);
    e4 = ds__fig_open_rgb(&fig, NULL, 100, 100, 1, 1);
    e5 = ds__fig_open_rgb(&fig, px, 1, 1, 1, 1);
    if (e1 != DS_ERR_INVALID || e2 != DS_ERR_INVALID || e3 != DS_ERR_INVALID ||
        e4 != DS_ERR_INVALID || e5 != DS_ERR_INVALID)
        return fail("got %d %d %d %d %d", e1, e2, e3, e4, e5);
    if (fig != NULL)
        return fail("*out not cleared on failure");
    if (exists(p) || tmp_exists(p))
        return fail("files left behind");
    return 1;
}

/* A figure with no panel is a blank page, not an empty file. */
static int case_fig_blank_page(void) {
    ds__fig *fig = NULL;
    char p[600];
    image im;
    double var;
    ds_status st;

    path_in(p, sizeof p, "empty.png");
    st = ds__fig_open(&fig, p, 200, 100, 1, 1);
    if (st == DS_OK)
        st = ds__fig_close(fig, 1);
    if (st != DS_OK)
        return fail("open/close: %s", ds_strerror(st));
    if (!load_png(p, &im)) {
        remove(p);
        return 0;
    }
    remove(p);
    var = variance(&im, 0, im.w);
    free(im.px);
    if (im.w != 200 || im.h != 100 || var != 0.0)
        return fail("%d x %d, variance %.3f; want 200 x 100 uniform", im.w, im.h, var);
    return 1;
}

/* The movie-frame path draws the same picture as the PNG path, the right way up. */
static int case_fig_rgb_matches_png(void) {
    enum { W = 600, H = 300 };
    ds__fig *fig = NULL;
    unsigned char *rgb = malloc((size_t)W * H * 3);
    char p[600];
    image im = {0, 0, NULL};
    double diff = 0.0, var;
    ds_status st;
    int ok = 1;

    if (rgb == NULL)
        return fail("out of memory");
    memset(rgb, 7, (size_t)W * H * 3); /* must be whitened by open */
    st = ds__fig_open_rgb(&fig, rgb, W, H, 2, 1);
    if (st == DS_OK)
        st = draw_two_panels(fig);
    st = st == DS_OK ? ds__fig_close(fig, 1) : (ds__fig_close(fig, 0), st);
    if (st != DS_OK)
        ok = fail("rgb figure: %s", ds_strerror(st));
    path_in(p, sizeof p, "frame.png");
    if (ok) {
        st = ds__fig_open(&fig, p, W, H, 2, 1);
        if (st == DS_OK)
            st = draw_two_panels(fig);
        st = st == DS_OK ? ds__fig_close(fig, 1) : (ds__fig_close(fig, 0), st);
        if (st != DS_OK)
            ok = fail("png figure: %s", ds_strerror(st));
    }
    if (ok)
        ok = load_png(p, &im);
    remove(p);
    if (ok && (im.w != W || im.h != H))
        ok = fail("PNG is %d x %d", im.w, im.h);
    if (ok) {
        image fr = {W, H, rgb};
        for (size_t k = 0; k < (size_t)W * H * 3; k++)
            diff += fabs((double)rgb[k] - (double)im.px[k]);
        diff /= (double)W * H * 3;
        var = variance(&fr, 0, W);
        /* Both go through cairo with the same geometry; only rounding may differ. */
        if (diff > 1.0)
            ok = fail("mean |rgb - png| = %.3f per channel", diff);
        else if (!(var > MIN_VARIANCE))
            ok = fail("frame variance %.2f", var);
    }
    free(im.px);
    free(rgb);
    return ok;
}

/* Figures may be interleaved, and the caller's own current stream is left current. */
static int case_fig_interleaved_streams(void) {
    ds__fig *a = NULL, *b = NULL;
    char pa[600], pb[600];
    PLINT mine = -1, now = -1;
    ds_status st;
    int ok = 1;

    path_in(pa, sizeof pa, "a.png");
    path_in(pb, sizeof pb, "b.pdf");
    plmkstrm(&mine);
    st = ds__fig_open(&a, pa, 300, 300, 1, 2);
    if (st == DS_OK)
        st = ds__fig_open(&b, pb, 300, 300, 1, 1);
    if (st == DS_OK)
        st = ds__fig_panel(a, 0, 1, 0, 1, "a", "a", "top", 0);
    if (st == DS_OK)
        st = ds__fig_panel(b, 0, 2, 0, 2, "b", "b", "b", 1);
    if (st == DS_OK)
        st = ds__fig_panel(a, 0, 1, 0, 1, "a", "a", "bottom", 0);
    if (st == DS_OK)
        st = ds__fig_points(b, 1, (const double[]){1.0}, (const double[]){1.0}, DS__BLACK, 5.0);
    if (st == DS_OK)
        st = ds__fig_close(b, 1);
    else
        ds__fig_close(b, 0);
    if (st == DS_OK)
        st = ds__fig_close(a, 1);
    else
        ds__fig_close(a, 0);
    plgstrm(&now);
    if (st != DS_OK)
        ok = fail("%s", ds_strerror(st));
    else if (now != mine)
        ok = fail("current stream %d after the figures, was %d", (int)now, (int)mine);
    else if (!starts_with(pa, "\x89PNG") || !starts_with(pb, "%PDF"))
        ok = fail("outputs are not PNG and PDF");
    remove(pa);
    remove(pb);
    plsstrm(mine);
    plend1();
    return ok;
}

/* PLplot has 100 stream slots; figures must give theirs back. */
static int case_fig_many_frames(void) {
    enum { W = 64, H = 48, FRAMES = 150 };
    unsigned char rgb[W * H * 3];
    ds_status st = DS_OK;
    int f;

    for (f = 0; f < FRAMES && st == DS_OK; f++) {
        ds__fig *fig = NULL;
        st = ds__fig_open_rgb(&fig, rgb, W, H, 1, 1);
        if (st == DS_OK)
            st = ds__fig_close(fig, 1);
    }
    if (st != DS_OK)
        return fail("frame %d: %s", f - 1, ds_strerror(st));
    return 1;
}

/* Running out of PLplot's stream slots is an error like any other: later opens fail, the open
 * figures still close, and a slot given back is usable again. PLplot prints one line to stderr
 * when it runs out; it is sent to /dev/null here. */
static int case_fig_stream_exhaustion(void) {
    enum { W = 40, H = 40, MAX = 120 };
    static unsigned char rgb[MAX][W * H * 3];
    ds__fig *figs[MAX] = {0};
    ds_status st = DS_OK, first_err = DS_OK, after;
    int opened = 0, closed_bad = 0, saved, fd;

    fflush(stderr);
    saved = dup(STDERR_FILENO);
    fd = open("/dev/null", O_WRONLY);
    if (saved < 0 || fd < 0 || dup2(fd, STDERR_FILENO) < 0)
        return fail("cannot redirect stderr");
    close(fd);
    for (int k = 0; k < MAX; k++) {
        st = ds__fig_open_rgb(&figs[k], rgb[k], W, H, 1, 1);
        if (st == DS_OK)
            opened++;
        else if (first_err == DS_OK)
            first_err = st;
    }
    fflush(stderr);
    dup2(saved, STDERR_FILENO);
    close(saved);
    for (int k = 0; k < MAX; k++)
        if (ds__fig_close(figs[k], 1) != DS_OK)
            closed_bad++;
    {
        ds__fig *fig = NULL;
        after = ds__fig_open_rgb(&fig, rgb[0], W, H, 1, 1);
        if (after == DS_OK)
            after = ds__fig_close(fig, 1);
    }
    if (opened == MAX || first_err != DS_ERR_EXTERNAL)
        return fail("%d of %d opened, first error %s", opened, MAX, ds_strerror(first_err));
    if (closed_bad != 0 || after != DS_OK)
        return fail("%d closes failed; open afterwards: %s", closed_bad, ds_strerror(after));
    return 1;
}

/* Sum of channel differences >= 30 (of 765) keeps dots of any two of the first 30 series apart
 * on screen; plot.h promises no more than that. */
static int case_colour_series(void) {
    enum { NC = 30 };
    ds__colour c[NC];
    for (size_t i = 0; i < NC; i++)
        c[i] = ds__colour_series(i);
    /* Okabe and Ito's vermillion, bluish green and blue. */
    if (!(c[0].r == 213 && c[0].g == 94 && c[0].b == 0) ||
        !(c[1].r == 0 && c[1].g == 158 && c[1].b == 115) ||
        !(c[2].r == 0 && c[2].g == 114 && c[2].b == 178))
        return fail("first three colours are not Okabe-Ito vermillion, green, blue");
    for (size_t i = 0; i < NC; i++)
        for (size_t j = 0; j < i; j++) {
            int d = abs(c[i].r - c[j].r) + abs(c[i].g - c[j].g) + abs(c[i].b - c[j].b);
            if (d < 30)
                return fail("colours %zu and %zu differ by only %d", j, i, d);
        }
    return 1;
}

/* ---------------------------------------------------------------- driver */

static const struct {
    const char *name;
    int (*run)(void);
} cases[] = {
    {"png default size 800 x 800", case_png_default_size},
    {"png stated size 640 x 480", case_png_stated_size},
    {"png not blank, has red, green and blue", case_png_not_blank},
    {"svg written with its magic", case_svg_magic},
    {"pdf written with its magic", case_pdf_magic},
    {"extension case-insensitive (.PNG)", case_uppercase_extension},
    {"final name after success, no .tmp", case_final_name_no_tmp},
    {"existing file kept on failure, replaced on success", case_existing_file_kept_on_failure},
    {"io: /nonexistent/x.png", case_io_nonexistent_dir},
    {"io: parent is a regular file", case_io_parent_is_file},
    {"nothing written to stdout", case_no_stdout},
    {"fig: two panels with lines, points, error bars", case_fig_two_panels},
    {"fig: only .tmp while open, final after close", case_fig_tmp_then_final},
    {"fig: close(keep = 0) leaves nothing", case_fig_close_discard},
    {"fig: misuse refused, figure unharmed", case_fig_state_errors},
    {"fig: bad geometry refused", case_fig_open_invalid},
    {"fig: no panel gives a blank page", case_fig_blank_page},
    {"fig: RGB frame equals the PNG", case_fig_rgb_matches_png},
    {"fig: interleaved figures, caller's stream kept", case_fig_interleaved_streams},
    {"fig: 150 frames reuse PLplot streams", case_fig_many_frames},
    {"fig: out of PLplot streams is DS_ERR_EXTERNAL", case_fig_stream_exhaustion},
    {"colour series: Okabe-Ito first, 30 distinct", case_colour_series},
};

int main(void) {
    snprintf(dir, sizeof dir, "test_plot.XXXXXX");
    if (mkdtemp(dir) == NULL) {
        tu_check(0, "mkdtemp in the working directory", "cannot create %s", dir);
        return tu_finish();
    }
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        why[0] = '\0';
        tu_check(cases[i].run(), cases[i].name, "%s", why);
    }
    for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
        why[0] = '\0';
        tu_check(run_bad_case(bad_cases[i].kind), bad_cases[i].name, "%s", why);
    }
    tu_check(rmdir(dir) == 0, "no files left behind", "%s is not empty", dir);
    return tu_finish();
}
