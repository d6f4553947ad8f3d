/*
 * law_registry.c - the table of delay laws: every kind's functions (laws.h) by its
 * ds_delay_kind, the fixed delay and the truncated Gaussian included.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "laws.h"

static const ds__law *const laws[DS_DELAY_KIND_COUNT] = {
    [DS_DELAY_FIXED] = &ds__law_fixed,
    [DS_DELAY_TRUNC_GAUSS] = &ds__law_trunc_gauss,
    [DS_DELAY_MATRIX] = NULL,
    [DS_DELAY_UNIFORM] = &ds__law_uniform,
    [DS_DELAY_GAMMA] = &ds__law_gamma,
    [DS_DELAY_LOGNORMAL] = &ds__law_lognormal,
    [DS_DELAY_EXPONENTIAL] = &ds__law_exponential,
    [DS_DELAY_MIXTURE] = &ds__law_mixture,
    [DS_DELAY_EMPIRICAL] = &ds__law_empirical};

const ds__law *ds__law_of(ds_delay_kind kind) {
    return kind >= 0 && kind < DS_DELAY_KIND_COUNT ? laws[kind] : NULL;
}
