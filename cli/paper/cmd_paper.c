/*
 * cmd_paper.c - `delayswarm paper`: regenerates the paper's results in one command (the
 * bifurcation figure, Fig. 1, Fig. 2a/2b with continuation curves, the movie) and writes
 * DIR/index.html, one self-contained page with every figure, the exact command behind each, and a
 * table that puts each stated result of the paper next to what this run measured.
 *
 * In steps (report.h): plan the child commands, run them (childproc.h: this same executable with
 * the documented subcommand, so the page's commands are exactly what was run, and a failure in one
 * piece is reported on the page instead of losing the others), read their result files
 * (report_read.c), render the page (report_html.c) through DIR/index.html.tmp and a rename.
 *
 * Interruption (SIGINT/SIGTERM, handlers from main.c): the running child gets SIGTERM and is
 * waited for, then paper stops with one line and exit 1; no index.html is written (an earlier one
 * stays as it was). An interrupted sweep leaves its journal DIR/fig2.h5.journal: the next paper
 * resumes that sweep (--resume instead of --force), and if the journal cannot be resumed (another
 * sweep's, e.g. --full after an interrupted --quick, or unreadable) it removes it and starts the
 * sweep afresh; the page shows the command that produced the results. Every child gets --force:
 * paper regenerates DIR, so a second paper into the same DIR replaces the files of the first.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "childproc.h"
#include "commands.h"
#include "options.h"
#include "report.h"
#include "run_simulation.h"
#include "errors.h"
#include "output_file.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_ARGS 40

typedef struct {
    const char *out;
    int quick, full;
} paper_options;

static const cli_option paper_opts[] = {
    {.name = "out",
     .letter = 'o',
     .kind = CLI_STRING,
     .off = offsetof(paper_options, out),
     .metavar = "DIR",
     .help = "the directory of the figures and index.html"},
    {.name = "quick",
     .kind = CLI_FLAG,
     .off = offsetof(paper_options, quick),
     .def = "",
     .help = "Fig. 2 at 21 sigma x 10 realisations, 'Beyond the paper' at 4 (the default)"},
    {.name = "full",
     .kind = CLI_FLAG,
     .off = offsetof(paper_options, full),
     .def = "",
     .help = "the paper's 100 x 100 runs, 'Beyond the paper' at 31 sigma x 40"},
};
static const cli_group paper_group = {"report", paper_opts, CLI_COUNT(paper_opts)};
static const cli_use paper_uses[] = {{&paper_group, NULL}, {&cli_group_output, "quiet"}};

const cli_command cli_cmd_paper = {
    .run = cmd_paper,
    .name = "paper",
    .summary = "every figure of the paper and a report page, in one command",
    .usage = "[--out DIR] [--quick | --full]",
    .description = "Regenerates the paper's results: the bifurcation figure, Fig. 1, Fig. 2a and\n"
                   "2b with the continuation curves, the movie, and DIR/index.html (every figure\n"
                   "with its command, and the paper's stated results next to this run's), and\n"
                   "the section \"Beyond the paper\": P(ring) for other delay laws, graphs, the\n"
                   "laws on a sparse graph, self-propulsion, repulsion and switching delays. An\n"
                   "interrupted paper leaves the sweep's journal; the next paper resumes it.",
    .uses = paper_uses,
    .nuses = CLI_COUNT(paper_uses),
};

/* One planned child: argv[0] is "delayswarm" for the page and replaced by the executable's path
 * when it runs. */
typedef struct {
    char *argv[MAX_ARGS];
    char *stdout_path; /* NULL: /dev/null */
} plan_step;

typedef struct {
    const char *dir, *self;
    int full, quiet;
    char *paths[320];   /* every malloc'ed path, freed at the end */
    char seed_word[24]; /* the paper-like start's --seed, chosen after the basins step */
    char rot_word[24], ring_word[24]; /* Fig. 1's delay seeds, after the attractors step */
    size_t npaths;
    plan_step plan[REPORT_MAX_STEPS];
    report_values v;
} paper;

