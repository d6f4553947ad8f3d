/*
 * cmd_simulate.c - `delayswarm simulate`: one run of the swarm DDE with its diagnostics, HDF5
 * trajectory, final-state CSV, JSON summary and snapshot figure. The options are the shared
 * groups of options.h plus the snapshots of the figure and the checkpoint pair; the run itself
 * is run_simulation (run_simulation.c). Under mpirun every rank runs it, the pair sums split
 * across the ranks (mpi_run.h); rank 0 writes the outputs.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "commands.h"
#include "mpi_run.h"
#include "options.h"
#include "run_simulation.h"
#include "errors.h"

#include <stddef.h>

#define SIM(field) offsetof(run_options, field)

static const cli_option simulate_opts[] = {
    {.name = "snapshots",
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(1, 16),
     .off = SIM(nsnap),
     .metavar = "K",
     .help = "snapshots in the plot"},
    {.name = "snapshot-spacing",
     .kind = CLI_DOUBLE,
     .range = CLI_GT(0),
     .off = SIM(snap_spacing),
     .metavar = "T",
     .help = "time between them",
     .def = "1.2: t = 297.6, 298.8, 300"},
    {.name = "checkpoint",
     .kind = CLI_OUTPUT,
     .off = SIM(checkpoint),
     .metavar = "FILE",
     .help = "save the whole state at the end (history included)"},
    {.name = "checkpoint-every",
     .kind = CLI_DOUBLE,
     .range = CLI_GT(0),
     .off = SIM(checkpoint_every),
     .metavar = "T",
     .def = "only at the end",
     .help = "also save --checkpoint every T time units during the run (each\n"
             "replaces the last, atomically), so that an interrupted run can be\n"
             "continued with --restart"},
    /* --restart F --checkpoint F is allowed: the checkpoint is read completely before the run and
     * the new one replaces it through F.tmp and a rename, so F is never partly overwritten. */
    {.name = "restart",
     .kind = CLI_INPUT,
     .off = SIM(restart),
     .metavar = "FILE",
     .may_rewrite = "checkpoint",
     .help = "continue a checkpoint to --t-end; the model comes from the\n"
             "file (model options are ignored); bit-identical to one run"},
    {.name = "lyapunov",
     .kind = CLI_SIZE,
     .range = CLI_BETWEEN(1, 4e9),
     .off = SIM(lyap_k),
     .metavar = "K",
     .help = "also the K largest Lyapunov exponents (K <= 4N) with their standard\n"
             "errors, over the --window: K tangent copies of the linearised DDE;\n"
             "not with --repulsion, --switch-rate, --modulation, --signal-speed,\n"
             "--checkpoint-every or mpirun"},
    {.name = "lyapunov-interval",
     .kind = CLI_DOUBLE,
     .range = CLI_GT(0),
     .off = SIM(lyap_interval),
     .metavar = "T",
     .def = "1",
     .help = "time between the tangents' re-orthonormalisations (QR)"},
};
static const cli_group simulate_group = {"output", simulate_opts, CLI_COUNT(simulate_opts)};

/* The option groups simulate takes, in help order, each with the part of run_options that its
 * offsets point into (cli_parse's base of that use): the uses and the bases both come from here. */
#define SIMULATE_USES(X)                                                                           \
    X(&cli_group_model, SIM(r), NULL)                                                              \
    X(&cli_group_integrator, SIM(r), NULL)                                                         \
    X(&cli_group_parallel, SIM(r), NULL)                                                           \
    X(&cli_group_window, SIM(r), NULL)                                                             \
    X(&cli_group_output, SIM(r), NULL)                                                             \
    X(&simulate_group, 0, NULL)                                                                    \
    X(&cli_group_figure, SIM(fig), "size")
#define USE(group, base, only) {group, only},
#define BASE(group, base, only) base,
static const cli_use simulate_uses[] = {SIMULATE_USES(USE)};
static const size_t simulate_bases[] = {SIMULATE_USES(BASE)};
#undef USE
#undef BASE

const cli_command cli_cmd_simulate = {
    .run = cmd_simulate,
    .name = "simulate",
    .summary = "integrate the swarm DDE, Eq. (1), and report its state",
    .description =
        "Integrates Eq. (1) of the paper: N agents, self-propulsion (1-|v|^2)v, attraction\n"
        "a/N sum_j (r_i(t) - r_j(t - tau_ij)), one symmetric delay per pair, by Heun's method\n"
        "with quadratic Lagrange interpolation of the history. --t-end 0 writes the initial\n"
        "state; any other end time must give at least one step of --dt.",
    .epilog =
        "With MPI: mpirun -n K delayswarm simulate ... splits the one run's pair sums across\n"
        "the K ranks (rank 0 writes the outputs), identical to one process; not with\n"
        "--graph, --signal-speed, --repulsion, --switch-rate or --modulation.\n\n"
        "exit codes: 0 success, 1 run-time failure (I/O, interrupted), 2 bad usage or "
        "input",
    .uses = simulate_uses,
    .nuses = CLI_COUNT(simulate_uses),
};

/* Ranks other than 0 of a split run write nothing and show nothing. */
static void rank_outputs_off(run_options *o) {
    o->r.output = o->r.final_path = o->r.plot = NULL;
    o->checkpoint = NULL;
    o->checkpoint_every = 0.0;
    o->r.json = 0;
    o->r.quiet = 1;
}

int cmd_simulate(int argc, char **argv) {
    run_options o;
    run_options_default(&o);
    int rank, size;
    cli_mpi_begin(&argc, &argv, &rank, &size);
    cli_mpi_silence(rank);
    void *bases[CLI_COUNT(simulate_uses)];
    for (size_t k = 0; k < CLI_COUNT(simulate_uses); k++)
        bases[k] = (char *)&o + simulate_bases[k];
    int w, h, rc = cli_parse(&cli_cmd_simulate, bases, argc, argv, NULL);
    /* The figure's size is checked here, used by draw_plot. */
    if (!rc && !(rc = cli_figure_size(&o.fig, o.r.plot, 1.0, &w, &h))) {
        o.split = cli_mpi_split_hooks(rank, size);
        if (rank != 0)
            rank_outputs_off(&o);
        rc = run_simulation(&o);
    }
    cli_mpi_end();
    return rc == CLI_HELP_SHOWN ? DS_EXIT_OK : rc;
}
