/*
 * sweep_run.c - performing a sweep's runs: one run (the ds_swarm run of the plan's parameters),
 * recording a finished run, and the runs of a shard scheduled on OpenMP threads.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_internal.h"

#include <stdlib.h>
#include <string.h>

#ifdef _OPENMP
#include <omp.h>
#endif

ds_status ds_sweep_run_one(const ds_sweep *sw, uint64_t run, int threads, ds_step_fn on_step,
                           void *ctx, ds_run_record *rec) {
    ds_params p;
    ds_status st = ds_sweep_run_params(sw, run, &p, rec);
    if (st != DS_OK)
        return st;
    p.threads = threads;
    ds_swarm *s = NULL;
    double t0 = ds__sweep_clock();
    if ((st = ds_swarm_create(&p, &s)) != DS_OK)
        return st;
    ds_stop_reason why = DS_STOP_NONE;
    ds_summary sm;
    st = ds_swarm_integrate(s, sw->spec.t_end, on_step, ctx, &why);
    if (st == DS_OK && why != DS_STOP_INTERRUPTED)
        st = ds_swarm_summary(s, &sw->spec.classify, &sm);
    if (st == DS_OK) {
        rec->stop_reason = (int32_t)why;
        if (why != DS_STOP_INTERRUPTED) {
            rec->mean_distance = sm.mean_distance;
            rec->state = (int32_t)sm.state;
            rec->com_speed = sm.com_speed;
            rec->polarization = sm.polarization;
            rec->angular_momentum = sm.angular_momentum;
            rec->mean_speed = sm.mean_speed;
            rec->ring_time = sm.ring_time;
            rec->compact_time = sm.compact_time;
            rec->ring_exits = sm.ring_exits;
            rec->compact_exits = sm.compact_exits;
            rec->final_time = ds_swarm_time(s);
            rec->wall_time = ds__sweep_clock() - t0;
        }
    }
    ds_swarm_free(s);
    return st;
}

ds_status ds_sweep_record(ds_sweep *sw, const ds_run_record *rec) {
    if (!sw || !rec || rec->run < 0 || (uint64_t)rec->run >= sw->total ||
        (uint64_t)rec->run % sw->shard_K != sw->shard_k || sw->done[rec->run] ||
        rec->stop_reason == DS_STOP_INTERRUPTED || !ds__sweep_matches_plan(sw, rec))
        return DS_ERR_INVALID;
    if (sw->journal) {
        ds_status st = ds__journal_append(sw, rec);
        if (st != DS_OK)
            return st;
    }
    ds__sweep_store(sw, rec);
    return DS_OK;
}

uint64_t ds_sweep_done(const ds_sweep *sw) {
    return sw->ndone;
}

uint64_t ds_sweep_remaining(const ds_sweep *sw) {
    uint64_t n = 0;
    for (uint64_t q = sw->shard_k; q < sw->total; q += sw->shard_K)
        n += !sw->done[q];
    return n;
}

ds_status ds_sweep_todo(const ds_sweep *sw, uint64_t **runs, size_t *n) {
    uint64_t left = ds_sweep_remaining(sw);
    *runs = malloc((left ? left : 1) * sizeof **runs);
    *n = 0;
    if (!*runs)
        return DS_ERR_NOMEM;
    for (uint64_t q = sw->shard_k; q < sw->total; q += sw->shard_K)
        if (!sw->done[q])
            (*runs)[(*n)++] = q;
    return DS_OK;
}

static int stop_fn(void *ctx, const ds_swarm *s) {
    const ds_sweep_exec *ex = ctx;
    (void)s;
    return ex->interrupted && ex->interrupted(ex->ctx);
}

ds_status ds_sweep_run(ds_sweep *sw, const ds_sweep_exec *ex) {
    ds_sweep_exec none = {0, NULL, NULL, NULL};
    uint64_t *todo = NULL;
    size_t ntodo = 0, finished = 0;
    if (!ex)
        ex = &none;
    ds_status st = ds_sweep_todo(sw, &todo, &ntodo), failed = DS_OK;
    if (st != DS_OK)
        return st;
    int nt = 1;
#ifdef _OPENMP
    nt = ex->threads > 0 ? ex->threads : omp_get_max_threads();
#endif
    /* Fewer runs than threads (few large swarms): the threads go inside each run instead. */
    int inner = ntodo < (size_t)nt ? nt : 1, outer = inner > 1 ? 1 : nt;
    (void)outer;
    int stop = 0;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(outer)
#endif
    for (size_t q = 0; q < ntodo; q++) {
        int skip;
#ifdef _OPENMP
#pragma omp atomic read
#endif
        skip = stop;
        if (skip || stop_fn((void *)ex, NULL))
            continue;
        ds_run_record rec;
        ds_status rs = ds_sweep_run_one(sw, todo[q], inner, stop_fn, (void *)ex, &rec);
#ifdef _OPENMP
/* Unnamed: a named critical section is a global symbol the shared library would export. */
#pragma omp critical
#endif
        {
            if (rs == DS_OK && rec.stop_reason != DS_STOP_INTERRUPTED)
                rs = ds_sweep_record(sw, &rec);
            if (rs == DS_OK && rec.stop_reason != DS_STOP_INTERRUPTED) {
                finished++;
                if (ex->progress)
                    ex->progress(ex->ctx, finished, ntodo);
            } else if (rs != DS_OK && failed == DS_OK) {
                failed = rs;
#ifdef _OPENMP
#pragma omp atomic write
#endif
                stop = 1;
            }
        }
    }
    free(todo);
    if (failed != DS_OK)
        return failed;
    return finished < ntodo ? DS_ERR_STATE : DS_OK;
}
