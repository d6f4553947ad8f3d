/*
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * param_option.c - a library check's failed field named by its option: the option of each
 * ds_param_id (from the one registry, DS_PARAM_REGISTRY) and the check of a run's parameters
 * that reports through it, and the check of the classification thresholds. Used by every command
 * and by the --delay-law parser, so it sits apart from the option tables (which use that parser):
 * no circle of calls.
 */
#include "errors.h"
#include "options.h"

#include <stddef.h>

/* The option of each id (the OPTION of its row of DS_PARAM_REGISTRY): its own, none (NULL), or
 * "--" and the dashed NAME where the row has "" (the empty string, whose size is 1). */
#define OPTION_ROW(tag, id, name, option, ...)                                                     \
    DS__PARAM_ID_##tag([DS_PARAM_##id] =                                                           \
                           sizeof(option) == 1 ? "--" DS__PARAM_DASHED name : (option), )
const char *cli_param_option(ds_param_id id) {
    static const char *const options[DS_PARAM_COUNT] = {DS_PARAM_REGISTRY(OPTION_ROW)};
    return (unsigned)id < DS_PARAM_COUNT ? options[id] : NULL;
}
#undef OPTION_ROW

#define WORDS_ROW(tag, id, name, ...) DS__PARAM_DASHED name,
const cli_param_words_t cli_param_words = {DS_PARAM_REGISTRY(WORDS_ROW)};
#undef WORDS_ROW

int cli_check_params(const ds_params *p, double t_end, const cli_param_rename *rename) {
    char msg[512];
    ds_param_id id = DS_PARAM_NONE;
    ds_status st = t_end < 0.0 ? ds_params_check_field(p, &id, msg, sizeof msg)
                               : ds_params_check_run(p, t_end, &id, msg, sizeof msg);
    if (st == DS_OK)
        return 0;
    const char *opt = cli_param_option(id);
    for (const cli_param_rename *r = rename; r && r->option; r++)
        if (r->id == id)
            opt = r->option;
    if (!opt)
        return cli_usage_error(NULL, "%s: %s", ds_param_name(id), msg);
    return cli_usage_error(opt, "%s", msg);
}

int cli_check_classify(const ds_classify_params *cp) {
    char msg[256];
    ds_param_id id = DS_PARAM_NONE;
    if (ds_classify_params_check(cp, &id, msg, sizeof msg) == DS_OK)
        return 0;
    const char *opt = cli_param_option(id);
    return opt ? cli_usage_error(opt, "%s", msg)
               : cli_usage_error(NULL, "%s: %s", ds_param_name(id), msg);
}