static char *path_in(paper *pp, const char *name) {
    size_t len = strlen(pp->dir) + strlen(name) + 2;
    char *p = pp->npaths < CLI_COUNT(pp->paths) ? malloc(len) : NULL;
    if (p) { /* one slash between them: --out out/ gives out/name, not out//name */
        size_t d = strlen(pp->dir);
        while (d > 1 && pp->dir[d - 1] == '/')
            d--;
        snprintf(p, len, "%.*s/%s", (int)d, pp->dir, name);
        pp->paths[pp->npaths++] = p;
    }
    return p;
}

/* Step k: its page texts and its argument vector (NULL-terminated list of words). */
static void plan(paper *pp, size_t k, const char *id, const char *title, const char *what,
                 char *const *words, char *stdout_path) {
    report_step *s = &pp->v.steps[k];
    plan_step *ps = &pp->plan[k];
    size_t n = 0;
    s->id = id;
    s->title = title;
    s->what = what;
    ps->argv[n++] = "delayswarm";
    for (; words[n - 1] && n < MAX_ARGS - 1; n++)
        ps->argv[n] = words[n - 1];
    ps->argv[n] = NULL;
    ps->stdout_path = stdout_path;
    pp->v.nsteps = k + 1;
}

/* The sweeps of "Beyond the paper" (report_beyond.c) as steps first .. first + n - 1. */
static int plan_beyond(paper *pp, size_t first) {
    for (size_t k = 0; k < report_beyond_nsweeps(); k++) {
        char name[128];
        const char *words[MAX_ARGS];
        report_beyond_file(k, "points.csv", name, sizeof name);
        char *points = path_in(pp, name);
        report_beyond_file(k, "results.h5", name, sizeof name);
        char *output = path_in(pp, name);
        if (!points || !output || first + k >= REPORT_MAX_STEPS ||
            report_beyond_words(k, pp->full, points, output, words, MAX_ARGS - 1) >= MAX_ARGS - 1)
            return cli_runtime_error("out of memory planning the report");
        plan(pp, first + k, "beyond", "Beyond the paper", "", (char *const *)words, NULL);
    }
    return 0;
}

/* The basins (report_basins.c): the Fig. 2 parameters over many starts, each with every
 * realisation; --quick 10 starts x 7 sigma x 4 realisations at t = 100, --full 20 x 16 x 10 at
 * t = 200 (window (150, 200): the transition's cost-accuracy trade-off measured in
 * docs/sweeps.md). Its figures go to DIR/basins/ (fig2c there), beside the step's CSVs. */
static int plan_basins(paper *pp, size_t k) {
    char *out = path_in(pp, "basins.h5"), *ics = path_in(pp, REPORT_BASINS_CSV),
         *pts = path_in(pp, "basins_points.csv"), *dir = path_in(pp, "basins");
    if (!out || !ics || !pts || !dir)
        return cli_runtime_error("out of memory");
    char *sig = pp->full ? "0:0.3:16" : "0:0.3:7", *reals = pp->full ? "10" : "4";
    char *nics = pp->full ? "20" : "10", *t = pp->full ? "200" : "100";
    char *win = pp->full ? "150:200" : "80:100";
    plan(pp, k, "basins", "Extension A (ours, not in the paper): the basins of the transition",
         "Fig. 2 over many initial conditions (uniform in the unit box at rest, seeds 1, 2, ...), "
         "each paired with every delay realisation (<code>sweep --ics</code>): left, the "
         "distribution of each start's own crossing &sigma;<sub>1/2</sub> (a logistic fit of its "
         "P(ring | &sigma;), or the interpolated crossing where its runs separate; docs/sweeps.md "
         "\"Basins\"); right, P(ring | &sigma;) of the lowest, median and highest start and the "
         "basin stability of the ring over all of them.",
         (char *[]){"sweep", "--sigma",      sig,      "-R",           reals,     "--ics",
                    nics,    "--t-end",      t,        "--window",     win,       "--output",
                    out,     "--per-ic-csv", ics,      "--points-csv", pts,       "--plot-dir",
                    dir,     "--size",       "double", "--force",      "--quiet", NULL},
         NULL);
    return 0;
}

