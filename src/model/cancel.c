/*
 * cancel.c - the set-up's cancel callback (ds_swarm_create_cb): the one of the creation running
 * in this thread, and its poll from the threads of a pass over the pairs (pairs.c).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

static _Thread_local ds__cancel setup_cancel;

ds__cancel ds__setup_cancel(void) {
    return setup_cancel;
}

ds__cancel ds__setup_cancel_set(ds__cancel c) {
    const ds__cancel before = setup_cancel;
    setup_cancel = c;
    return before;
}

int ds__cancel_poll(const ds__cancel *c, int *stop) {
    int v;
#pragma omp atomic read
    v = *stop;
    if (v || !c->fn)
        return v;
    if (c->fn(c->ctx)) {
#pragma omp atomic write
        *stop = 1;
        return 1;
    }
    return 0;
}
