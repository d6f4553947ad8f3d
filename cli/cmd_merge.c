/*
 * cmd_merge.c - `delayswarm merge`: joins the results files of the shards of one sweep
 * (ds_sweep_merge). Files of another sweep are refused naming the first differing parameter, a
 * run present twice naming both files, and a missing run is reported (the result is partial).
 */
#include "commands.h"
#include "paths.h"
#include "util.h"

#include <getopt.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void merge_help(void) {
    printf("usage: delayswarm merge SHARD.h5... --output FILE.h5 [--csv FILE]\n\n"
           "Joins the results files of the shards of one sweep (the same resolved parameters).\n"
           "  -o, --output FILE.h5   the merged results file (written to FILE.h5.tmp, renamed)\n"
           "      --csv FILE         one row per run, as sweep --csv writes it\n");
}

/* The inputs may repeat (that is refused as a duplicated run); no output may be an input or
 * the other output, temporary names included. */
static int check_merge_paths(char **inputs, int ninputs, const char *output, const char *csv) {
    size_t n = (size_t)ninputs + 4, k = 0;
    cli_path *paths = calloc(n, sizeof *paths);
    char *otmp = malloc(strlen(output) + 8), *ctmp = csv ? malloc(strlen(csv) + 8) : NULL;
    int rc;
    if (!paths || !otmp || (csv && !ctmp)) {
        rc = cli_runtime_error("out of memory");
        goto cleanup;
    }
    sprintf(otmp, "%s.tmp", output);
    if (csv)
        sprintf(ctmp, "%s.tmp", csv);
    paths[k++] = (cli_path){"--csv", csv, 0};
    paths[k++] = (cli_path){"--csv", ctmp, 0};
    paths[k++] = (cli_path){"--output", output, 0};
    paths[k++] = (cli_path){"--output", otmp, 0};
    for (int q = 0; q < ninputs; q++)
        paths[k++] = (cli_path){"input file", inputs[q], 1};
    rc = cli_check_paths(paths, k);
cleanup:
    free(paths);
    free(otmp);
    free(ctmp);
    return rc;
}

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
            merge_help();
            return 0;
        } else
            return cli_getopt_error(argv, c, "merge");
    }
    if (!output)
        return cli_usage_error("--output", "the merged results file is required");
    if (!cli_has_ext(output, ".h5"))
        return cli_usage_error("--output", "'%s': the results file must end in .h5", output);
    if (optind >= argc)
        return cli_usage_error(NULL, "merge: no shard files given");
    int rc = check_merge_paths(argv + optind, argc - optind, output, csv);
    if (rc)
        return rc;
    uint64_t present = 0, total = 0;
    size_t bad = 0;
    char msg[1200];
    const char *const *inputs = (const char *const *)(argv + optind);
    ds_status st = ds_sweep_merge(inputs, (size_t)(argc - optind), output, csv, &present, &total,
                                  &bad, msg, sizeof msg);
    if (st != DS_OK) {
        if (bad < (size_t)(argc - optind) && st != DS_ERR_NOMEM)
            return cli_usage_error(inputs[bad], "%s", msg); /* an input at fault: bad input */
        return cli_runtime_error("--output: '%s': %s", output, msg);
    }
    if (present < total)
        fprintf(stderr,
                "delayswarm: merge: %" PRIu64 " of %" PRIu64 " runs present; the result is "
                "partial\n",
                present, total);
    return 0;
}