/* Fig. 1's two runs again with their trajectories (the delay seeds attractors found, filled in
 * by run_all), and the page that plays them side by side (`view`), linked from Fig. 1's
 * section: steps k, k + 1 (the runs) and k + 2 (the view). */
static int plan_fig1_view(paper *pp, size_t k) {
    char *rot = path_in(pp, "fig1_rotating.h5"), *ring = path_in(pp, REPORT_RING_H5),
         *page = path_in(pp, REPORT_FIG1_VIEW);
    if (!rot || !ring || !page)
        return cli_runtime_error("out of memory");
    snprintf(pp->rot_word, sizeof pp->rot_word, "1");
    snprintf(pp->ring_word, sizeof pp->ring_word, "2");
    const char *what = "Fig. 1's run with its trajectory";
    plan(pp, k, "fig1run", what, "",
         (char *[]){"simulate", "--delay-seed", pp->rot_word, "-N", "150", "--sigma", "0.15",
                    "--t-end", "300", "--every", "10", "--output", rot, "--quiet", "--force", NULL},
         NULL);
    plan(pp, k + 1, "fig1run", what, "",
         (char *[]){"simulate", "--delay-seed", pp->ring_word, "-N", "150", "--sigma", "0.15",
                    "--t-end", "300", "--every", "10", "--output", ring, "--quiet", "--force",
                    NULL},
         NULL);
    plan(pp, k + 2, "fig1view", "Fig. 1, interactive", "",
         (char *[]){"view", rot, ring, "--output", page, "--force", NULL}, NULL);
    return 0;
}

/* Fig. 2 of a paper-like start: its --seed word is filled in after the basins step has run
 * (run_all). Fewer runs than Fig. 2 itself: 11 sigma x 4 in --quick, 51 x 20 in --full. */
static int plan_paperlike(paper *pp, size_t k) {
    char *out = path_in(pp, "paperlike.h5"), *dir = path_in(pp, "paperlike");
    if (!out || !dir)
        return cli_runtime_error("out of memory");
    snprintf(pp->seed_word, sizeof pp->seed_word, "1");
    plan(pp, k, "paperlike", "Fig. 2a/2b for a paper-like start",
         "Fig. 2 again (every delay realisation from one start), from the start of extension A "
         "whose "
         "own &sigma;<sub>1/2</sub> is closest to the paper's 0.2.",
         (char *[]){"sweep", "--sigma", pp->full ? "0:0.5:51" : "0:0.5:11", "-R",
                    pp->full ? "20" : "4", "--seed", pp->seed_word, "--output", out, "--plot-dir",
                    dir, "--size", "single", "--force", "--quiet", NULL},
         NULL);
    return 0;
}

/* Fig. 2d over (a, sigma) and Fig. 2e over N: --quick 2 starts x 2 realisations at t = 100,
 * --full 5 x 3 (plane) and 3 x 2 (sizes, up to N = 500) at t = 200. */
static int plan_plane_sizes(paper *pp, size_t k) {
    char *po = path_in(pp, "plane.h5"), *pc = path_in(pp, REPORT_PLANE_CSV),
         *pd = path_in(pp, "plane"), *so = path_in(pp, "sizes.h5"),
         *sc = path_in(pp, REPORT_SIZES_CSV), *sd = path_in(pp, "sizes");
    if (!po || !pc || !pd || !so || !sc || !sd)
        return cli_runtime_error("out of memory");
    int f = pp->full;
    char *t = f ? "200" : "100", *w = f ? "150:200" : "80:100";
    plan(pp, k, "plane", "Extension B (ours): the basins over the coupling",
         "The basin stability of the ring (the fraction of (start, realisation) pairs that end "
         "in the ring) over the (a, &sigma;) plane at &mu; = 2, N = 50, with the mean field's "
         "bifurcation curves at &mu; = 2; right, P(ring | &sigma;) of some couplings.",
         (char *[]){"sweep",
                    "-a",
                    f ? "0.4:3.2:15" : "0.4:3.2:8",
                    "--sigma",
                    f ? "0:0.6:13" : "0:0.6:7",
                    "--ics",
                    f ? "5" : "2",
                    "-R",
                    f ? "3" : "2",
                    "--t-end",
                    t,
                    "--window",
                    w,
                    "--output",
                    po,
                    "--points-csv",
                    pc,
                    "--plot-dir",
                    pd,
                    "--size",
                    "double",
                    "--force",
                    "--quiet",
                    NULL},
         NULL);
    plan(pp, k + 1, "sizes", "Extension C (ours): the basins by swarm size",
         "The basin stability of the ring against &sigma; for several N (a = 2, &mu; = 2).",
         (char *[]){"sweep",
                    "-N",
                    f ? "20,50,150,500" : "20,50,150",
                    "--sigma",
                    f ? "0:0.3:11" : "0:0.3:7",
                    "--ics",
                    f ? "3" : "2",
                    "-R",
                    "2",
                    "--t-end",
                    t,
                    "--window",
                    w,
                    "--output",
                    so,
                    "--points-csv",
                    sc,
                    "--plot-dir",
                    sd,
                    "--size",
                    "single",
                    "--force",
                    "--quiet",
                    NULL},
         NULL);
    return 0;
}

