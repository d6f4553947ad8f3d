/*
 * runio.c - one simulation run as the command line performs it (see runio.h).
 */
#include "runio.h"
#include "util.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static volatile sig_atomic_t interrupted_flag;

static void on_signal(int sig) {
    (void)sig;
    interrupted_flag = 1;
}

void cli_catch_signals(void) {
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int cli_interrupted(void) {
    return interrupted_flag != 0;
}

double cli_wall_time(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_begin(cli_progress *pr, const char *label, int quiet) {
    pr->quiet = quiet;
    pr->tty = isatty(STDERR_FILENO);
    pr->start = pr->last = cli_wall_time();
    pr->last_decile = 0;
    pr->label = label;
    pr->unit = NULL;
    pr->done = pr->total = 0;
}

void cli_progress_items(cli_progress *pr, size_t done, size_t total, const char *unit) {
    pr->unit = unit;
    pr->done = done;
    pr->total = total;
    cli_progress_update(pr, total ? (double)done / (double)total : 1.0);
}

void cli_progress_update(cli_progress *pr, double fraction) {
    if (pr->quiet)
        return;
    double now = cli_wall_time();
    double el = now - pr->start;
    double left = fraction > 0.0 ? el * (1.0 - fraction) / fraction : 0.0;
    if (pr->tty) {
        if (now - pr->last < 0.2 && fraction < 1.0)
            return;
        pr->last = now;
        int w = 30, filled = (int)(fraction * w);
        fprintf(stderr, "\r%s [", pr->label);
        for (int q = 0; q < w; q++)
            fputc(q < filled ? '#' : '.', stderr);
        fprintf(stderr, "] %5.1f%%", 100.0 * fraction);
        if (pr->unit && el > 0.0)
            fprintf(stderr, "  %zu/%zu %s, %.1f %s/s", pr->done, pr->total, pr->unit,
                    (double)pr->done / el, pr->unit);
        fprintf(stderr, "  %.0fs left ", left);
        fflush(stderr);
    } else {
        int dec = (int)(fraction * 10.0);
        if (dec > pr->last_decile && now - pr->start > 2.0) {
            pr->last_decile = dec;
            fprintf(stderr, "%s: %3d%% after %.1fs, %.0fs left\n", pr->label, dec * 10, el, left);
        }
    }
}

void cli_progress_end(cli_progress *pr) {
    if (!pr->quiet && pr->tty)
        fputc('\n', stderr);
}

int cli_check_writable(const char *option, const char *path) {
    size_t len = strlen(path) + 32;
    char *probe = malloc(len);
    if (!probe)
        return cli_runtime_error("out of memory");
    snprintf(probe, len, "%s.probe%ld", path, (long)getpid());
    FILE *f = fopen(probe, "w");
    int rc = 0;
    if (!f)
        rc = cli_usage_error(option, "cannot write '%s': %s", path, strerror(errno));
    else {
        fclose(f);
        remove(probe);
    }
    free(probe);
    return rc;
}

int cli_write_final_csv(const char *path, size_t n, const double *r, const double *v) {
    size_t len = strlen(path) + 8;
    char *tmp = malloc(len);
    if (!tmp)
        return cli_runtime_error("out of memory");
    snprintf(tmp, len, "%s.tmp", path);
    FILE *f = fopen(tmp, "w");
    int rc = 0;
    if (!f) {
        rc = cli_runtime_error("--final: cannot write '%s': %s", path, strerror(errno));
        goto cleanup;
    }
    for (size_t i = 0; i < n; i++)
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", r[2 * i], r[2 * i + 1], v[2 * i], v[2 * i + 1]);
    if (fclose(f) != 0 || rename(tmp, path) != 0) {
        rc = cli_runtime_error("--final: cannot write '%s': %s", path, strerror(errno));
        remove(tmp);
    }
cleanup:
    free(tmp);
    return rc;
}

void run_options_default(run_options *o) {
    memset(o, 0, sizeof *o);
    o->p = ds_params_default();
    o->cp = ds_classify_params_default();
    o->t_end = 300.0;
    o->every = 10;
    o->nsnap = 3;
    o->snap_spacing = 1.2;
}

/* Maps the field name that starts a ds_params_check message to the command-line option. */
static const char *option_of(const char *msg) {
    static const struct {
        const char *field, *option;
    } map[] = {
        {"n:", "--agents"},       {"a:", "--coupling"},          {"dt:", "--dt"},
        {"box:", "--box"},        {"threads:", "--threads"},     {"mu:", "--mu"},
        {"sigma:", "--sigma"},    {"delay-min:", "--delay-min"}, {"delay-max:", "--delay-max"},
        {"delays:", "--delays"},  {"initial:", "--initial"},     {"window:", "--window"},
        {"history:", "--history"}};
    for (size_t q = 0; q < sizeof map / sizeof map[0]; q++)
        if (!strncmp(msg, map[q].field, strlen(map[q].field)))
            return map[q].option;
    return NULL;
}

typedef struct {
    const run_options *o;
    ds_h5md *h5;
    ds_status h5_status;
    cli_progress pr;
    uint64_t k0, k_end;
    uint64_t snap_k[16];
    double *snap_pos; /* nsnap * n * 2 */
    double snap_t[16];
    size_t nsnap_taken;
} run_ctx;

static int on_step(void *vctx, const ds_swarm *s) {
    run_ctx *c = vctx;
    uint64_t k = ds_swarm_step_count(s);
    if (c->h5 && (k % c->o->every == 0 || k == c->k_end)) {
        c->h5_status = ds_h5md_write_frame(c->h5, s);
        if (c->h5_status != DS_OK)
            return 1;
    }
    if (c->snap_pos)
        for (size_t q = 0; q < c->o->nsnap; q++)
            if (k == c->snap_k[q]) {
                ds_swarm_positions(s, c->snap_pos + q * ds_swarm_n(s) * 2);
                c->snap_t[q] = ds_swarm_time(s);
                c->nsnap_taken = q + 1;
            }
    if (c->k_end > c->k0 && (k & 63) == 0)
        cli_progress_update(&c->pr, (double)(k - c->k0) / (double)(c->k_end - c->k0));
    return cli_interrupted();
}

/* Loads and checks the delay matrix and initial state files into p. */
static int load_inputs(const run_options *o, ds_params *p, int n_given, double **delays,
                       double **initial) {
    char msg[512];
    size_t rows, cols;
    if (o->delays_path) {
        ds_status st = ds_csv_read(o->delays_path, 0, delays, &rows, &cols, msg, sizeof msg);
        if (st != DS_OK)
            return cli_usage_error("--delays", "%s", msg);
        if (rows != cols)
            return cli_usage_error("--delays", "%s: the matrix is %zu x %zu, not square",
                                   o->delays_path, rows, cols);
        if (n_given && rows != p->n)
            return cli_usage_error("--delays", "%s: %zu x %zu matrix for %zu agents",
                                   o->delays_path, rows, cols, p->n);
        p->n = rows;
        for (size_t i = 0; i < rows; i++) {
            if ((*delays)[i * rows + i] != 0.0)
                return cli_usage_error("--delays", "%s: diagonal entry %zu is %g, not 0",
                                       o->delays_path, i + 1, (*delays)[i * rows + i]);
            for (size_t j = 0; j < rows; j++) {
                double t = (*delays)[i * rows + j];
                if (t < 0.0)
                    return cli_usage_error("--delays", "%s: row %zu, column %zu: negative delay %g",
                                           o->delays_path, i + 1, j + 1, t);
                if (!p->allow_asymmetric && t != (*delays)[j * rows + i])
                    return cli_usage_error(
                        "--delays",
                        "%s: not symmetric at row %zu, column %zu (%g vs %g); pass "
                        "--allow-asymmetric to accept it",
                        o->delays_path, i + 1, j + 1, t, (*delays)[j * rows + i]);
            }
        }
        p->delay.kind = DS_DELAY_MATRIX;
        p->delay_matrix = *delays;
    }
    if (o->initial_path) {
        double *raw = NULL;
        ds_status st = ds_csv_read(o->initial_path, 0, &raw, &rows, &cols, msg, sizeof msg);
        if (st != DS_OK)
            return cli_usage_error("--initial", "%s", msg);
        if (cols != 2 && cols != 4) {
            free(raw);
            return cli_usage_error("--initial", "%s: %zu columns; expected x,y or x,y,vx,vy",
                                   o->initial_path, cols);
        }
        if ((n_given || o->delays_path) && rows != p->n) {
            free(raw);
            return cli_usage_error("--initial", "%s: %zu agents, but the run has %zu",
                                   o->initial_path, rows, p->n);
        }
        p->n = rows;
        *initial = calloc(rows * 4, sizeof **initial);
        if (!*initial) {
            free(raw);
            return cli_runtime_error("out of memory");
        }
        for (size_t i = 0; i < rows; i++)
            for (size_t q = 0; q < cols; q++)
                (*initial)[4 * i + q] = raw[i * cols + q];
        free(raw);
        p->initial = *initial;
    }
    return 0;
}

static void write_json(const run_options *o, const ds_swarm *s, const ds_summary *sm,
                       ds_stop_reason reason, double wall) {
    const ds_params *p = ds_swarm_params(s);
    ds_observables ob;
    ds_swarm_observe(s, &ob);
    cli_json j;
    cli_json_begin(&j, stdout);
    cli_json_num(&j, "mean_distance", sm->mean_distance);
    cli_json_num(&j, "mean_distance_ring", 1.0 / sqrt(p->a));
    cli_json_str(&j, "state", ds_state_name(sm->state));
    cli_json_num(&j, "com_speed", sm->com_speed);
    cli_json_num(&j, "polarization", sm->polarization);
    cli_json_num(&j, "angular_momentum", sm->angular_momentum);
    cli_json_num(&j, "mean_speed", sm->mean_speed);
    cli_json_num(&j, "final_time", ds_swarm_time(s));
    cli_json_int(&j, "steps", (long long)ds_swarm_step_count(s));
    cli_json_str(&j, "stop_reason", ds_stop_reason_name(reason));
    cli_json_array(&j, "window");
    cli_json_num(&j, NULL, sm->t1);
    cli_json_num(&j, NULL, sm->t2);
    cli_json_array_end(&j);
    cli_json_object(&j, "final");
    cli_json_num(&j, "mean_distance", ob.mean_distance);
    cli_json_num(&j, "com_speed", hypot(ob.com_vel[0], ob.com_vel[1]));
    cli_json_num(&j, "polarization", ob.polarization);
    cli_json_num(&j, "angular_momentum", ob.angular_momentum);
    cli_json_int(&j, "n_ccw", (long long)ob.n_ccw);
    cli_json_int(&j, "n_cw", (long long)ob.n_cw);
    cli_json_array(&j, "com");
    cli_json_num(&j, NULL, ob.com[0]);
    cli_json_num(&j, NULL, ob.com[1]);
    cli_json_array_end(&j);
    cli_json_object_end(&j);
    cli_json_object(&j, "parameters");
    cli_json_int(&j, "N", (long long)p->n);
    cli_json_num(&j, "a", p->a);
    cli_json_str(&j, "delays", p->delay.kind == DS_DELAY_MATRIX ? "matrix" : "truncated_gaussian");
    cli_json_num(&j, "mu", p->delay.mu);
    cli_json_num(&j, "sigma", p->delay.sigma);
    cli_json_num(&j, "delay_min", p->delay.lower);
    cli_json_num(&j, "delay_max", p->delay.upper);
    cli_json_num(&j, "delay_mean_expected", ds_delay_dist_mean(&p->delay));
    cli_json_num(&j, "delay_mean_sample", ds_swarm_delay_mean(s));
    cli_json_num(&j, "dt", p->dt);
    cli_json_num(&j, "t_end", o->t_end);
    cli_json_int(&j, "seed", (long long)p->seed);
    cli_json_int(&j, "delay_seed", (long long)p->delay_seed);
    cli_json_num(&j, "box", p->box);
    cli_json_str(&j, "history", p->history == DS_HISTORY_LINEAR ? "linear" : "constant");
    cli_json_int(&j, "threads", p->threads);
    cli_json_object_end(&j);
    cli_json_num(&j, "wall_time", wall);
    cli_json_str(&j, "version", ds_version_string());
    cli_json_end(&j);
}

int run_simulation(const run_options *o) {
    int rc = DS_EXIT_USAGE;
    ds_params p = o->p;
    double *delays = NULL, *initial = NULL;
    ds_swarm *s = NULL;
    run_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    ctx.o = o;
    char msg[512];
    ds_status st;

    if ((rc = load_inputs(o, &p, o->n_given, &delays, &initial)) != 0)
        goto cleanup;
    rc = DS_EXIT_USAGE;
    if (!isfinite(o->t_end) || o->t_end < 0.0) {
        cli_usage_error("--t-end", "must be finite and >= 0, got %g", o->t_end);
        goto cleanup;
    }
    if (ds_params_check(&p, msg, sizeof msg) != DS_OK) {
        const char *opt = option_of(msg);
        const char *colon = strchr(msg, ':');
        cli_usage_error(opt, "%s", opt && colon ? colon + 2 : msg);
        goto cleanup;
    }
    if (o->window_given && p.window_t2 > o->t_end) {
        cli_usage_error("--window", "T2 = %g lies beyond --t-end %g", p.window_t2, o->t_end);
        goto cleanup;
    }
    size_t need = ds_params_memory_estimate(&p);
    if (p.max_memory == 0) {
        long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
        p.max_memory = pages > 0 && page > 0 ? (size_t)pages * (size_t)page : SIZE_MAX;
    }
    if (need > p.max_memory) {
        cli_usage_error(o->p.max_memory ? "--max-memory" : "--agents",
                        "the run needs an estimated %.2f GB, more than the %.2f GB allowed "
                        "(physical memory, or --max-memory)",
                        (double)need / 1073741824.0, (double)p.max_memory / 1073741824.0);
        goto cleanup;
    }
    if (o->plot && cli_check_figure_path("--plot", o->plot))
        goto cleanup;
    if (o->output && !cli_has_ext(o->output, ".h5")) {
        cli_usage_error("--output", "'%s': the trajectory file must end in .h5", o->output);
        goto cleanup;
    }
    if ((o->output && cli_check_writable("--output", o->output)) ||
        (o->final_path && cli_check_writable("--final", o->final_path)) ||
        (o->plot && cli_check_writable("--plot", o->plot)))
        goto cleanup;

    if (o->checkpoint && cli_check_writable("--checkpoint", o->checkpoint))
        goto cleanup;
    rc = DS_EXIT_RUNTIME;
    if (o->restart) {
        st = ds_swarm_checkpoint_load(o->restart, &s);
        if (st != DS_OK) {
            rc = DS_EXIT_USAGE;
            cli_usage_error("--restart", "cannot continue from '%s': %s", o->restart,
                            st == DS_ERR_FORMAT ? "not a delayswarm checkpoint, or damaged"
                                                : ds_strerror(st));
            goto cleanup;
        }
        if (ds_swarm_time(s) > o->t_end + 0.5 * ds_swarm_params(s)->dt) {
            rc = cli_usage_error("--t-end", "%g is before the checkpoint's time %g", o->t_end,
                                 ds_swarm_time(s));
            goto cleanup;
        }
        ds_swarm_set_threads(s, o->p.threads);
        p = *ds_swarm_params(s);
    } else {
        st = ds_swarm_create(&p, &s);
    }
    if (st != DS_OK) {
        rc = cli_exit_code(st);
        fprintf(stderr, "delayswarm: cannot create the swarm: %s\n", ds_strerror(st));
        goto cleanup;
    }
    const size_t n = p.n;
    ctx.k0 = 0;
    ctx.k_end = (uint64_t)floor(o->t_end / p.dt + 0.5);
    if (o->plot) {
        ctx.snap_pos = calloc(o->nsnap * n * 2, sizeof *ctx.snap_pos);
        if (!ctx.snap_pos) {
            cli_runtime_error("out of memory");
            goto cleanup;
        }
        for (size_t q = 0; q < o->nsnap; q++) {
            double back = (double)(o->nsnap - 1 - q) * o->snap_spacing / p.dt;
            uint64_t b = (uint64_t)floor(back + 0.5);
            ctx.snap_k[q] = b > ctx.k_end ? 0 : ctx.k_end - b;
            if (ctx.snap_k[q] == 0) {
                ds_swarm_positions(s, ctx.snap_pos + q * n * 2);
                ctx.nsnap_taken = q + 1;
            }
        }
    }
    if (o->output) {
        st = ds_h5md_create(o->output, s, &ctx.h5);
        if (st == DS_OK)
            st = ds_h5md_write_frame(ctx.h5, s);
        if (st != DS_OK) {
            cli_runtime_error("--output: cannot write '%s': %s", o->output, ds_strerror(st));
            goto cleanup;
        }
    }
    cli_catch_signals();
    cli_progress_begin(&ctx.pr, "simulate", o->quiet);
    double t0 = cli_wall_time();
    ds_stop_reason reason = DS_STOP_NONE;
    st = ds_swarm_integrate(s, o->t_end, on_step, &ctx, &reason);
    double wall = cli_wall_time() - t0;
    cli_progress_end(&ctx.pr);
    if (st != DS_OK) {
        cli_runtime_error("integration failed: %s", ds_strerror(st));
        goto cleanup;
    }
    if (ctx.h5_status != DS_OK) {
        cli_runtime_error("--output: writing '%s' failed: %s", o->output,
                          ds_strerror(ctx.h5_status));
        goto cleanup;
    }
    ds_summary sm;
    st = ds_swarm_summary(s, &o->cp, &sm);
    if (st != DS_OK) {
        cli_runtime_error("summary failed: %s", ds_strerror(st));
        goto cleanup;
    }
    if (ctx.h5) {
        int keep = reason != DS_STOP_INTERRUPTED;
        if (keep && ds_swarm_step_count(s) % o->every != 0 && ds_swarm_step_count(s) != ctx.k_end)
            ds_h5md_write_frame(ctx.h5, s); /* the state at divergence */
        st = ds_h5md_close(ctx.h5, &sm, reason, keep);
        ctx.h5 = NULL;
        if (st != DS_OK) {
            cli_runtime_error("--output: cannot finish '%s': %s", o->output, ds_strerror(st));
            goto cleanup;
        }
    }
    if (reason == DS_STOP_INTERRUPTED) {
        cli_runtime_error("interrupted at t = %g; no output files were written", ds_swarm_time(s));
        goto cleanup;
    }
    if (o->checkpoint && (st = ds_swarm_checkpoint_save(s, o->checkpoint)) != DS_OK) {
        cli_runtime_error("--checkpoint: cannot write '%s': %s", o->checkpoint, ds_strerror(st));
        goto cleanup;
    }
    double *r = malloc(n * 2 * sizeof *r), *v = malloc(n * 2 * sizeof *v);
    if (!r || !v) {
        free(r);
        free(v);
        cli_runtime_error("out of memory");
        goto cleanup;
    }
    ds_swarm_positions(s, r);
    ds_swarm_velocities(s, v);
    int orc = 0;
    if (o->final_path)
        orc = cli_write_final_csv(o->final_path, n, r, v);
    if (!orc && o->plot) {
        size_t taken = ctx.nsnap_taken ? ctx.nsnap_taken : 1;
        if (!ctx.nsnap_taken) {
            memcpy(ctx.snap_pos, r, n * 2 * sizeof *r);
            ctx.snap_t[0] = ds_swarm_time(s);
        }
        char title[256];
        snprintf(title, sizeof title, "N=%zu a=%g #gm=%g #gs=%g: %s (<#gdr>=%.3f)", n, p.a,
                 p.delay.mu, p.delay.sigma, ds_state_name(sm.state), sm.mean_distance);
        ds_snapshot_plot pl = {.n = n,
                               .nsnap = taken,
                               .pos = ctx.snap_pos,
                               .vel = v,
                               .times = ctx.snap_t,
                               .title = title,
                               .width = 0,
                               .height = 0};
        st = ds_plot_snapshots(o->plot, &pl);
        if (st != DS_OK)
            orc = cli_runtime_error("--plot: cannot draw '%s': %s", o->plot, ds_strerror(st));
    }
    if (o->json)
        write_json(o, s, &sm, reason, wall);
    free(r);
    free(v);
    if (orc) {
        rc = orc;
        goto cleanup;
    }
    if (reason == DS_STOP_DIVERGED) {
        cli_runtime_error("the run diverged at t = %g (a position or velocity became NaN/inf)",
                          ds_swarm_time(s));
        goto cleanup;
    }
    if (!o->quiet && !o->json)
        fprintf(stderr, "state %s, <dr> = %.6g (1/sqrt(a) = %.6g), COM speed %.6g, t = %g\n",
                ds_state_name(sm.state), sm.mean_distance, 1.0 / sqrt(p.a), sm.com_speed,
                ds_swarm_time(s));
    rc = DS_EXIT_OK;
cleanup:
    ds_h5md_free(ctx.h5);
    ds_swarm_free(s);
    free(ctx.snap_pos);
    free(delays);
    free(initial);
    return rc;
}
