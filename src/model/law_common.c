/*
 * law_common.c - what every delay law's functions share (laws.h): the failure report of a
 * check, the moments check that ends most checks, and the tail quantile that bounds the largest
 * of many draws.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "laws.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

ds_status ds__law_fail(ds_param_id *field, char *msg, size_t len, ds_param_id id, const char *fmt,
                       ...) {
    *field = id;
    if (msg && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, len, fmt, ap);
        va_end(ap);
    }
    return DS_ERR_INVALID;
}

ds_status ds__law_check_moments(const ds__law *law, const ds_delay_dist *d, ds_param_id *field,
                                char *msg, size_t len, const char *key) {
    double m = law->mean(d), v = law->variance(d);
    if (isfinite(m) && isfinite(v))
        return DS_OK;
    return ds__law_fail(field, msg, len, DS_PARAM_DELAY_LAW,
                        "%s: the law's mean (%g) or variance (%g) is not finite", key, m, v);
}

double ds__law_tail_bound(const ds__law *law, const ds_delay_dist *d, double draws) {
    double u = 1.0 - 1e-3 / (draws > 1.0 ? draws : 1.0);
    return u > 0.0 && u < 1.0 ? law->quantile(d, u) : NAN; /* ds_delay_dist_quantile's answer */
}
