/*
 * cmd_sweep.c - `delayswarm sweep` (the Monte Carlo experiment of Fig. 2: parameter points times
 * delay realisations, on threads, across MPI ranks or in shards, resumable) and `delayswarm
 * merge` (joins shard results).
 *
 * Durability: every finished run is appended to OUTPUT.journal as one checksummed line and
 * flushed to disk before the next is started, so a sweep killed at any moment (kill -9 included)
 * loses no finished run; `--resume` reads the journal, drops a torn last line, and redoes only
 * what is missing. The results files are written from the journal at the end, under temporary
 * names renamed when complete, so they are never half-written.
 */
#include "commands.h"
#include "runio.h"
#include "util.h"

#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif
#ifdef DS_HAVE_MPI
#include <mpi.h>
#endif

typedef struct {
    double *N, *a, *mu, *sigma;
    size_t nN, na, nmu, nsig;
    size_t R;
    uint64_t seed, delay_seed;
    int per_run_ic;
    double box, dt, t_end, w1, w2, lower, upper;
    ds_classify_params cp;
    const char *output, *csv, *points_csv, *plot_dir, *continuation;
    int threads, resume, force, quiet;
    size_t shard_k, shard_K;
    char description[2048];
    char signature[32];
} sweep_opts;

static void sweep_help(FILE *f) {
    fprintf(f,
            "usage: delayswarm sweep [options]\n\n"
            "Runs every combination of the parameter values, each with R delay realisations,\n"
            "and records per run <dr>, the state, COM speed, polarization, seeds and wall time.\n"
            "Values are a list x,y,... or a range A:B:n (n evenly spaced values, both ends).\n"
            "Defaults are the paper's Monte Carlo experiment (Fig. 2): 100 sigma in [0, 0.5] x\n"
            "100 realisations, N = 50, a = 2, mu = 2, one fixed initial condition.\n\n"
            "  -N, --agents LIST      (default 50)\n"
            "  -a, --coupling LIST    (default 2)\n"
            "      --mu LIST          tau_0 (default 2)\n"
            "      --sigma LIST       tau_1 (default 0:0.5:100)\n"
            "      --delay-min T, --delay-max T   truncation (default 0, inf)\n"
            "  -R, --realizations R   delay realisations per point (default 100); realisation r\n"
            "                         uses delay seed DELAY_SEED + r at every point\n"
            "      --seed K           initial-condition seed (default 1)\n"
            "      --delay-seed K     first delay seed (default 1)\n"
            "      --initial-mode M   fixed (one initial condition for all runs, the paper's;\n"
            "                         default) or per-run (seed K + run index)\n"
            "      --box L, --dt H, --t-end T   as for simulate (defaults 1, 0.01, 300)\n"
            "      --window T1:T2     averaging window (default: last 20%% of the run)\n"
            "      --ring-fraction F, --speed-tol V, --alignment X   classification\n"
            "      --output FILE.h5   results (default sweep.h5); journal FILE.h5.journal\n"
            "      --csv FILE         one row per run;  --points-csv FILE  per-point aggregates\n"
            "      --plot-dir DIR     Fig. 2a and 2b (PNG and PDF) when only sigma varies\n"
            "      --continuation FILE.csv  curves (sigma,branch,mean_distance) dashed in Fig. 2a\n"
            "      --threads K        runs in parallel (default: all cores)\n"
            "      --shard k/K        only runs with index %% K == k (job arrays); see merge\n"
            "      --resume           continue an interrupted sweep from its journal\n"
            "      --force            overwrite an existing results file\n"
            "  -q, --quiet            no progress\n\n"
            "With MPI: mpirun -n K delayswarm sweep ... (rank 0 distributes runs and writes).\n"
            "Results do not depend on threads, ranks or shards (except the wall times).\n");
}

static uint64_t fnv(const char *s, uint64_t h) {
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 0x100000001b3ull;
    }
    return h;
}

static void list_desc(char *buf, size_t len, const char *name, const double *v, size_t n) {
    size_t used = strlen(buf);
    snprintf(buf + used, len - used, "%s=", name);
    for (size_t q = 0; q < n; q++) {
        used = strlen(buf);
        snprintf(buf + used, len - used, "%s%.17g", q ? "," : "", v[q]);
    }
    used = strlen(buf);
    snprintf(buf + used, len - used, ";");
}

static void make_signature(sweep_opts *o) {
    o->description[0] = '\0';
    size_t L = sizeof o->description;
    list_desc(o->description, L, "N", o->N, o->nN);
    list_desc(o->description, L, "a", o->a, o->na);
    list_desc(o->description, L, "mu", o->mu, o->nmu);
    /* A long sigma list is summarised in the description and hashed in full. */
    uint64_t h = 0xcbf29ce484222325ull;
    char tmp[64];
    for (size_t q = 0; q < o->nsig; q++) {
        snprintf(tmp, sizeof tmp, "%.17g,", o->sigma[q]);
        h = fnv(tmp, h);
    }
    size_t used = strlen(o->description);
    snprintf(o->description + used, L - used,
             "sigma=%zu values in [%.17g,%.17g];R=%zu;seed=%llu;delay_seed=%llu;ic=%s;box=%.17g;"
             "dt=%.17g;t_end=%.17g;window=%.17g:%.17g;delay_min=%.17g;delay_max=%.17g;"
             "ring_fraction=%.17g;speed_tol=%.17g;alignment=%.17g",
             o->nsig, o->sigma[0], o->sigma[o->nsig - 1], o->R, (unsigned long long)o->seed,
             (unsigned long long)o->delay_seed, o->per_run_ic ? "per-run" : "fixed", o->box, o->dt,
             o->t_end, o->w1, o->w2, o->lower, o->upper, o->cp.ring_fraction, o->cp.speed_tol,
             o->cp.alignment);
    h = fnv(o->description, h);
    snprintf(o->signature, sizeof o->signature, "%016llx", (unsigned long long)h);
}