/* The conventions table's sweeps (report_transition.c) as steps first ..; the next free step. */
static int plan_conventions(paper *pp, size_t first, size_t *next) {
    *next = first;
    for (size_t k = 0; k < report_conventions_count(); k++) {
        char name[128];
        if (!report_conventions_planned(k, pp->full))
            continue;
        const char *words[MAX_ARGS];
        report_conventions_file(k, "ics.csv", name, sizeof name);
        char *ics = path_in(pp, name);
        report_conventions_file(k, "results.h5", name, sizeof name);
        char *output = path_in(pp, name);
        if (!ics || !output || *next >= REPORT_MAX_STEPS ||
            report_conventions_words(k, pp->full, ics, output, words, MAX_ARGS - 1) >= MAX_ARGS - 1)
            return cli_runtime_error("out of memory planning the report");
        plan(pp, (*next)++, "conventions", "Conventions that move the transition", "",
             (char *const *)words, NULL);
    }
    return 0;
}

/* The steps of "What the stable solutions are" (report_waves.c) as first ..; the next free
 * step. Each writes its JSON on stdout into DIR. */
static int plan_waves(paper *pp, size_t first, size_t *next) {
    *next = first;
    for (size_t k = 0; k < report_waves_nsteps(pp->full); k++) {
        char name[64];
        const char *words[MAX_ARGS];
        report_waves_file(k, pp->full, name, sizeof name);
        char *out = path_in(pp, name);
        if (!out || *next >= REPORT_MAX_STEPS ||
            report_waves_words(k, pp->full, "50", words, MAX_ARGS - 1) >= MAX_ARGS - 1)
            return cli_runtime_error("out of memory planning the report");
        plan(pp, (*next)++, k < report_waves_nwaves(pp->full) ? "waves" : "lyap",
             "What the stable solutions are", "", (char *const *)words, out);
    }
    return 0;
}

/* The five steps of the paper, the basins, then those beyond it; 0, or a runtime exit code when
 * out of memory. */
