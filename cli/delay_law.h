/*
 * delay_law.h - the delay law on the command line: `--delay-law SPEC` with SPEC = NAME or
 * NAME:key=value,... (docs/model.md, "Delay laws"):
 *
 *   gauss                              the paper's truncated Gaussian (default; with --mu,
 *                                      --sigma, --delay-min, --delay-max; keys mu, sigma)
 *   fixed                              tau = mu (key mu, or --mu)
 *   uniform:lo=,hi=                    uniform on [lo, hi]
 *   gamma:shape=,scale=,shift=         shift + Gamma(shape, scale)
 *   lognormal:m=,s=,shift=             shift + exp(N(m, s^2)) (m, s: parameters of log tau)
 *   exponential:mean=,shift=           shift + Exp(mean)
 *   mixture:w=,mu1=,sigma1=,mu2=,sigma2=   two truncated Gaussians (on [delay-min, delay-max])
 *   empirical:file=PATH                measured delays, one number per line (a CSV column)
 *
 * Keys not given keep their defaults (include/delayswarm.h, ds_delay_dist). The parser checks
 * the syntax (a known law, known keys, decimal numbers); the library checks the values
 * (ds_delay_dist_check_field), and its DS_PARAM_DELAY_LAW maps back to --delay-law.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_DELAY_LAW_H
#define DS_CLI_DELAY_LAW_H

#include "delayswarm.h"

#include <stddef.h>

/* The table of the laws (spec.h): the `.spec` of the --delay-law option, whose target is a
 * ds_delay_dist (kind and the keys given; the others keep their values). */
extern const struct cli_spec_table cli_delay_law_spec;

/* For an empirical law: reads file (one delay per line; ds_csv_read's rules), sorts it, checks
 * the law and, unless quiet, prints its statistics back on stderr ("FILE: 200 delays, mean ...,
 * sd ..., min ..., max ..."); d->samples then points at *owned, which the caller frees. Other
 * laws: nothing (0). Errors: exit code after one line naming opt or the file. */
int cli_delay_law_load(const char *opt, ds_delay_dist *d, const char *file, double **owned,
                       int quiet);
/* The same with the file read within ds_text_input_max(max_memory) (the run's --max-memory; 0:
 * the physical memory, which cli_delay_law_load uses): a larger file is exit 2 naming opt and the
 * limit (cli_input_error). */
int cli_delay_law_load_max(const char *opt, ds_delay_dist *d, const char *file, double **owned,
                           int quiet, size_t max_memory);

/* --mu and --sigma with a law other than the Gaussian: the law moved to that mean and standard
 * deviation (ds_delay_dist_with_moments; the one not given keeps the law's own). Nothing for
 * the Gaussian (they are its parameters), a matrix, or when neither was given. 0 or the exit
 * code after one line naming --mu, --sigma or --delay-law. */
int cli_delay_law_moments(ds_delay_dist *d, int mu_given, double mean, int sigma_given, double sd);

/* The law as a SPEC ("uniform:lo=1,hi=3", "empirical (200 samples)"), for summaries. */
void cli_delay_law_describe(const ds_delay_dist *d, char *buf, size_t cap);

#endif /* DS_CLI_DELAY_LAW_H */