static size_t total_runs(const sweep_opts *o) {
    return o->nN * o->na * o->nmu * o->nsig * o->R;
}

/* Parameters of run `run`: sigma varies fastest, then mu, a, N. */
static void run_params(const sweep_opts *o, int64_t run, ds_params *p, ds_run_record *rec) {
    size_t point = (size_t)run / o->R, r = (size_t)run % o->R;
    size_t is = point % o->nsig, im = (point / o->nsig) % o->nmu,
           ia = (point / o->nsig / o->nmu) % o->na, iN = point / o->nsig / o->nmu / o->na;
    *p = ds_params_default();
    p->n = (size_t)o->N[iN];
    p->a = o->a[ia];
    p->delay.mu = o->mu[im];
    p->delay.sigma = o->sigma[is];
    p->delay.lower = o->lower;
    p->delay.upper = o->upper;
    p->dt = o->dt;
    p->box = o->box;
    p->seed = o->per_run_ic ? o->seed + (uint64_t)run : o->seed;
    p->delay_seed = o->delay_seed + (uint64_t)r;
    p->window_t1 = o->w1;
    p->window_t2 = o->w2;
    p->threads = 1;
    memset(rec, 0, sizeof *rec);
    rec->run = run;
    rec->point = (int64_t)point;
    rec->realization = (int64_t)r;
    rec->n = p->n;
    rec->a = p->a;
    rec->mu = p->delay.mu;
    rec->sigma = p->delay.sigma;
    rec->seed = p->seed;
    rec->delay_seed = p->delay_seed;
}

static int stop_cb(void *ctx, const ds_swarm *s) {
    (void)ctx;
    (void)s;
    return cli_interrupted();
}

/* Returns 0 and fills rec, or 1 if interrupted, -1 on error. `inner` threads work inside the run
 * (results do not depend on it). */
static int run_one(const sweep_opts *o, int64_t run, int inner, ds_run_record *rec) {
    ds_params p;
    run_params(o, run, &p, rec);
    p.threads = inner;
    ds_swarm *s = NULL;
    double t0 = cli_wall_time();
    if (ds_swarm_create(&p, &s) != DS_OK)
        return -1;
    ds_stop_reason why = DS_STOP_NONE;
    ds_status st = ds_swarm_integrate(s, o->t_end, stop_cb, NULL, &why);
    ds_summary sm;
    if (st == DS_OK)
        st = ds_swarm_summary(s, &o->cp, &sm);
    int rc = st != DS_OK ? -1 : why == DS_STOP_INTERRUPTED ? 1 : 0;
    if (rc == 0) {
        rec->mean_distance = sm.mean_distance;
        rec->state = (int32_t)sm.state;
        rec->stop_reason = (int32_t)why;
        rec->com_speed = sm.com_speed;
        rec->polarization = sm.polarization;
        rec->angular_momentum = sm.angular_momentum;
        rec->mean_speed = sm.mean_speed;
        rec->final_time = ds_swarm_time(s);
        rec->wall_time = cli_wall_time() - t0;
    }
    ds_swarm_free(s);
    return rc;
}

/* ---------------------------------------------------------------- journal */

static int format_record(const ds_run_record *r, char *buf, size_t len) {
    int w = snprintf(buf, len,
                     "%lld,%lld,%lld,%llu,%.17g,%.17g,%.17g,%llu,%llu,%.17g,%d,%d,%.17g,%.17g,"
                     "%.17g,%.17g,%.17g,%.17g",
                     (long long)r->run, (long long)r->point, (long long)r->realization,
                     (unsigned long long)r->n, r->a, r->mu, r->sigma, (unsigned long long)r->seed,
                     (unsigned long long)r->delay_seed, r->mean_distance, r->state, r->stop_reason,
                     r->com_speed, r->polarization, r->angular_momentum, r->mean_speed,
                     r->final_time, r->wall_time);
    return w > 0 && (size_t)w < len ? w : -1;
}

static int parse_record(const char *line, ds_run_record *r) {
    long long run, point, real;
    unsigned long long n, seed, dseed;
    int state, stop, used = 0;
    int got = sscanf(line,
                     "%lld,%lld,%lld,%llu,%lf,%lf,%lf,%llu,%llu,%lf,%d,%d,%lf,%lf,%lf,%lf,%lf,"
                     "%lf%n",
                     &run, &point, &real, &n, &r->a, &r->mu, &r->sigma, &seed, &dseed,
                     &r->mean_distance, &state, &stop, &r->com_speed, &r->polarization,
                     &r->angular_momentum, &r->mean_speed, &r->final_time, &r->wall_time, &used);
    if (got != 18)
        return -1;
    r->run = run;
    r->point = point;
    r->realization = real;
    r->n = n;
    r->seed = seed;
    r->delay_seed = dseed;
    r->state = state;
    r->stop_reason = stop;
    return used;
}

typedef struct {
    FILE *f;
    char path[4096];
} journal;

static int journal_append(journal *j, const ds_run_record *r) {
    char line[1024];
    int w = format_record(r, line, sizeof line - 32);
    if (w < 0)
        return -1;
    uint64_t h = fnv(line, 0xcbf29ce484222325ull);
    if (fprintf(j->f, "%s,%016llx\n", line, (unsigned long long)h) < 0 || fflush(j->f) != 0)
        return -1;
    /* On disk before the next run starts: a kill -9 then loses at most the run in flight. */
    return fsync(fileno(j->f));
}

/* Reads a journal; keeps valid lines of this sweep's runs (marks done[]), truncates a torn tail.
 * Returns 0, or DS_EXIT_USAGE for a journal of another sweep. */