static int plan_all(paper *pp) {
    char *bif = path_in(pp, "bifurcation.png"), *bifj = path_in(pp, REPORT_BIFURCATION_JSON),
         *fig1 = path_in(pp, "fig1.png"), *fig1j = path_in(pp, REPORT_ATTRACTORS_JSON),
         *cont = path_in(pp, REPORT_CONTINUATION_CSV), *sw = path_in(pp, REPORT_SWEEP_H5),
         *swc = path_in(pp, "fig2_runs.csv"), *swp = path_in(pp, "fig2_points.csv"),
         *mov = path_in(pp, "movie.mp4"), *movc = path_in(pp, REPORT_MOVIE_CSV);
    if (!bif || !bifj || !fig1 || !fig1j || !cont || !sw || !swc || !swp || !mov || !movc)
        return cli_runtime_error("out of memory");
    char *sig = pp->full ? "0:0.5:100" : "0:0.5:21", *reals = pp->full ? "100" : "10";
    char *csig = pp->full ? "0:0.5:26" : "0:0.5:11", *ct = pp->full ? "100" : "60";
    char *dir = (char *)pp->dir;
    plan(pp, 0, "bifurcation", "Bifurcations of the mean field (Fig. \"Bifurcations\")",
         "Hopf (blue) and pitchfork (vermillion) curves in the (a, &mu;) plane for "
         "&sigma; = 0, 0.2, 0.4, 0.6: the paper's Gaussian approximation (solid) and the exact "
         "transform of the truncated Gaussian (dashed). Each panel's curves are computed for a up "
         "to 1.15 a<sub>+</sub> of the paper's ZFH formula (a &le; 5 at &sigma; = 0): a curve "
         "that stops inside a panel ends there, at the edge of its computation, not at a "
         "bifurcation. Panels (b)-(d) share one abscissa so that the &sigma; can be compared; "
         "(a), &sigma; = 0, keeps its own (0 - 5), since on theirs its curves would fill a "
         "tenth of the panel. Where the exact ZFH point coincides with the formula's it is the "
         "blue centre of the black disc.",
         (char *[]){"bifurcation", "--sigma", "0,0.2,0.4,0.6", "--size", "double", "--plot", bif,
                    "--all-formats", "--json", "--force", NULL},
         bifj);
    plan(pp, 1, "fig1", "Fig. 1: the two attractors",
         "a = 2, &mu; = 2, &sigma; = 0.15, N = 150, t = 300: delay seeds are searched until one "
         "run ends rotating (a: snapshots at t = 297.6, 298.8, 300 in vermillion, green, blue) "
         "and one in the ring (b).",
         (char *[]){"attractors", "--plot", fig1, "--size", "double", "--all-formats", "--json",
                    "--quiet", "--force", NULL},
         fig1j);
    plan(pp, 2, "continuation", "Continuation runs", "",
         (char *[]){"continue", "--sigma", csig, "--t-step", ct, "--csv", cont, "--quiet",
                    "--force", NULL},
         NULL);
    plan(pp, 3, "fig2", "Fig. 2: the Monte Carlo experiment",
         "N = 50, a = 2, &mu; = 2, one fixed initial condition: (a) &lt;&delta;r&gt; of every run "
         "against &sigma; with the continuation runs dashed (lower: started near the rotating "
         "state, upper: near the ring), (b) P(ring | &sigma;) with 95% Wilson intervals.",
         (char *[]){"sweep", "--sigma",      sig,       "-R",
                    reals,   "--output",     sw,        "--csv",
                    swc,     "--points-csv", swp,       "--plot-dir",
                    dir,     "--size",       "single",  "--continuation",
                    cont,    "--force",      "--quiet", NULL},
         NULL);
    plan(pp, 4, "movie", "The movie (appendix)",
         "&sigma; = 0.1 (left) and 0.3 (right), &mu; = 2, N = 50, t from 0 to 45, the same "
         "initial condition in both.",
         (char *[]){"movie", "--output", mov, "--csv", movc, "--quiet", "--force", NULL}, NULL);
    size_t next = 0;
    if (plan_fig1_view(pp, 5) || plan_basins(pp, 8) || plan_paperlike(pp, 9) ||
        plan_plane_sizes(pp, 10) || plan_conventions(pp, 12, &next) || plan_waves(pp, next, &next))
        return DS_EXIT_RUNTIME;
    return plan_beyond(pp, next);
}

