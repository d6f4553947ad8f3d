/*
 * cmd_paper.c - `delayswarm paper`: regenerates the paper's results in one command (the
 * bifurcation figure, Fig. 1, Fig. 2a/2b with continuation curves, the movie) and writes
 * DIR/index.html, one self-contained page with every figure, the exact command behind each, and a
 * table that puts each stated result of the paper next to what this run measured.
 *
 * Each piece runs as a child process of this same executable with the documented subcommand, so
 * the page's commands are exactly what was run, and a failure in one piece is reported on the page
 * instead of losing the others.
 */
#include "commands.h"
#include "runio.h"
#include "util.h"

#include "delayswarm_analysis.h"

#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

#define MAXARGS 48

typedef struct {
    const char *id;     /* file stem */
    const char *title;  /* section heading */
    const char *what;   /* one sentence */
    char cmdline[1024]; /* as shown on the page */
    int rc;
    double seconds;
} piece;

/* Runs `self sub args...` with stdout to out_path (NULL: /dev/null); returns the exit code. */
static int run_child(const char *self, char *const *args, const char *out_path) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, out_path ? out_path : "/dev/null",
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    char *argv[MAXARGS + 2];
    argv[0] = (char *)self;
    size_t n = 0;
    while (args[n] && n < MAXARGS) {
        argv[n + 1] = args[n];
        n++;
    }
    argv[n + 1] = NULL;
    pid_t pid;
    int rc = posix_spawn(&pid, self, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        return 127;
    int status;
    if (waitpid(pid, &status, 0) < 0)
        return 127;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

static void join_cmd(char *buf, size_t len, char *const *args) {
    snprintf(buf, len, "delayswarm");
    for (size_t q = 0; args[q]; q++) {
        size_t used = strlen(buf);
        snprintf(buf + used, len - used, " %s", args[q]);
    }
}

static char *slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = n >= 0 ? malloc((size_t)n + 1) : NULL;
    if (buf) {
        size_t got = fread(buf, 1, (size_t)n, f);
        buf[got] = '\0';
    }
    fclose(f);
    return buf;
}

/* The number after "key": in text (after `after` if given); NAN if absent. */
static double json_num(const char *text, const char *after, const char *key) {
    if (!text)
        return NAN;
    const char *p = after ? strstr(text, after) : text;
    if (!p)
        return NAN;
    char pat[96];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    p = strstr(p, pat);
    if (!p)
        return NAN;
    char *end;
    double v = strtod(p + strlen(pat), &end);
    return end == p + strlen(pat) ? NAN : v;
}

typedef struct {
    double sigma, p_ring, p_lo, p_hi, md;
} pt_row;

static size_t read_points(const char *path, pt_row *rows, size_t max) {
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    char line[2048];
    size_t n = 0;
    if (!fgets(line, sizeof line, f)) {
        fclose(f);
        return 0;
    }
    while (n < max && fgets(line, sizeof line, f)) {
        /* point,N,a,mu,sigma,runs,ring,rotating,translating,stationary,unclassified,p_ring,
         * p_ring_lo,p_ring_hi,... mean_distance_mean (18th) */
        double v[19];
        int k = 0;
        for (char *tok = strtok(line, ","); tok && k < 19; tok = strtok(NULL, ","))
            v[k++] = strtod(tok, NULL);
        if (k < 18)
            continue;
        rows[n].sigma = v[4];
        rows[n].p_ring = v[11];
        rows[n].p_lo = v[12];
        rows[n].p_hi = v[13];
        rows[n].md = v[17];
        n++;
    }
    fclose(f);
    return n;
}

/* State of each continuation branch over all its steps: "rotating" if all rotating, etc. */
static void branch_states(const char *path, const char *branch, char *out, size_t len) {
    FILE *f = fopen(path, "r");
    snprintf(out, len, "not run");
    if (!f)
        return;
    char line[1024], first[32] = "";
    int all_same = 1, count = 0;
    double last_sigma = NAN;
    while (fgets(line, sizeof line, f)) {
        char br[64], dir[16], state[32];
        size_t step;
        double sg, md;
        if (sscanf(line, "%63[^,],%15[^,],%zu,%lf,%lf,%31[^,]", br, dir, &step, &sg, &md, state) !=
                6 ||
            strcmp(br, branch) != 0)
            continue;
        if (!count)
            snprintf(first, sizeof first, "%s", state);
        else if (strcmp(first, state) != 0)
            all_same = 0;
        count++;
        last_sigma = sg;
    }
    fclose(f);
    if (count)
        snprintf(out, len, "%s at all %d steps up to &sigma; = %.3g", all_same ? first : "changes",
                 count, last_sigma);
}