static int journal_load(const sweep_opts *o, const char *path, ds_run_record *recs,
                        unsigned char *done, size_t *ndone) {
    FILE *f = fopen(path, "r+");
    if (!f)
        return cli_usage_error("--resume", "cannot open the journal '%s': %s", path,
                               strerror(errno));
    char *line = NULL;
    size_t cap = 0;
    ssize_t got;
    long good_end = 0;
    int header = 0, rc = 0;
    while ((got = getline(&line, &cap, f)) != -1) {
        if (line[got - 1] != '\n')
            break; /* torn last line */
        if (line[0] == '#') {
            char sig[64];
            if (sscanf(line, "# signature %63s", sig) == 1) {
                if (strcmp(sig, o->signature) != 0) {
                    rc = cli_usage_error("--resume",
                                         "the journal '%s' belongs to another sweep (signature "
                                         "%s, this sweep %s)",
                                         path, sig, o->signature);
                    goto cleanup;
                }
                header = 1;
            }
            good_end = ftell(f);
            continue;
        }
        ds_run_record r;
        int used = parse_record(line, &r);
        unsigned long long h;
        if (used < 0 || sscanf(line + used, ",%llx", &h) != 1)
            break;
        line[used] = '\0';
        if (fnv(line, 0xcbf29ce484222325ull) != h)
            break;
        if (r.run >= 0 && (size_t)r.run < total_runs(o) && !done[r.run]) {
            done[r.run] = 1;
            recs[r.run] = r;
            (*ndone)++;
        }
        good_end = ftell(f);
    }
    if (!header) {
        rc = cli_usage_error("--resume", "'%s' is not a delayswarm sweep journal", path);
        goto cleanup;
    }
    fflush(f);
    if (ftruncate(fileno(f), good_end) != 0)
        rc = cli_runtime_error("cannot repair the journal '%s': %s", path, strerror(errno));
cleanup:
    free(line);
    fclose(f);
    return rc;
}

/* ---------------------------------------------------------------- outputs */

static int write_csv(const char *path, const ds_run_record *recs, const unsigned char *done,
                     size_t total) {
    char *tmp = NULL;
    FILE *f = cli_atomic_open("--csv", path, &tmp);
    if (!f)
        return DS_EXIT_RUNTIME;
    fprintf(f, "run,point,realization,N,a,mu,sigma,seed,delay_seed,mean_distance,state,com_"
               "speed,polarization,angular_momentum,mean_speed,final_time,stop_reason,wall_time\n");
    for (size_t q = 0; q < total; q++) {
        if (!done[q])
            continue;
        const ds_run_record *r = &recs[q];
        fprintf(f,
                "%lld,%lld,%lld,%llu,%.17g,%.17g,%.17g,%llu,%llu,%.17g,%s,%.17g,%.17g,%.17g,"
                "%.17g,%.17g,%s,%.6f\n",
                (long long)r->run, (long long)r->point, (long long)r->realization,
                (unsigned long long)r->n, r->a, r->mu, r->sigma, (unsigned long long)r->seed,
                (unsigned long long)r->delay_seed, r->mean_distance, ds_state_name(r->state),
                r->com_speed, r->polarization, r->angular_momentum, r->mean_speed, r->final_time,
                ds_stop_reason_name(r->stop_reason), r->wall_time);
    }
    return cli_atomic_close(f, "--csv", path, tmp, 1);
}

static int write_points_csv(const char *path, const ds_point_summary *ps, size_t np) {
    char *tmp = NULL;
    FILE *f = cli_atomic_open("--points-csv", path, &tmp);
    if (!f)
        return DS_EXIT_RUNTIME;
    fprintf(f, "point,N,a,mu,sigma,runs,ring,rotating,translating,stationary,unclassified,"
               "p_ring,p_ring_lo,p_ring_hi,p_rotating,p_rotating_lo,p_rotating_hi,"
               "mean_distance_mean,mean_distance_sd\n");
    for (size_t q = 0; q < np; q++) {
        const ds_point_summary *p = &ps[q];
        fprintf(f,
                "%lld,%llu,%.17g,%.17g,%.17g,%llu,%llu,%llu,%llu,%llu,%llu,%.17g,%.17g,%.17g,"
                "%.17g,%.17g,%.17g,%.17g,%.17g\n",
                (long long)p->point, (unsigned long long)p->n, p->a, p->mu, p->sigma,
                (unsigned long long)p->runs, (unsigned long long)p->count[DS_STATE_RING],
                (unsigned long long)p->count[DS_STATE_ROTATING],
                (unsigned long long)p->count[DS_STATE_TRANSLATING],
                (unsigned long long)p->count[DS_STATE_STATIONARY],
                (unsigned long long)p->count[DS_STATE_UNCLASSIFIED], p->p_ring, p->p_ring_lo,
                p->p_ring_hi, p->p_rot, p->p_rot_lo, p->p_rot_hi, p->md_mean, p->md_sd);
    }
    return cli_atomic_close(f, "--points-csv", path, tmp, 1);
}