/* Runs step k; its stderr goes to an anonymous file whose last line is shown when it fails. */
static void run_step(paper *pp, size_t k) {
    report_step *s = &pp->v.steps[k];
    plan_step *ps = &pp->plan[k];
    char msg[512], last[512] = "", line[512];
    FILE *err = tmpfile();
    cli_spawn_io io = cli_spawn_io_default();
    io.stdout_path = ps->stdout_path ? ps->stdout_path : "/dev/null";
    io.stderr_fd = err ? fileno(err) : -1;
    free(s->cmdline);
    s->cmdline = cli_argv_string(ps->argv);
    if (!pp->quiet)
        fprintf(stderr, "paper: %s\n", s->cmdline ? s->cmdline : ps->argv[1]);
    double t0 = cli_wall_time();
    ps->argv[0] = (char *)pp->self;
    s->rc = cli_run(ps->argv, &io, 1, msg, sizeof msg);
    ps->argv[0] = "delayswarm";
    s->seconds = cli_wall_time() - t0;
    if (s->rc == -1)
        snprintf(last, sizeof last, "%s", msg);
    for (rewind(err); err && fgets(line, sizeof line, err);)
        if (line[strspn(line, " \r\n")])
            snprintf(last, sizeof last, "%.*s", (int)strcspn(line, "\r\n"), line);
    if (err)
        fclose(err);
    if (!pp->quiet)
        fprintf(stderr, "paper:   %s in %.1f s%s%s\n", s->rc ? "FAILED" : "done", s->seconds,
                s->rc && last[0] ? ": " : "", s->rc ? last : "");
}

/* The sweep step (k): resumes the journal an interrupted earlier paper left, and when that
 * journal cannot be resumed (exit 2), removes it and runs the sweep afresh. */
static void run_sweep(paper *pp, size_t k) {
    plan_step *ps = &pp->plan[k];
    size_t force = 0;
    char *journal = path_in(pp, REPORT_SWEEP_H5 ".journal");
    struct stat sb;
    while (ps->argv[force] && strcmp(ps->argv[force], "--force") != 0)
        force++;
    if (!journal || !ps->argv[force] || stat(journal, &sb) != 0) {
        run_step(pp, k);
        return;
    }
    if (!pp->quiet)
        fprintf(stderr, "paper: resuming the interrupted sweep of '%s'\n", journal);
    ps->argv[force] = "--resume";
    run_step(pp, k);
    if (pp->v.steps[k].rc == DS_EXIT_USAGE && !cli_interrupted()) {
        if (!pp->quiet)
            fprintf(stderr, "paper: the journal cannot be resumed; removed, the sweep restarts\n");
        unlink(journal);
        ps->argv[force] = "--force";
        run_step(pp, k);
    }
}

/* The delay seeds of Fig. 1's rotating and ring runs from the attractors step's JSON (kept as
 * planned, 1 and 2, when it found none). */
static void fig1_seeds(paper *pp) {
    char *found = path_in(pp, REPORT_ATTRACTORS_JSON);
    if (found)
        report_read_attractors(found, &pp->v);
    if (pp->v.rot_seed >= 0 && isfinite(pp->v.rot_seed))
        snprintf(pp->rot_word, sizeof pp->rot_word, "%.0f", pp->v.rot_seed);
    if (pp->v.ring_seed >= 0 && isfinite(pp->v.ring_seed))
        snprintf(pp->ring_word, sizeof pp->ring_word, "%.0f", pp->v.ring_seed);
}

/* Runs every step; 0, or the exit code after an interruption (message printed). */
static int run_all(paper *pp) {
    double t0 = cli_wall_time();
    for (size_t k = 0; k < pp->v.nsteps; k++) {
        char point[64];
        snprintf(point, sizeof point, "paper:%s", pp->v.steps[k].id); /* DS_TEST_SIGNAL_AT */
        cli_test_point(point);
        if (!strcmp(pp->v.steps[k].id, "fig1run") && !strcmp(pp->v.steps[k - 1].id, "movie"))
            fig1_seeds(pp);                            /* the seeds the attractors step found */
        if (!strcmp(pp->v.steps[k].id, "paperlike")) { /* the start the basins step found */
            char *ics = path_in(pp, REPORT_BASINS_CSV);
            if (ics)
                report_basins_read(ics, &pp->v);
            pp->v.paperlike_seed = report_paperlike_choose(&pp->v);
            snprintf(pp->seed_word, sizeof pp->seed_word, "%llu",
                     (unsigned long long)pp->v.paperlike_seed);
        }
        if (!cli_interrupted() && !strcmp(pp->v.steps[k].id, "fig2"))
            run_sweep(pp, k);
        else if (!cli_interrupted())
            run_step(pp, k);
        if (cli_interrupted())
            return cli_runtime_error("paper: interrupted during '%s'; no index.html was written%s",
                                     pp->plan[k].argv[1],
                                     !strcmp(pp->v.steps[k].id, "fig2") && pp->v.steps[k].rc
                                         ? " (the next paper resumes the sweep)"
                                         : "");
    }
    pp->v.wall = cli_wall_time() - t0;
    return 0;
}