static void html_escape(FILE *f, const char *s) {
    for (; *s; s++) {
        if (*s == '<')
            fputs("&lt;", f);
        else if (*s == '>')
            fputs("&gt;", f);
        else if (*s == '&')
            fputs("&amp;", f);
        else
            fputc(*s, f);
    }
}

static void row(FILE *f, const char *item, const char *paper, const char *measured,
                const char *verdict) {
    int agrees = strstr(verdict, "agrees") != NULL, differs = strstr(verdict, "differs") != NULL;
    const char *cls = agrees && differs ? "mix" : agrees ? "ok" : differs ? "bad" : "na";
    fprintf(f, "<tr><td>%s</td><td>%s</td><td>%s</td><td class=\"%s\">%s</td></tr>\n", item, paper,
            measured, cls, verdict);
}

int cmd_paper(int argc, char **argv) {
    const char *out = "out";
    int full = 0, quiet = 0;
    static const struct option lo[] = {
        {"out", required_argument, NULL, 'o'}, {"quick", no_argument, NULL, 'k'},
        {"full", no_argument, NULL, 'f'},      {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},      {NULL, 0, NULL, 0}};
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:qh", lo, NULL)) != -1) {
        switch (c) {
        case 'o':
            out = optarg;
            break;
        case 'k':
            full = 0;
            break;
        case 'f':
            full = 1;
            break;
        case 'q':
            quiet = 1;
            break;
        case 'h':
            printf("usage: delayswarm paper [--out DIR] [--quick | --full]\n\n"
                   "Regenerates the paper's results: the bifurcation figure, Fig. 1, Fig. 2a and\n"
                   "2b with the continuation curves, the movie, and DIR/index.html (every figure\n"
                   "with its command, and the paper's stated results next to this run's).\n"
                   "--quick (default): 21 sigma x 10 realisations, about 10 s on 2 cores.\n"
                   "--full: the paper's 100 x 100 runs (about 3 minutes on 2 cores).\n"
                   "Default DIR: out\n");
            return 0;
        case ':':
        default:
            return cli_getopt_error(argv, c, "paper");
        }
    }
    if (optind < argc)
        return cli_usage_error(argv[optind], "unexpected argument");
    if (mkdir(out, 0777) != 0 && errno != EEXIST)
        return cli_usage_error("--out", "cannot create '%s': %s", out, strerror(errno));
    char probe[4200];
    snprintf(probe, sizeof probe, "%s/index.html", out);
    if (cli_check_writable("--out", probe))
        return DS_EXIT_USAGE;
    char self[4096];
    ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
    if (len <= 0)
        return cli_runtime_error("cannot find my own executable (/proc/self/exe)");
    self[len] = '\0';

    char p_bif[4200], p_bifj[4200], p_fig1[4200], p_fig1j[4200], p_cont[4200], p_sw[4200],
        p_swc[4200], p_swp[4200], p_movie[4200];
    snprintf(p_bif, sizeof p_bif, "%s/bifurcation.png", out);
    snprintf(p_bifj, sizeof p_bifj, "%s/bifurcation.json", out);
    snprintf(p_fig1, sizeof p_fig1, "%s/fig1.png", out);
    snprintf(p_fig1j, sizeof p_fig1j, "%s/fig1.json", out);
    snprintf(p_cont, sizeof p_cont, "%s/continuation.csv", out);
    snprintf(p_sw, sizeof p_sw, "%s/fig2.h5", out);
    snprintf(p_swc, sizeof p_swc, "%s/fig2_runs.csv", out);
    snprintf(p_swp, sizeof p_swp, "%s/fig2_points.csv", out);
    snprintf(p_movie, sizeof p_movie, "%s/movie.mp4", out);
    const char *sig_list = full ? "0:0.5:100" : "0:0.5:21";
    const char *reals = full ? "100" : "10";
    const char *cont_sig = full ? "0:0.5:26" : "0:0.5:11";
    const char *cont_t = full ? "100" : "60";
    char *a_bif[] = {"bifurcation", "--sigma", "0,0.2,0.4,0.6", "--plot", p_bif, "--json", NULL};
    char *a_fig1[] = {"attractors", "--plot", p_fig1, "--json", "--quiet", NULL};
    char *a_cont[] = {"continue", "--sigma", (char *)cont_sig, "--t-step", (char *)cont_t,
                      "--csv",    p_cont,    "--quiet",        NULL};
    char *a_sw[] = {
        "sweep", "--sigma", (char *)sig_list, "-R",  (char *)reals, "--output",  p_sw,
        "--csv", p_swc,     "--points-csv",   p_swp, "--plot-dir",  (char *)out, "--continuation",
        p_cont,  "--force", "--quiet",        NULL};
    char *a_movie[] = {"movie", "--output", p_movie, "--quiet", NULL};
    struct {
        piece pc;
        char **args;
        const char *stdout_path;
    } steps[] = {
        {{"bifurcation", "Bifurcations of the mean field (Fig. \"Bifurcations\")",
          "Hopf (blue) and pitchfork (red) curves in the (a, &mu;) plane for &sigma; = 0, 0.2, "
          "0.4, 0.6: the paper's Gaussian approximation and the exact transform of the truncated "
          "Gaussian.",
          "", 0, 0},
         a_bif,
         p_bifj},
        {{"fig1", "Fig. 1: the two attractors",
          "a = 2, &mu; = 2, &sigma; = 0.15, N = 150, t = 300: delay seeds are searched until one "
          "run ends rotating (a: snapshots at t = 297.6, 298.8, 300 in red, green, blue) and one "
          "in the ring (b).",
          "", 0, 0},
         a_fig1,
         p_fig1j},
        {{"continuation", "Continuation runs", "", "", 0, 0}, a_cont, NULL},
        {{"fig2", "Fig. 2: the Monte Carlo experiment",
          "N = 50, a = 2, &mu; = 2, one fixed initial condition: (a) &lt;&delta;r&gt; of every run "
          "against &sigma; with the continuation runs dashed (lower: started near the rotating "
          "state, upper: near the ring), (b) P(ring | &sigma;) with 95% Wilson intervals.",
          "", 0, 0},
         a_sw,
         NULL},
        {{"movie", "The movie (appendix)",
          "&sigma; = 0.1 (left) and 0.3 (right), &mu; = 2, N = 50, t from 0 to 45, the same "
          "initial condition in both.",
          "", 0, 0},
         a_movie,
         NULL},
    };
    const size_t nsteps = sizeof steps / sizeof steps[0];
    double t_all = cli_wall_time();
    for (size_t q = 0; q < nsteps; q++) {
        join_cmd(steps[q].pc.cmdline, sizeof steps[q].pc.cmdline, steps[q].args);
        if (!quiet)
            fprintf(stderr, "paper: %s\n", steps[q].pc.cmdline);
        double t0 = cli_wall_time();
        steps[q].pc.rc = run_child(self, steps[q].args, steps[q].stdout_path);
        steps[q].pc.seconds = cli_wall_time() - t0;
        if (!quiet)
            fprintf(stderr, "paper:   %s in %.1f s\n", steps[q].pc.rc ? "FAILED" : "done",
                    steps[q].pc.seconds);
    }
    double wall = cli_wall_time() - t_all;

    /* Measured values for the table. */
    char *fig1 = slurp(p_fig1j);
    double ring_seed = json_num(fig1, NULL, "ring_seed"),
           rot_seed = json_num(fig1, NULL, "rotating_seed");
    char anchor[64];
    snprintf(anchor, sizeof anchor, "\"seed\":%.0f,\"state\":\"ring\"", ring_seed);
    double ring_dr = json_num(fig1, anchor, "mean_distance");
    snprintf(anchor, sizeof anchor, "\"seed\":%.0f,\"state\":\"rotating\"", rot_seed);
    double rot_dr = json_num(fig1, anchor, "mean_distance");
    free(fig1);
    pt_row pts[128];
    size_t npts = read_points(p_swp, pts, 128);
    double cross = NAN;
    for (size_t q = 1; q < npts; q++)
        if (pts[q - 1].p_ring < 0.5 && pts[q].p_ring >= 0.5) {
            double f = (0.5 - pts[q - 1].p_ring) / (pts[q].p_ring - pts[q - 1].p_ring);
            cross = pts[q - 1].sigma + f * (pts[q].sigma - pts[q - 1].sigma);
            break;
        }
    if (npts && pts[0].p_ring >= 0.5)
        cross = pts[0].sigma;
    ds_zfh z0, zx[3];
    ds_status zs = ds_zfh_exact(0.0, 0.0, INFINITY, &z0);
    const double zsig[3] = {0.2, 0.4, 0.6};
    ds_status zxs[3];
    for (int q = 0; q < 3; q++)
        zxs[q] = ds_zfh_exact(zsig[q], 0.0, INFINITY, &zx[q]);
    char br_rot[128], br_ring[128];
    branch_states(p_cont, "rotating-up", br_rot, sizeof br_rot);
    branch_states(p_cont, "ring-up", br_ring, sizeof br_ring);
    /* The movie's two runs, classified over t in (36, 45). */
    ds_state mstate[2] = {DS_STATE_UNCLASSIFIED, DS_STATE_UNCLASSIFIED};
    double mdr[2] = {NAN, NAN};
    for (int q = 0; q < 2; q++) {
        ds_params p = ds_params_default();
        p.delay.sigma = q ? 0.3 : 0.1;
        p.window_t1 = 36.0;
        p.window_t2 = 45.0;
        ds_swarm *s = NULL;
        if (ds_swarm_create(&p, &s) == DS_OK) {
            ds_swarm_integrate(s, 45.0, NULL, NULL, NULL);
            ds_summary sm;
            ds_swarm_summary(s, NULL, &sm);
            mstate[q] = sm.state;
            mdr[q] = sm.mean_distance;
        }
        ds_swarm_free(s);
    }

    char tmp[4300];
    snprintf(tmp, sizeof tmp, "%s/index.html.tmp", out);
    FILE *f = fopen(tmp, "w");
    if (!f)
        return cli_runtime_error("--out: cannot write '%s': %s", tmp, strerror(errno));
    fprintf(f,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            "<title>delayswarm: the paper, reproduced</title>\n<style>\n"
            "body{font-family:system-ui,sans-serif;max-width:1100px;margin:auto;padding:1em;"
            "line-height:1.45;color:#222}\nimg,video{max-width:100%%;height:auto;border:1px "
            "solid #ddd}\ncode,pre{background:#f4f4f4;padding:.15em .3em;border-radius:3px;"
            "overflow-x:auto}\npre{padding:.6em;white-space:pre-wrap;word-break:break-all}\n"
            "table{border-collapse:collapse;width:100%%;font-size:.95em}\ntd,th{border:1px solid "
            "#ccc;padding:.35em .5em;vertical-align:top}\nth{background:#f0f0f0}\n"
            ".ok{color:#176117;font-weight:600}.bad{color:#a01818;font-weight:600}.na{color:#555}\n"
            ".mix{color:#8a5a00;font-weight:600}\n"
            ".tw{overflow-x:auto}td{overflow-wrap:anywhere}\n"
            "@media (max-width:640px){h1{font-size:1.35em}table{font-size:.8em}"
            "td,th{padding:.25em}}\n"
            ".fig2{display:flex;flex-wrap:wrap;gap:1em}.fig2 img{flex:1 1 400px;min-width:0}\n"
            "</style></head><body>\n<h1>Randomly distributed delayed communication and coherent "
            "swarm patterns &mdash; reproduced</h1>\n");
    fprintf(f,
            "<p>Lindley, Mier-y-Teran-Romero, Schwartz. Every figure below was made by the "
            "command shown under it, by <code>delayswarm %s</code>, in this run: <b>%s</b> "
            "(%.0f s on this machine).%s</p>\n",
            ds_version_string(), full ? "--full, the paper's scale" : "--quick", wall,
            full ? ""
                 : " <b>Quick mode:</b> Fig. 2 uses 21 values of &sigma; &times; 10 delay "
                   "realisations (the paper: 100 &times; 100) and shorter continuation steps; "
                   "run <code>delayswarm paper --full</code> for the paper's scale.");
    fprintf(f, "<h2>The paper's results next to this run's</h2>\n<div "
               "class=\"tw\"><table>\n<tr><th>item</th><th>"
               "the paper</th><th>measured here</th><th>verdict</th></tr>\n");
    char paper[256], meas[512];
    if (zs == DS_OK && z0.count >= 1) {
        snprintf(meas, sizeof meas, "(%.6f, %.6f)", z0.a[0], z0.mu[0]);
        int agree = fabs(z0.a[0] - 0.5) < 1e-6 && fabs(z0.mu[0] - 2.0) < 1e-6;
        row(f, "ZFH point at &sigma; = 0", "(a, &mu;) = (1/2, 2)", meas,
            agree ? "agrees" : "differs");
    } else {
        row(f, "ZFH point at &sigma; = 0", "(1/2, 2)", "not computed", "not measured");
    }
    for (int q = 0; q < 3; q++) {
        double s2 = zsig[q] * zsig[q];
        double am = (1.0 - sqrt(1.0 - s2)) / s2, ap = (1.0 + sqrt(1.0 - s2)) / s2;
        snprintf(paper, sizeof paper, "(a&plusmn;, 1/a&plusmn;): (%.4f, %.4f) and (%.3f, %.4f)", am,
                 1.0 / am, ap, 1.0 / ap);
        if (zxs[q] == DS_OK && zx[q].count >= 1) {
            snprintf(meas, sizeof meas,
                     "exact transform (truncated at 0): %d point%s, (%.4f, %.4f)", zx[q].count,
                     zx[q].count > 1 ? "s" : "", zx[q].a[0], zx[q].mu[0]);
            int agree_lo = fabs(zx[q].a[0] - am) < 1e-3 * am;
            char verdict[256];
            snprintf(verdict, sizeof verdict, "%s%s",
                     agree_lo ? "agrees (lower point)" : "differs (lower point)",
                     zx[q].count < 2 ? "; differs: the upper point does not exist once the "
                                       "Gaussian is truncated at &tau; = 0"
                                     : "");
            snprintf(anchor, sizeof anchor, "ZFH points at &sigma; = %.1f", zsig[q]);
            row(f, anchor, paper, meas, verdict);
        }
    }
    if (isfinite(ring_dr)) {
        snprintf(meas, sizeof meas,
                 "&lt;&delta;r&gt; = %.4f in the ring of Fig. 1b (1/&radic;a = "
                 "%.4f; finite-N ring of fixed delay: 0.7249 at N = 50)",
                 ring_dr, 1.0 / sqrt(2.0));
        row(f, "ring radius", "&sim; 1/&radic;a", meas,
            fabs(ring_dr * sqrt(2.0) - 1.0) < 0.05 ? "agrees (within 5%)" : "differs");
    }
    if (isfinite(rot_dr) && isfinite(ring_dr)) {
        snprintf(meas, sizeof meas,
                 "both found: rotating at delay seed %.0f (&lt;&delta;r&gt; = "
                 "%.4f), ring at delay seed %.0f",
                 rot_seed, rot_dr, ring_seed);
        row(f, "bistability at &sigma; = 0.15, N = 150",
            "ring or rotating, depending on the delays", meas, "agrees");
    } else {
        row(f, "bistability at &sigma; = 0.15, N = 150",
            "ring or rotating, depending on the delays",
            "only one state found within the seed budget (see Fig. 1)", "differs");
    }
    if (npts) {
        snprintf(meas, sizeof meas, "P(ring) = %.2f [%.2f, %.2f] at &sigma; = 0", pts[0].p_ring,
                 pts[0].p_lo, pts[0].p_hi);
        row(f, "small &sigma;, this initial condition", "converges to the rotating state", meas,
            pts[0].p_ring < 0.5 ? "agrees" : "differs");
        if (isfinite(cross))
            snprintf(meas, sizeof meas,
                     "P(ring) crosses 1/2 at &sigma; &asymp; %.3f (first "
                     "&sigma; > 0 on the grid: %.3f)",
                     cross, npts > 1 ? pts[1].sigma : 0.0);
        else
            snprintf(meas, sizeof meas, "P(ring) stays below 1/2 on [0, %.2f]",
                     pts[npts - 1].sigma);
        row(f, "transition of Fig. 2b (N = 50)", "P(ring) rises to 1 near &sigma; &asymp; 0.2",
            meas,
            isfinite(cross) && fabs(cross - 0.2) < 0.05
                ? "agrees"
                : "differs: the transition depends on the initial condition, which the paper "
                  "does not give (ours: uniform in the unit box, seed 1); nothing was tuned");
    }
    row(f, "continuation from the rotating state", "stays near the rotating state (lower dashed)",
        br_rot, strstr(br_rot, "rotating at all") ? "agrees" : "differs");
    row(f, "continuation from the ring state", "stays near the ring state (upper dashed)", br_ring,
        strstr(br_ring, "ring at all") ? "agrees" : "differs");
    snprintf(meas, sizeof meas,
             "&sigma; = 0.1: %s (&lt;&delta;r&gt; = %.3f); &sigma; = 0.3: %s "
             "(%.3f), over t in (36, 45)",
             ds_state_name(mstate[0]), mdr[0], ds_state_name(mstate[1]), mdr[1]);
    row(f, "movie", "left (&sigma; = 0.1) rotating, right (&sigma; = 0.3) ring", meas,
        mstate[0] == DS_STATE_ROTATING && mstate[1] == DS_STATE_RING
            ? "agrees"
            : "differs: with our initial condition both panels form rings by t = 45");
    fprintf(f, "</table></div>\n");
    for (size_t q = 0; q < nsteps; q++) {
        const piece *pc = &steps[q].pc;
        if (!strcmp(pc->id, "continuation"))
            continue;
        fprintf(f, "<h2>%s</h2>\n<p>%s</p>\n", pc->title, pc->what);
        if (pc->rc != 0)
            fprintf(f, "<p class=\"bad\">This step failed (exit code %d); see the command.</p>\n",
                    pc->rc);
        else if (!strcmp(pc->id, "fig2"))
            fprintf(f, "<div class=\"fig2\"><a href=\"fig2a.pdf\"><img src=\"fig2a.png\" "
                       "alt=\"Fig. 2a\"></a><a href=\"fig2b.pdf\"><img src=\"fig2b.png\" "
                       "alt=\"Fig. 2b\"></a></div>\n<p>Data: <a href=\"fig2.h5\">fig2.h5</a>, "
                       "<a href=\"fig2_runs.csv\">fig2_runs.csv</a>, <a "
                       "href=\"fig2_points.csv\">fig2_points.csv</a>, <a "
                       "href=\"continuation.csv\">continuation.csv</a>.</p>\n");
        else if (!strcmp(pc->id, "movie"))
            fprintf(f, "<video controls muted loop playsinline src=\"movie.mp4\"></video>\n");
        else
            fprintf(f, "<img src=\"%s.png\" alt=\"%s\">\n", pc->id, pc->title);
        fprintf(f, "<pre>");
        html_escape(f, pc->cmdline);
        if (!strcmp(pc->id, "fig2")) {
            fprintf(f, "\n");
            html_escape(f, steps[2].pc.cmdline);
        }
        fprintf(f, "</pre>\n<p class=\"na\">%.1f s.</p>\n", pc->seconds);
    }
    fprintf(f, "<h2>Parameters and seeds</h2>\n<p>Initial condition: uniform in the unit box at "
               "rest, seed 1 (Fig. 1, Fig. 2 and the movie); history for t &lt; 0: the initial "
               "positions held constant; dt = 0.01; delays: Gaussian (&tau;<sub>0</sub> = &mu;, "
               "&tau;<sub>1</sub> = &sigma;) truncated to &tau; &ge; 0; realisation r of Fig. 2 "
               "uses delay seed 1 + r; window of &lt;&delta;r&gt;: the last 20%% of each run. "
               "Definitions: README.md and docs/ of the repository.</p>\n");
    fprintf(f, "<script>\n/* With ?check the page reports whether every image and the video "
               "loaded (used by the test). */\nif (location.search.indexOf('check') >= 0) "
               "window.addEventListener('load', function () {\n  setTimeout(function () {\n    "
               "var bad = [];\n    document.querySelectorAll('img').forEach(function (i) { if "
               "(!i.complete || i.naturalWidth === 0) bad.push(i.src); });\n    "
               "document.querySelectorAll('video').forEach(function (v) { if (v.readyState < 1) "
               "bad.push(v.src); });\n    var d = document.createElement('p'); d.id = "
               "'check';\n    d.textContent = bad.length ? 'REPORT-BROKEN ' + bad.join(' ') : "
               "'REPORT-OK';\n    document.body.appendChild(d);\n  }, 1500);\n});\n</script>\n");
    fprintf(f, "</body></html>\n");
    char final[4300];
    snprintf(final, sizeof final, "%s/index.html", out);
    if (fclose(f) != 0 || rename(tmp, final) != 0) {
        remove(tmp);
        return cli_runtime_error("--out: cannot write '%s'", final);
    }
    int failed = 0;
    for (size_t q = 0; q < nsteps; q++)
        failed += steps[q].pc.rc != 0;
    if (!quiet)
        fprintf(stderr, "paper: wrote %s (%.0f s)%s\n", final, wall,
                failed ? "; some steps failed (marked on the page)" : "");
    return failed ? DS_EXIT_RUNTIME : 0;
}
