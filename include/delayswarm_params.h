/*
 * delayswarm_params.h - the one list of the model's parameter ids (ds_param_id): for each, its
 * enum name, its name (ds_param_name: the prefix of ds_params_check's messages) and the command
 * line's option where that is not "--" followed by the name (DS_PARAM_OPT_SAME), the last three
 * being the classification's thresholds (ds_classify_params_check). The enum,
 * ds_param_name and the command's id -> option map (cli_param_option) all expand this list.
 * The fields of ds_params themselves, with their names in files, are the library's own row list
 * (src/model/params.def). Included by delayswarm_model.h.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DELAYSWARM_PARAMS_H
#define DELAYSWARM_PARAMS_H

/* The option of a row is "--" NAME (NULL: none). */
#define DS_PARAM_OPT_SAME ""

/* X(ID, NAME, OPTION): DS_PARAM_##ID, in enum order. The comment gives the ds_params fields. */
#define DS_PARAM_ID_LIST(X)                                                                        \
    X(NONE, "parameters", NULL)                  /* no parameters at all */                        \
    X(N, "n", "--agents")                        /* n */                                           \
    X(A, "a", "--coupling")                      /* a */                                           \
    X(DT, "dt", DS_PARAM_OPT_SAME)               /* dt */                                          \
    X(BOX, "box", DS_PARAM_OPT_SAME)             /* box */                                         \
    X(THREADS, "threads", DS_PARAM_OPT_SAME)     /* threads */                                     \
    X(DELAY_KIND, "delay", "--delay-law")        /* delay.kind */                                  \
    X(MU, "mu", DS_PARAM_OPT_SAME)               /* delay.mu */                                    \
    X(SIGMA, "sigma", DS_PARAM_OPT_SAME)         /* delay.sigma */                                 \
    X(DELAY_MIN, "delay-min", DS_PARAM_OPT_SAME) /* delay.lower */                                 \
    X(DELAY_MAX, "delay-max", DS_PARAM_OPT_SAME) /* delay.upper */                                 \
    X(DELAY_MATRIX, "delays", DS_PARAM_OPT_SAME) /* delay_matrix, allow_asymmetric */              \
    X(INITIAL, "initial", DS_PARAM_OPT_SAME)     /* initial */                                     \
    X(HISTORY, "history", DS_PARAM_OPT_SAME)     /* history, history_fn */                         \
    X(WINDOW, "window", DS_PARAM_OPT_SAME)       /* window_t1, window_t2 */                        \
    X(T_END, "t-end", DS_PARAM_OPT_SAME)         /* a run's final time (check_run) */              \
    X(DELAY_LAW, "delay-law", DS_PARAM_OPT_SAME) /* another law's own parameter (lo, hi,           \
                                                    shape, ..., samples): the message names        \
                                                    it */                                          \
    X(ASYMMETRIC_DRAWS, "asymmetric-draws", "--delay-draws")   /* asymmetric_draws */              \
    X(ALPHA, "alpha", DS_PARAM_OPT_SAME)                       /* alpha */                         \
    X(BETA, "beta", DS_PARAM_OPT_SAME)                         /* beta */                          \
    X(REPULSION, "repulsion", DS_PARAM_OPT_SAME)               /* repulsion, repulsion_delayed */  \
    X(REPULSION_LENGTH, "repulsion-length", DS_PARAM_OPT_SAME) /* repulsion_length */              \
    X(GRAPH, "graph", DS_PARAM_OPT_SAME) /* graph, graph_p, graph_k, graph_beta, graph_matrix      \
                                            (and allow_asymmetric for it): the message names the   \
                                            key ("p: ...") */                                      \
    X(NORMALIZE, "normalize", DS_PARAM_OPT_SAME)               /* normalize */                     \
    X(SWITCH_RATE, "switch-rate", DS_PARAM_OPT_SAME)           /* switch_rate */                   \
    X(MODULATION, "modulation", DS_PARAM_OPT_SAME)             /* modulation_eps, _omega */        \
    X(NOISE, "noise", DS_PARAM_OPT_SAME)                       /* noise, noise_kind */             \
    X(SIGNAL_SPEED, "signal-speed", DS_PARAM_OPT_SAME)         /* signal_speed, signal_explicit */ \
    X(SIGNAL_RANGE, "signal-range", DS_PARAM_OPT_SAME)         /* signal_range */                  \
    X(INITIAL_VELOCITY, "initial-velocity", DS_PARAM_OPT_SAME) /* initial_velocity */              \
    X(STENCILS, "stencils", DS_PARAM_OPT_SAME)                 /* stencils */                      \
    X(RING_FRACTION, "ring-fraction", DS_PARAM_OPT_SAME) /* ds_classify_params.ring_fraction */    \
    X(SPEED_TOL, "speed-tol", DS_PARAM_OPT_SAME)         /* ds_classify_params.speed_tol */        \
    X(ALIGNMENT, "alignment", DS_PARAM_OPT_SAME)         /* ds_classify_params.alignment */

#endif /* DELAYSWARM_PARAMS_H */