/* Reads the results and writes index.html through index.html.tmp. */
static int write_page(paper *pp) {
    char *final = path_in(pp, "index.html"), *tmp = NULL;
    if (!final)
        return cli_runtime_error("out of memory");
    report_read(pp->dir, &pp->v);
    if (report_beyond_figures(pp->dir, &pp->v) != 0 && !pp->quiet)
        fprintf(stderr, "paper: a figure of \"Beyond the paper\" could not be drawn (marked on "
                        "the page)\n");
    if (report_waves_figure(pp->dir, &pp->v) != 0 && !pp->quiet)
        fprintf(stderr, "paper: the figure of \"What the stable solutions are\" could not be "
                        "drawn\n");
    FILE *f = cli_atomic_open("--out", final, &tmp);
    if (!f)
        return DS_EXIT_RUNTIME;
    int ok = report_html_write(f, &pp->v) == 0 && !cli_interrupted();
    int rc = cli_atomic_close(f, "--out", final, tmp, ok);
    if (!ok)
        return cli_interrupted()
                   ? cli_runtime_error("paper: interrupted; no index.html was written")
                   : cli_runtime_error("--out: cannot write '%s'", final);
    if (rc)
        return rc;
    size_t failed = 0;
    for (size_t k = 0; k < pp->v.nsteps; k++)
        failed += pp->v.steps[k].rc != 0;
    if (!pp->quiet)
        fprintf(stderr, "paper: wrote %s (%.0f s)%s\n", final, pp->v.wall,
                failed ? "; some steps failed (marked on the page)" : "");
    return failed ? DS_EXIT_RUNTIME : 0;
}

/* The options, the output directory and this executable's path. */
static int setup(paper *pp, int argc, char **argv, char *self, size_t self_len) {
    paper_options o = {.out = "out"};
    cli_run_opts r;
    cli_run_opts_default(&r);
    void *bases[] = {&o, &r};
    int rc = cli_parse(&cli_cmd_paper, bases, argc, argv, NULL);
    if (rc)
        return rc == CLI_HELP_SHOWN ? -1 : rc;
    if (o.quick && o.full)
        return cli_usage_error("--full", "cannot be combined with --quick");
    if (mkdir(o.out, 0777) != 0 && errno != EEXIST)
        return cli_usage_error("--out", "cannot create '%s': %s", o.out, strerror(errno));
    pp->dir = o.out;
    pp->full = o.full;
    pp->quiet = r.quiet;
    pp->v.full = o.full;
    char *probe = path_in(pp, "index.html");
    if (!probe || cli_check_writable("--out", probe))
        return probe ? DS_EXIT_USAGE : cli_runtime_error("out of memory");
    ssize_t len = readlink("/proc/self/exe", self, self_len - 1);
    if (len <= 0)
        return cli_runtime_error("cannot find my own executable (/proc/self/exe)");
    self[len] = '\0';
    pp->self = self;
    return 0;
}

int cmd_paper(int argc, char **argv) {
    static char self[4096];
    paper pp;
    memset(&pp, 0, sizeof pp);
    report_values_init(&pp.v);
    int rc = setup(&pp, argc, argv, self, sizeof self);
    /* The children (this program's commands) die with the paper even when it is killed -9
     * (main.c: die_with_parent): none goes on writing into the output directory. */
    char pid[32];
    snprintf(pid, sizeof pid, "%ld", (long)getpid());
    if (!rc && setenv("DS_DIE_WITH_PARENT", pid, 1) != 0)
        rc = cli_runtime_error("out of memory");
    if (rc == -1)
        rc = DS_EXIT_OK;
    else if (!rc && !(rc = plan_all(&pp)) && !(rc = run_all(&pp)))
        rc = write_page(&pp);
    report_values_free(&pp.v);
    for (size_t k = 0; k < pp.npaths; k++)
        free(pp.paths[k]);
    return rc;
}