/* Reads continuation curves: CSV with header containing sigma, branch, mean_distance. */
static int read_continuation(const char *path, ds_sweep_curve **curves, size_t *ncurves) {
    FILE *f = fopen(path, "r");
    *curves = NULL;
    *ncurves = 0;
    if (!f)
        return cli_usage_error("--continuation", "cannot open '%s': %s", path, strerror(errno));
    char line[1024];
    int isig = -1, ibr = -1, imd = -1, rc = 0;
    if (!fgets(line, sizeof line, f)) {
        fclose(f);
        return cli_usage_error("--continuation", "'%s' is empty", path);
    }
    int col = 0;
    for (char *tok = strtok(line, ",\n\r"); tok; tok = strtok(NULL, ",\n\r"), col++) {
        if (!strcmp(tok, "sigma"))
            isig = col;
        if (!strcmp(tok, "branch"))
            ibr = col;
        if (!strcmp(tok, "mean_distance"))
            imd = col;
    }
    if (isig < 0 || ibr < 0 || imd < 0) {
        fclose(f);
        return cli_usage_error("--continuation",
                               "'%s' needs columns sigma, branch and mean_distance", path);
    }
    while (fgets(line, sizeof line, f)) {
        double sg = NAN, md = NAN;
        char br[64] = "";
        col = 0;
        for (char *tok = strtok(line, ",\n\r"); tok; tok = strtok(NULL, ",\n\r"), col++) {
            if (col == isig)
                sg = strtod(tok, NULL);
            if (col == imd)
                md = strtod(tok, NULL);
            if (col == ibr)
                snprintf(br, sizeof br, "%s", tok);
        }
        if (!isfinite(sg) || !isfinite(md))
            continue;
        size_t c = 0;
        while (c < *ncurves && strcmp((*curves)[c].label, br) != 0)
            c++;
        if (c == *ncurves) {
            ds_sweep_curve *nc = realloc(*curves, (*ncurves + 1) * sizeof *nc);
            if (!nc) {
                rc = cli_runtime_error("out of memory");
                break;
            }
            *curves = nc;
            memset(&nc[c], 0, sizeof nc[c]);
            snprintf(nc[c].label, sizeof nc[c].label, "%s", br);
            (*ncurves)++;
        }
        ds_sweep_curve *cv = &(*curves)[c];
        if (cv->n < sizeof cv->x / sizeof cv->x[0]) {
            cv->x[cv->n] = sg;
            cv->y[cv->n] = md;
            cv->n++;
        }
    }
    fclose(f);
    return rc;
}

static int write_outputs(const sweep_opts *o, ds_run_record *recs, unsigned char *done) {
    size_t total = total_runs(o), nd = 0;
    for (size_t q = 0; q < total; q++)
        nd += done[q];
    ds_run_record *packed = malloc((nd ? nd : 1) * sizeof *packed);
    ds_point_summary *ps = NULL;
    ds_sweep_curve *curves = NULL;
    size_t np = 0, ncurves = 0;
    int rc = DS_EXIT_RUNTIME;
    if (!packed)
        goto cleanup;
    nd = 0;
    for (size_t q = 0; q < total; q++)
        if (done[q])
            packed[nd++] = recs[q];
    char shard[64];
    snprintf(shard, sizeof shard, "%zu/%zu", o->shard_k, o->shard_K);
    ds_status st =
        ds_results_write(o->output, packed, nd, o->signature, o->description, total, shard);
    if (st != DS_OK) {
        cli_runtime_error("--output: cannot write '%s': %s", o->output, ds_strerror(st));
        goto cleanup;
    }
    if (o->csv && write_csv(o->csv, recs, done, total))
        goto cleanup;
    if (ds_point_summaries(packed, nd, &ps, &np) != DS_OK)
        goto cleanup;
    if (o->points_csv && write_points_csv(o->points_csv, ps, np))
        goto cleanup;
    if (o->plot_dir) {
        if (o->nN * o->na * o->nmu > 1) {
            fprintf(stderr, "delayswarm: --plot-dir: Fig. 2 needs sigma as the only varied "
                            "parameter; no figures drawn\n");
        } else {
            if (o->continuation && (rc = read_continuation(o->continuation, &curves, &ncurves)))
                goto cleanup;
            rc = DS_EXIT_RUNTIME;
            mkdir(o->plot_dir, 0777);
            const char *ext[2] = {"png", "pdf"};
            for (int e = 0; e < 2; e++) {
                char pa[4200], pb[4200];
                snprintf(pa, sizeof pa, "%s/fig2a.%s", o->plot_dir, ext[e]);
                snprintf(pb, sizeof pb, "%s/fig2b.%s", o->plot_dir, ext[e]);
                ds_sweep_plot sp = {.runs = packed,
                                    .nruns = nd,
                                    .points = ps,
                                    .npoints = np,
                                    .curves = curves,
                                    .ncurves = ncurves,
                                    .a = o->a[0],
                                    .n = (size_t)o->N[0],
                                    .mu = o->mu[0]};
                if ((st = ds_plot_sweep_distance(pa, &sp)) != DS_OK ||
                    (st = ds_plot_sweep_probability(pb, &sp)) != DS_OK) {
                    cli_runtime_error("--plot-dir: cannot draw in '%s': %s", o->plot_dir,
                                      ds_strerror(st));
                    goto cleanup;
                }
            }
        }
    }
    if (!o->quiet) {
        fprintf(stderr, "sweep: %zu runs in %s", nd, o->output);
        if (np <= 12)
            for (size_t q = 0; q < np; q++)
                fprintf(stderr, "%s sigma=%.4g P(ring)=%.3f [%.3f, %.3f] <dr>=%.4f", q ? ";" : ":",
                        ps[q].sigma, ps[q].p_ring, ps[q].p_ring_lo, ps[q].p_ring_hi, ps[q].md_mean);
        fputc('\n', stderr);
    }
    rc = 0;
cleanup:
    free(packed);
    free(ps);
    free(curves);
    return rc;
}

/* ---------------------------------------------------------------- options */

enum {
    O_MU = 256,
    O_SIGMA,
    O_DMIN,
    O_DMAX,
    O_SEED,
    O_DSEED,
    O_IMODE,
    O_BOX,
    O_DT,
    O_TEND,
    O_WINDOW,
    O_RINGF,
    O_STOL,
    O_ALIGN,
    O_OUTPUT,
    O_CSV,
    O_PCSV,
    O_PLOTDIR,
    O_CONT,
    O_THREADS,
    O_SHARD,
    O_RESUME,
    O_FORCE
};

static const struct option sweep_longopts[] = {
    {"agents", required_argument, NULL, 'N'},
    {"coupling", required_argument, NULL, 'a'},
    {"mu", required_argument, NULL, O_MU},
    {"sigma", required_argument, NULL, O_SIGMA},
    {"delay-min", required_argument, NULL, O_DMIN},
    {"delay-max", required_argument, NULL, O_DMAX},
    {"realizations", required_argument, NULL, 'R'},
    {"seed", required_argument, NULL, O_SEED},
    {"delay-seed", required_argument, NULL, O_DSEED},
    {"initial-mode", required_argument, NULL, O_IMODE},
    {"box", required_argument, NULL, O_BOX},
    {"dt", required_argument, NULL, O_DT},
    {"t-end", required_argument, NULL, O_TEND},
    {"window", required_argument, NULL, O_WINDOW},
    {"ring-fraction", required_argument, NULL, O_RINGF},
    {"speed-tol", required_argument, NULL, O_STOL},
    {"alignment", required_argument, NULL, O_ALIGN},
    {"output", required_argument, NULL, O_OUTPUT},
    {"csv", required_argument, NULL, O_CSV},
    {"points-csv", required_argument, NULL, O_PCSV},
    {"plot-dir", required_argument, NULL, O_PLOTDIR},
    {"continuation", required_argument, NULL, O_CONT},
    {"threads", required_argument, NULL, O_THREADS},
    {"shard", required_argument, NULL, O_SHARD},
    {"resume", no_argument, NULL, O_RESUME},
    {"force", no_argument, NULL, O_FORCE},
    {"quiet", no_argument, NULL, 'q'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

static int check_values(const char *opt, const double *v, size_t n, double min, int integer) {
    for (size_t q = 0; q < n; q++) {
        if (v[q] < min)
            return cli_usage_error(opt, "value %g is below %g", v[q], min);
        if (integer && v[q] != floor(v[q]))
            return cli_usage_error(opt, "value %g is not a whole number", v[q]);
    }
    return 0;
}

static int parse_sweep(int argc, char **argv, sweep_opts *o, int *help) {
    memset(o, 0, sizeof *o);
    *help = 0;
    o->R = 100;
    o->seed = 1;
    o->delay_seed = 1;
    o->box = 1.0;
    o->dt = 0.01;
    o->t_end = 300.0;
    o->w1 = o->w2 = -1.0;
    o->lower = 0.0;
    o->upper = INFINITY;
    o->cp = ds_classify_params_default();
    o->output = "sweep.h5";
    o->threads = 0;
    o->shard_K = 1;
    int window_given = 0, c, e = 0;
    optind = 1;
    opterr = 0;
    while (!e && (c = getopt_long(argc, argv, ":N:a:R:qh", sweep_longopts, NULL)) != -1) {
        switch (c) {
        case 'N':
            free(o->N);
            e = cli_parse_values("--agents", optarg, &o->N, &o->nN) ||
                check_values("--agents", o->N, o->nN, 2, 1);
            break;
        case 'a':
            free(o->a);
            e = cli_parse_values("--coupling", optarg, &o->a, &o->na) ||
                check_values("--coupling", o->a, o->na, 0, 0);
            break;
        case O_MU:
            free(o->mu);
            e = cli_parse_values("--mu", optarg, &o->mu, &o->nmu);
            break;
        case O_SIGMA:
            free(o->sigma);
            e = cli_parse_values("--sigma", optarg, &o->sigma, &o->nsig) ||
                check_values("--sigma", o->sigma, o->nsig, 0, 0);
            break;
        case O_DMIN:
            e = cli_parse_double("--delay-min", optarg, 0, &o->lower);
            break;
        case O_DMAX:
            e = cli_parse_double("--delay-max", optarg, 1, &o->upper);
            break;
        case 'R':
            e = cli_parse_size("--realizations", optarg, 1, &o->R);
            break;
        case O_SEED:
            e = cli_parse_u64("--seed", optarg, &o->seed);
            break;
        case O_DSEED:
            e = cli_parse_u64("--delay-seed", optarg, &o->delay_seed);
            break;
        case O_IMODE:
            if (!strcmp(optarg, "fixed"))
                o->per_run_ic = 0;
            else if (!strcmp(optarg, "per-run"))
                o->per_run_ic = 1;
            else
                e = cli_usage_error("--initial-mode", "expected fixed or per-run, got '%s'",
                                    optarg);
            break;
        case O_BOX:
            e = cli_parse_double("--box", optarg, 0, &o->box);
            break;
        case O_DT:
            e = cli_parse_double("--dt", optarg, 0, &o->dt);
            break;
        case O_TEND:
            e = cli_parse_double("--t-end", optarg, 0, &o->t_end);
            break;
        case O_WINDOW:
            e = cli_parse_pair("--window", optarg, &o->w1, &o->w2);
            if (!e && o->w1 < 0.0)
                e = cli_usage_error("--window", "T1 must be >= 0, got %g", o->w1);
            window_given = 1;
            break;
        case O_RINGF:
            e = cli_parse_double("--ring-fraction", optarg, 0, &o->cp.ring_fraction);
            break;
        case O_STOL:
            e = cli_parse_double("--speed-tol", optarg, 0, &o->cp.speed_tol);
            break;
        case O_ALIGN:
            e = cli_parse_double("--alignment", optarg, 0, &o->cp.alignment);
            break;
        case O_OUTPUT:
            o->output = optarg;
            break;
        case O_CSV:
            o->csv = optarg;
            break;
        case O_PCSV:
            o->points_csv = optarg;
            break;
        case O_PLOTDIR:
            o->plot_dir = optarg;
            break;
        case O_CONT:
            o->continuation = optarg;
            break;
        case O_THREADS:
            e = cli_parse_int("--threads", optarg, 0, 1024, &o->threads);
            break;
        case O_SHARD: {
            unsigned long k, K;
            char extra;
            if (sscanf(optarg, "%lu/%lu%c", &k, &K, &extra) != 2 || K < 1)
                e = cli_usage_error("--shard", "expected k/K with K >= 1, got '%s'", optarg);
            else if (k >= K)
                e = cli_usage_error("--shard", "k must be below K (0-based), got %lu/%lu", k, K);
            o->shard_k = k;
            o->shard_K = K;
            break;
        }
        case O_RESUME:
            o->resume = 1;
            break;
        case O_FORCE:
            o->force = 1;
            break;
        case 'q':
            o->quiet = 1;
            break;
        case 'h':
            *help = 1;
            return 0;
        case ':':
        default:
            return cli_getopt_error(argv, c, "sweep");
        }
    }
    if (e)
        return DS_EXIT_USAGE;
    if (optind < argc)
        return cli_usage_error(argv[optind], "unexpected argument");
    static const double defN = 50, defa = 2, defmu = 2;
    if (!o->N && !(o->N = malloc(sizeof(double))))
        return DS_EXIT_RUNTIME;
    if (!o->nN) {
        o->N[0] = defN;
        o->nN = 1;
    }
    if (!o->a && !(o->a = malloc(sizeof(double))))
        return DS_EXIT_RUNTIME;
    if (!o->na) {
        o->a[0] = defa;
        o->na = 1;
    }
    if (!o->mu && !(o->mu = malloc(sizeof(double))))
        return DS_EXIT_RUNTIME;
    if (!o->nmu) {
        o->mu[0] = defmu;
        o->nmu = 1;
    }
    if (!o->sigma && cli_parse_values("--sigma", "0:0.5:100", &o->sigma, &o->nsig))
        return DS_EXIT_RUNTIME;
    if (!isfinite(o->t_end) || o->t_end <= 0.0)
        return cli_usage_error("--t-end", "must be finite and > 0, got %g", o->t_end);
    if (window_given && o->w2 > o->t_end)
        return cli_usage_error("--window", "T2 = %g lies beyond --t-end %g", o->w2, o->t_end);
    if (!window_given) {
        o->w1 = 0.8 * o->t_end;
        o->w2 = o->t_end;
    }
    double total = (double)o->nN * (double)o->na * (double)o->nmu * (double)o->nsig * (double)o->R;
    if (total > 1e9)
        return cli_usage_error("--realizations", "%.3g runs is too many", total);
    if (!cli_has_ext(o->output, ".h5"))
        return cli_usage_error("--output", "'%s': the results file must end in .h5", o->output);
    /* Every point must be a valid simulation: check each once, naming the option. */
    for (size_t run = 0; run < total_runs(o); run += o->R) {
        ds_params p;
        ds_run_record rec;
        run_params(o, (int64_t)run, &p, &rec);
        char msg[512];
        if (ds_params_check(&p, msg, sizeof msg) != DS_OK) {
            const char *colon = strchr(msg, ':');
            char field[32] = "";
            if (colon && (size_t)(colon - msg) < sizeof field - 3)
                snprintf(field, sizeof field, "--%.*s", (int)(colon - msg), msg);
            if (!strcmp(field, "--n"))
                strcpy(field, "--agents");
            if (!strcmp(field, "--a"))
                strcpy(field, "--coupling");
            return cli_usage_error(field[0] ? field : NULL, "%s", colon ? colon + 2 : msg);
        }
    }
    make_signature(o);
    return 0;
}

static void free_opts(sweep_opts *o) {
    free(o->N);
    free(o->a);
    free(o->mu);
    free(o->sigma);
}

/* ---------------------------------------------------------------- the sweep */

static int file_exists(const char *path) {
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* Prepares recs/done from the journal or a finished results file; opens the journal. */
static int prepare(const sweep_opts *o, ds_run_record *recs, unsigned char *done, size_t *ndone,
                   journal *j) {
    snprintf(j->path, sizeof j->path, "%s.journal", o->output);
    int have_journal = file_exists(j->path), have_out = file_exists(o->output);
    if (!o->resume && have_journal)
        return cli_usage_error("--output",
                               "'%s' exists: an unfinished sweep; pass --resume to continue it "
                               "or delete it",
                               j->path);
    if (!o->resume && have_out && !o->force)
        return cli_usage_error("--output", "'%s' exists; pass --force to overwrite it", o->output);
    if (o->resume && !have_journal && have_out) {
        /* A finished sweep: nothing to redo if it is this sweep's file. */
        ds_run_record *old = NULL;
        size_t nold = 0;
        char sig[64] = "";
        ds_status st = ds_results_read(o->output, &old, &nold, sig, sizeof sig, NULL, 0, NULL);
        if (st != DS_OK)
            return cli_usage_error("--resume", "'%s' is not a readable results file: %s", o->output,
                                   ds_strerror(st));
        if (strcmp(sig, o->signature) != 0) {
            free(old);
            return cli_usage_error("--resume",
                                   "'%s' holds another sweep (signature %s, this sweep %s)",
                                   o->output, sig, o->signature);
        }
        for (size_t q = 0; q < nold; q++)
            if (old[q].run >= 0 && (size_t)old[q].run < total_runs(o) && !done[old[q].run]) {
                done[old[q].run] = 1;
                recs[old[q].run] = old[q];
                (*ndone)++;
            }
        free(old);
    }
    if (o->resume && have_journal) {
        int rc = journal_load(o, j->path, recs, done, ndone);
        if (rc)
            return rc;
        j->f = fopen(j->path, "a");
    } else {
        j->f = fopen(j->path, "w");
        if (j->f)
            fprintf(j->f,
                    "# delayswarm sweep journal 1\n# signature %s\n# shard %zu/%zu\n# "
                    "description %s\n",
                    o->signature, o->shard_k, o->shard_K, o->description);
    }
    if (!j->f)
        return cli_usage_error("--output", "cannot write '%s': %s", j->path, strerror(errno));
    if (fflush(j->f) != 0 || fsync(fileno(j->f)) != 0)
        return cli_runtime_error("cannot write '%s'", j->path);
    return 0;
}

static int run_local(const sweep_opts *o, ds_run_record *recs, unsigned char *done, journal *j,
                     size_t ndone_before) {
    const size_t total = total_runs(o);
    int64_t *todo = malloc((total ? total : 1) * sizeof *todo);
    if (!todo)
        return cli_runtime_error("out of memory");
    size_t ntodo = 0;
    for (size_t q = 0; q < total; q++)
        if (q % o->shard_K == o->shard_k && !done[q])
            todo[ntodo++] = (int64_t)q;
    cli_progress pr;
    cli_progress_begin(&pr, "sweep", o->quiet);
    size_t finished = 0;
    int failed = 0, io_failed = 0;
    double t0 = cli_wall_time();
    int nt = 1;
#ifdef _OPENMP
    nt = o->threads > 0 ? o->threads : omp_get_max_threads();
#endif
    /* Fewer runs than threads (few large swarms): the threads go inside each run instead. */
    int inner = ntodo < (size_t)nt ? nt : 1, outer = inner > 1 ? 1 : nt;
    (void)outer;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(outer)
#endif
    for (size_t q = 0; q < ntodo; q++) {
        if (cli_interrupted() || failed || io_failed)
            continue;
        ds_run_record rec;
        int rc = run_one(o, todo[q], inner, &rec);
#ifdef _OPENMP
#pragma omp critical(sweep_journal)
#endif
        {
            if (rc == 0) {
                recs[todo[q]] = rec;
                done[todo[q]] = 1;
                if (journal_append(j, &rec) != 0)
                    io_failed = 1;
                finished++;
                double el = cli_wall_time() - t0;
                if (!o->quiet && !pr.tty && (finished % 100 == 0 || finished == ntodo))
                    fprintf(stderr, "sweep: %zu/%zu runs (%zu resumed), %.1f runs/s, %.0fs left\n",
                            finished + ndone_before, ntodo + ndone_before, ndone_before,
                            finished / el, (double)(ntodo - finished) * el / (double)finished);
                else
                    cli_progress_items(&pr, finished, ntodo, "runs");
            } else if (rc < 0) {
                failed = 1;
            }
        }
    }
    cli_progress_end(&pr);
    free(todo);
    if (io_failed)
        return cli_runtime_error("cannot append to the journal '%s'", j->path);
    if (failed)
        return cli_runtime_error("a run could not be set up (memory?)");
    if (cli_interrupted())
        return cli_runtime_error("interrupted after %zu of %zu runs; finished runs are kept in "
                                 "'%s': continue with --resume",
                                 finished + ndone_before, ntodo + ndone_before, j->path);
    return 0;
}

#ifdef DS_HAVE_MPI
enum { TAG_REQ = 1, TAG_WORK = 2 };

/* Rank 0 hands out run indices one at a time (dynamic balancing) and journals the results. */
static int mpi_master(const sweep_opts *o, ds_run_record *recs, unsigned char *done, journal *j,
                      int size) {
    const size_t total = total_runs(o);
    size_t next = 0, outstanding = 0, finished = 0;
    int active = size - 1, rc = 0;
    cli_progress pr;
    cli_progress_begin(&pr, "sweep", o->quiet);
    while (active > 0) {
        ds_run_record rec;
        MPI_Status ms;
        MPI_Recv(&rec, (int)sizeof rec, MPI_BYTE, MPI_ANY_SOURCE, TAG_REQ, MPI_COMM_WORLD, &ms);
        if (rec.run >= 0) {
            outstanding--;
            recs[rec.run] = rec;
            done[rec.run] = 1;
            if (journal_append(j, &rec) != 0 && !rc)
                rc = cli_runtime_error("cannot append to the journal '%s'", j->path);
            finished++;
            cli_progress_items(&pr, finished, total, "runs");
        } else if (rec.run == -2 && !rc) {
            rc = cli_runtime_error("a run on rank %d could not be set up", ms.MPI_SOURCE);
        }
        while (next < total && (next % o->shard_K != o->shard_k || done[next]))
            next++;
        int64_t work = -1;
        if (next < total && !rc && !cli_interrupted()) {
            work = (int64_t)next++;
            outstanding++;
        } else {
            active--;
        }
        MPI_Send(&work, 1, MPI_INT64_T, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
    }
    cli_progress_end(&pr);
    (void)outstanding;
    if (!rc && cli_interrupted())
        rc = cli_runtime_error("interrupted; finished runs are kept in '%s': continue with "
                               "--resume",
                               j->path);
    return rc;
}

static void mpi_worker(const sweep_opts *o) {
    ds_run_record rec;
    memset(&rec, 0, sizeof rec);
    rec.run = -1;
    for (;;) {
        MPI_Send(&rec, (int)sizeof rec, MPI_BYTE, 0, TAG_REQ, MPI_COMM_WORLD);
        int64_t work;
        MPI_Recv(&work, 1, MPI_INT64_T, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (work < 0)
            return;
        int rc = run_one(o, work, 1, &rec);
        if (rc != 0) {
            memset(&rec, 0, sizeof rec);
            rec.run = rc < 0 ? -2 : -1;
        }
    }
}
#endif

int cmd_sweep(int argc, char **argv) {
    sweep_opts o;
    int help = 0, rc, rank = 0, size = 1;
    ds_run_record *recs = NULL;
    unsigned char *done = NULL;
    journal j = {.f = NULL};
#ifdef DS_HAVE_MPI
    int mpi = getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
    if (mpi) {
        MPI_Init(&argc, &argv);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
#endif
    if (rank != 0) { /* only rank 0 speaks */
        int nul = open("/dev/null", O_WRONLY);
        if (nul >= 0) {
            dup2(nul, STDERR_FILENO);
            close(nul);
        }
    }
    rc = parse_sweep(argc, argv, &o, &help);
    if (help && !rc) {
        if (rank == 0)
            sweep_help(stdout);
        goto cleanup;
    }
    if (rc)
        goto cleanup;
    if (rank != 0)
        o.quiet = 1;
    cli_catch_signals();
    const size_t total = total_runs(&o);
#ifdef DS_HAVE_MPI
    if (size > 1 && rank != 0) {
        mpi_worker(&o);
        goto cleanup;
    }
#endif
    recs = calloc(total, sizeof *recs);
    done = calloc(total, 1);
    if (!recs || !done) {
        rc = cli_runtime_error("out of memory for %zu runs", total);
        goto cleanup;
    }
    size_t ndone = 0;
    if ((rc = prepare(&o, recs, done, &ndone, &j)) != 0) {
#ifdef DS_HAVE_MPI
        if (size > 1) { /* release the workers */
            for (int w = 1; w < size; w++) {
                ds_run_record rr;
                MPI_Status ms;
                MPI_Recv(&rr, (int)sizeof rr, MPI_BYTE, MPI_ANY_SOURCE, TAG_REQ, MPI_COMM_WORLD,
                         &ms);
                int64_t stop = -1;
                MPI_Send(&stop, 1, MPI_INT64_T, ms.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
            }
        }
#endif
        goto cleanup;
    }
#ifdef DS_HAVE_MPI
    if (size > 1)
        rc = mpi_master(&o, recs, done, &j, size);
    else
#endif
        rc = run_local(&o, recs, done, &j, ndone);
    fclose(j.f);
    j.f = NULL;
    if (rc)
        goto cleanup;
    if ((rc = write_outputs(&o, recs, done)) != 0)
        goto cleanup;
    remove(j.path);
cleanup:
    if (j.f)
        fclose(j.f);
    free(recs);
    free(done);
    free_opts(&o);
#ifdef DS_HAVE_MPI
    if (mpi)
        MPI_Finalize();
#endif
    return rc;
}

/* ---------------------------------------------------------------- merge */

int cmd_merge(int argc, char **argv) {
    const char *output = NULL, *csv = NULL;
    static const struct option lo[] = {{"output", required_argument, NULL, 'o'},
                                       {"csv", required_argument, NULL, 'c'},
                                       {"help", no_argument, NULL, 'h'},
                                       {NULL, 0, NULL, 0}};
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:h", lo, NULL)) != -1) {
        if (c == 'o')
            output = optarg;
        else if (c == 'c')
            csv = optarg;
        else if (c == 'h') {
            printf("usage: delayswarm merge SHARD.h5... --output FILE.h5 [--csv FILE]\n\n"
                   "Joins the results files of the shards of one sweep (same signature).\n");
            return 0;
        } else if (c == ':')
            return cli_usage_error(argv[optind - 1], "needs a value");
        else
            return cli_usage_error(argv[optind - 1], "unknown option");
    }
    if (!output)
        return cli_usage_error("--output", "the merged results file is required");
    if (optind >= argc)
        return cli_usage_error(NULL, "merge: no shard files given");
    ds_run_record *all = NULL;
    size_t nall = 0;
    char sig0[64] = "", desc0[2048] = "";
    uint64_t total0 = 0;
    int rc = DS_EXIT_USAGE;
    unsigned char *seen = NULL;
    for (int q = optind; q < argc; q++) {
        ds_run_record *r = NULL;
        size_t nr = 0;
        char sig[64] = "", desc[2048] = "";
        uint64_t total = 0;
        ds_status st =
            ds_results_read(argv[q], &r, &nr, sig, sizeof sig, desc, sizeof desc, &total);
        if (st != DS_OK) {
            cli_usage_error(argv[q], "not a readable results file: %s", ds_strerror(st));
            goto cleanup;
        }
        if (q == optind) {
            snprintf(sig0, sizeof sig0, "%s", sig);
            snprintf(desc0, sizeof desc0, "%s", desc);
            total0 = total;
            seen = calloc(total ? total : 1, 1);
            if (!seen) {
                free(r);
                rc = cli_runtime_error("out of memory");
                goto cleanup;
            }
        } else if (strcmp(sig, sig0) != 0 || total != total0) {
            free(r);
            cli_usage_error(argv[q], "belongs to another sweep (signature %s, first file %s)", sig,
                            sig0);
            goto cleanup;
        }
        ds_run_record *grown = realloc(all, (nall + nr + 1) * sizeof *grown);
        if (!grown) {
            free(r);
            rc = cli_runtime_error("out of memory");
            goto cleanup;
        }
        all = grown;
        for (size_t k = 0; k < nr; k++) {
            if (r[k].run < 0 || (uint64_t)r[k].run >= total0 || seen[r[k].run]) {
                free(r);
                cli_usage_error(argv[q], "run %lld appears twice or is out of range",
                                (long long)r[k].run);
                goto cleanup;
            }
            seen[r[k].run] = 1;
            all[nall++] = r[k];
        }
        free(r);
    }
    if (nall < total0)
        fprintf(stderr, "delayswarm: merge: %zu of %llu runs present; the result is partial\n",
                nall, (unsigned long long)total0);
    ds_status st = ds_results_write(output, all, nall, sig0, desc0, total0, "merged");
    if (st != DS_OK) {
        rc = cli_runtime_error("--output: cannot write '%s': %s", output, ds_strerror(st));
        goto cleanup;
    }
    if (csv) {
        ds_run_record *byrun = calloc(total0 ? total0 : 1, sizeof *byrun);
        if (!byrun) {
            rc = cli_runtime_error("out of memory");
            goto cleanup;
        }
        for (size_t k = 0; k < nall; k++)
            byrun[all[k].run] = all[k];
        rc = write_csv(csv, byrun, seen, (size_t)total0);
        free(byrun);
        if (rc)
            goto cleanup;
    }
    rc = 0;
cleanup:
    free(all);
    free(seen);
    return rc;
}
