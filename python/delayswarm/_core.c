/*
 * _core.c - the CPython extension delayswarm._core over the delayswarm library (docs/python.md).
 *
 * Parameters are set by name through the library's parameter table (ds_param_info_get), so a
 * new model parameter reaches Python without a change here. Long computations run with the GIL
 * released: Swarm.step and Swarm.integrate in chunks of about 50 ms between which the GIL is
 * taken back to check signals (Ctrl-C raises KeyboardInterrupt with the swarm at a whole step)
 * and call the user's callback; sweep and meanfield on a worker thread that a pending signal
 * cancels. Each Swarm has its own lock, so that methods called from several threads on one
 * swarm are serialised. Errors: a refused parameter raises ParameterError (a ValueError) whose
 * message starts with the keyword's name and whose .field is that name; DS_ERR_NOMEM and
 * DS_ERR_TOO_BIG raise MemoryError, DS_ERR_IO OSError, DS_ERR_STATE RuntimeError.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <pythread.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include "delayswarm.h"
#include "delayswarm_analysis.h"

#include <complex.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

PyMODINIT_FUNC PyInit__core(void);

static PyObject *ParameterError;

/* ---------------------------------------------------------------- errors */

static PyObject *status_type(ds_status st) {
    switch (st) {
    case DS_ERR_INVALID:
    case DS_ERR_FORMAT:
        return PyExc_ValueError;
    case DS_ERR_NOMEM:
    case DS_ERR_TOO_BIG:
        return PyExc_MemoryError;
    case DS_ERR_IO:
        return PyExc_OSError;
    case DS_ERR_NOT_FOUND:
        return PyExc_LookupError;
    default:
        return PyExc_RuntimeError;
    }
}

/* Raises the exception of st with "what: msg" (either may be NULL or empty). */
static PyObject *raise_status(ds_status st, const char *what, const char *msg) {
    const char *m = msg && msg[0] ? msg : ds_strerror(st);
    if (what && what[0])
        PyErr_Format(status_type(st), "%s: %s", what, m);
    else
        PyErr_SetString(status_type(st), m);
    return NULL;
}

/* ParameterError("field: msg") with .field, or for another status its exception. */
static PyObject *raise_field(ds_status st, const char *field, const char *msg) {
    if (st != DS_ERR_INVALID)
        return raise_status(st, field, msg);
    PyObject *text = PyUnicode_FromFormat("%s: %s", field, msg && msg[0] ? msg : "invalid value");
    if (!text)
        return NULL;
    PyObject *exc = PyObject_CallOneArg(ParameterError, text);
    Py_DECREF(text);
    if (!exc)
        return NULL;
    PyObject *name = PyUnicode_FromString(field);
    if (name && PyObject_SetAttrString(exc, "field", name) == 0)
        PyErr_SetObject(ParameterError, exc);
    Py_XDECREF(name);
    Py_DECREF(exc);
    return NULL;
}

/* The Python keyword of a library parameter name: "delay-min" -> "delay_min". */
static void keyword_of(const char *lib, char *out, size_t len) {
    snprintf(out, len, "%s", lib);
    for (char *c = out; *c; c++)
        if (*c == '-')
            *c = '_';
}

static PyObject *raise_param_id(ds_status st, ds_param_id id, const char *msg) {
    char kw[64];
    keyword_of(ds_param_name(id), kw, sizeof kw);
    return raise_field(st, kw, msg);
}

/* ---------------------------------------------------------------- the parameter table */

#define MAX_ROWS 128
static ds_param_info rows[MAX_ROWS];
static size_t nrows;

static void load_rows(void) {
    for (nrows = 0; nrows < MAX_ROWS && ds_param_info_get(nrows, &rows[nrows]); nrows++) {
    }
}

static long find_row(const char *name) {
    for (size_t k = 0; k < nrows; k++)
        if (!strcmp(rows[k].name, name))
            return (long)k;
    return -1;
}

static int is_delay_row(size_t k) {
    return rows[k].offset >= offsetof(ds_params, delay) &&
           rows[k].offset < offsetof(ds_params, delay) + sizeof(ds_delay_dist);
}

/* A non-negative integer keyword into *out (at most max). */
static int get_uint(const char *name, PyObject *val, unsigned long long max,
                    unsigned long long *out) {
    if (PyFloat_Check(val) || PyUnicode_Check(val) || PyBytes_Check(val)) {
        PyErr_Format(PyExc_TypeError, "%s: expected an integer, got %.80s", name,
                     Py_TYPE(val)->tp_name);
        return -1;
    }
    PyObject *idx = PyNumber_Index(val);
    if (!idx) {
        PyErr_Clear();
        PyErr_Format(PyExc_TypeError, "%s: expected an integer, got %.80s", name,
                     Py_TYPE(val)->tp_name);
        return -1;
    }
    int overflow = 0;
    long long v = PyLong_AsLongLongAndOverflow(idx, &overflow);
    if (overflow < 0 || (!overflow && v < 0)) {
        char msg[96];
        snprintf(msg, sizeof msg, "must be >= 0, got %lld", overflow ? LLONG_MIN : v);
        Py_DECREF(idx);
        raise_field(DS_ERR_INVALID, name, overflow ? "must be >= 0" : msg);
        return -1;
    }
    unsigned long long u = PyLong_AsUnsignedLongLong(idx);
    Py_DECREF(idx);
    if ((u == (unsigned long long)-1 && PyErr_Occurred()) || u > max) {
        PyErr_Clear();
        char msg[96];
        snprintf(msg, sizeof msg, "must be at most %llu", max);
        raise_field(DS_ERR_INVALID, name, msg);
        return -1;
    }
    *out = u;
    return 0;
}

/* An optional max_memory keyword (NULL: keep *out): an integer in [0, SIZE_MAX], 0 meaning no
 * limit; a negative one is refused, not wrapped round to "no limit". */
static int get_max_memory(PyObject *val, size_t *out) {
    unsigned long long u;
    if (!val)
        return 0;
    if (get_uint("max_memory", val, SIZE_MAX, &u))
        return -1;
    *out = (size_t)u;
    return 0;
}

static int get_double(const char *name, PyObject *val, double *out) {
    if (PyUnicode_Check(val) || PyBytes_Check(val) || !PyNumber_Check(val) ||
        PyComplex_Check(val)) {
        PyErr_Format(PyExc_TypeError, "%s: expected a number, got %.80s", name,
                     Py_TYPE(val)->tp_name);
        return -1;
    }
    double x = PyFloat_AsDouble(val);
    if (x == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        PyErr_Format(PyExc_TypeError, "%s: expected a number, got %.80s", name,
                     Py_TYPE(val)->tp_name);
        return -1;
    }
    *out = x;
    return 0;
}

/* Writes val into the field of row k at base + rows[k].offset - shift. */
/* The command line's names of enum values, accepted too: {row, its name, the library's name}
 * (--delay-law gauss is delay_kind="truncated_gaussian"; the CLI accepts the library's name in
 * turn, cli/spec.c). */
static const char *const enum_aliases[][3] = {{"delay_kind", "gauss", "truncated_gaussian"}};

static const char *enum_alias(const char *row, const char *text) {
    for (size_t q = 0; q < sizeof enum_aliases / sizeof enum_aliases[0]; q++)
        if (!strcmp(row, enum_aliases[q][0]) && !strcmp(text, enum_aliases[q][1]))
            return enum_aliases[q][2];
    return text;
}

static int set_row(size_t k, unsigned char *base, size_t shift, PyObject *val) {
    const ds_param_info *r = &rows[k];
    unsigned char *at = base + r->offset - shift;
    unsigned long long u;
    switch (r->type) {
    case DS_PTYPE_DOUBLE: {
        double x;
        if (get_double(r->name, val, &x))
            return -1;
        memcpy(at, &x, sizeof x);
        return 0;
    }
    case DS_PTYPE_UINT64: {
        if (get_uint(r->name, val, UINT64_MAX, &u))
            return -1;
        uint64_t v = (uint64_t)u;
        memcpy(at, &v, sizeof v);
        return 0;
    }
    case DS_PTYPE_SIZE: {
        if (get_uint(r->name, val, SIZE_MAX, &u))
            return -1;
        size_t v = (size_t)u;
        memcpy(at, &v, sizeof v);
        return 0;
    }
    case DS_PTYPE_INT: {
        if (get_uint(r->name, val, INT_MAX, &u))
            return -1;
        int v = (int)u;
        memcpy(at, &v, sizeof v);
        return 0;
    }
    case DS_PTYPE_ENUM:
        break;
    }
    if (!PyUnicode_Check(val)) {
        PyErr_Format(PyExc_TypeError, "%s: expected a str, got %.80s", r->name,
                     Py_TYPE(val)->tp_name);
        return -1;
    }
    const char *text = PyUnicode_AsUTF8(val);
    if (!text)
        return -1;
    const char *want = enum_alias(r->name, text);
    char names[512] = "";
    for (int v = 0; v < 64; v++) {
        const char *nm = ds_param_enum_name(k, v);
        if (!nm || !strcmp(nm, "unknown"))
            break;
        if (!strcmp(nm, want)) {
            memcpy(at, &v, sizeof v);
            return 0;
        }
        size_t len = strlen(names);
        snprintf(names + len, sizeof names - len, "%s%s", v ? ", " : "", nm);
    }
    char msg[640];
    snprintf(msg, sizeof msg, "unknown value '%.40s' (one of %s)", text, names);
    raise_field(DS_ERR_INVALID, r->name, msg);
    return -1;
}

static PyObject *row_value(size_t k, const unsigned char *base, size_t shift) {
    const ds_param_info *r = &rows[k];
    const unsigned char *at = base + r->offset - shift;
    switch (r->type) {
    case DS_PTYPE_DOUBLE: {
        double x;
        memcpy(&x, at, sizeof x);
        return PyFloat_FromDouble(x);
    }
    case DS_PTYPE_UINT64: {
        uint64_t v;
        memcpy(&v, at, sizeof v);
        return PyLong_FromUnsignedLongLong(v);
    }
    case DS_PTYPE_SIZE: {
        size_t v;
        memcpy(&v, at, sizeof v);
        return PyLong_FromSize_t(v);
    }
    case DS_PTYPE_INT: {
        int v;
        memcpy(&v, at, sizeof v);
        return PyLong_FromLong(v);
    }
    case DS_PTYPE_ENUM:
        break;
    }
    int v;
    memcpy(&v, at, sizeof v);
    return PyUnicode_FromString(ds_param_enum_name(k, v));
}

/* A C-contiguous float64 array of the given rank (0: any) from val, or NULL with TypeError or
 * ParameterError naming the keyword. */
static PyArrayObject *as_array(const char *name, PyObject *val, int rank) {
    PyObject *a = PyArray_FROMANY(val, NPY_DOUBLE, 0, 0, NPY_ARRAY_CARRAY | NPY_ARRAY_FORCECAST);
    if (!a) {
        PyErr_Clear();
        PyErr_Format(PyExc_TypeError, "%s: expected an array of numbers, got %.80s", name,
                     Py_TYPE(val)->tp_name);
        return NULL;
    }
    if (rank && PyArray_NDIM((PyArrayObject *)a) != rank) {
        char msg[96];
        snprintf(msg, sizeof msg, "expected a %d-dimensional array, got %d dimensions", rank,
                 PyArray_NDIM((PyArrayObject *)a));
        Py_DECREF(a);
        raise_field(DS_ERR_INVALID, name, msg);
        return NULL;
    }
    return (PyArrayObject *)a;
}

/* The arrays a ds_params borrows, kept alive until the swarm is created. */
typedef struct {
    PyArrayObject *delays, *initial, *graph_matrix, *samples;
} held_arrays;

static void release_held(held_arrays *h) {
    Py_CLEAR(h->delays);
    Py_CLEAR(h->initial);
    Py_CLEAR(h->graph_matrix);
    Py_CLEAR(h->samples);
}

static int check_square(const char *name, PyArrayObject *a, size_t n, size_t cols) {
    npy_intp *d = PyArray_DIMS(a);
    if ((size_t)d[0] != n || (size_t)d[1] != (cols ? cols : n)) {
        char msg[160];
        snprintf(msg, sizeof msg, "expected shape (%zu, %zu) for n = %zu, got (%zd, %zd)", n,
                 cols ? cols : n, n, (Py_ssize_t)d[0], (Py_ssize_t)d[1]);
        raise_field(DS_ERR_INVALID, name, msg);
        return -1;
    }
    return 0;
}

/* The delay law's keywords (rows inside ds_params.delay, and samples) from kwargs into *d. With
 * p (the swarm), every other row and the arrays delays, initial and graph_matrix as well. */
static int apply_kwargs(PyObject *kwargs, ds_params *p, ds_delay_dist *d, held_arrays *h,
                        const char *who) {
    if (!kwargs)
        return 0;
    PyObject *key, *val;
    Py_ssize_t pos = 0;
    int kind_given = 0, graph_given = 0, n_given = 0;
    while (PyDict_Next(kwargs, &pos, &key, &val)) {
        const char *name = PyUnicode_AsUTF8(key);
        if (!name)
            return -1;
        if (!strcmp(name, "samples")) {
            Py_XSETREF(h->samples, as_array(name, val, 1));
            if (!h->samples)
                return -1;
            continue;
        }
        if (p && (!strcmp(name, "delays") || !strcmp(name, "initial") ||
                  !strcmp(name, "graph_matrix"))) {
            PyArrayObject *a = as_array(name, val, 2);
            if (!a)
                return -1;
            PyArrayObject **slot = name[0] == 'd'   ? &h->delays
                                   : name[0] == 'i' ? &h->initial
                                                    : &h->graph_matrix;
            Py_XSETREF(*slot, a);
            continue;
        }
        long k = find_row(name);
        if (k < 0 || !strcmp(name, "nsamples") || (!p && !is_delay_row((size_t)k))) {
            PyErr_Format(PyExc_TypeError, "%s() got an unexpected keyword argument '%s'", who,
                         name);
            return -1;
        }
        int r = p ? set_row((size_t)k, (unsigned char *)p, 0, val)
                  : set_row((size_t)k, (unsigned char *)d, offsetof(ds_params, delay), val);
        if (r)
            return -1;
        kind_given |= !strcmp(name, "delay_kind");
        graph_given |= !strcmp(name, "graph");
        n_given |= !strcmp(name, "n");
    }
    if (p && !n_given) {
        PyArrayObject *src = h->delays ? h->delays : h->initial ? h->initial : h->graph_matrix;
        if (src)
            p->n = (size_t)PyArray_DIMS(src)[0];
    }
    if (h->samples) {
        d->samples = (const double *)PyArray_DATA(h->samples);
        d->nsamples = (size_t)PyArray_SIZE(h->samples);
        if (!kind_given)
            d->kind = DS_DELAY_EMPIRICAL;
    }
    if (p && h->delays) {
        if (check_square("delays", h->delays, p->n, 0))
            return -1;
        p->delay_matrix = (const double *)PyArray_DATA(h->delays);
        if (!kind_given)
            d->kind = DS_DELAY_MATRIX;
    }
    if (p && h->graph_matrix) {
        if (check_square("graph_matrix", h->graph_matrix, p->n, 0))
            return -1;
        p->graph_matrix = (const double *)PyArray_DATA(h->graph_matrix);
        if (!graph_given)
            p->graph = DS_GRAPH_MATRIX;
    }
    if (p && h->initial) {
        if (check_square("initial", h->initial, p->n, 4))
            return -1;
        p->initial = (const double *)PyArray_DATA(h->initial);
    }
    return 0;
}

/* A delay law from a dict of its keywords (None: the default law), checked. */
static int law_from(PyObject *law, ds_delay_dist *d, held_arrays *h) {
    *d = ds_delay_dist_default();
    if (law && law != Py_None) {
        if (!PyDict_Check(law)) {
            PyErr_SetString(PyExc_TypeError, "law: expected a DelayLaw or a dict of its keywords");
            return -1;
        }
        if (apply_kwargs(law, NULL, d, h, "DelayLaw"))
            return -1;
    }
    ds_param_id id = DS_PARAM_NONE;
    char msg[512] = "";
    ds_status st = ds_delay_dist_check_field(d, &id, msg, sizeof msg);
    if (st != DS_OK) {
        raise_param_id(st, id, msg);
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------- a job on a worker thread */

/* The GIL is released while the worker runs; every 50 ms it is taken back to check signals,
 * and a pending one (KeyboardInterrupt) sets cancel, which the job polls. */
typedef struct {
    void (*fn)(void *job);
    atomic_int cancel;
    int done;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    /* progress(done, total), called by run_job with the GIL when the worker's counts (stored
     * by job_progress) have moved; NULL: none. An exception from it cancels the job. */
    PyObject *progress;
    atomic_ullong pdone, ptotal;
} job_base;

static void job_progress(void *ctx, uint64_t done, uint64_t total) {
    job_base *b = ctx;
    atomic_store(&b->ptotal, (unsigned long long)total);
    atomic_store(&b->pdone, (unsigned long long)done);
}

/* Calls b->progress when the count moved since *last; -1 with the exception if it raised. */
static int report_progress(job_base *b, unsigned long long *last) {
    unsigned long long done = atomic_load(&b->pdone), total = atomic_load(&b->ptotal);
    if (!b->progress || done == *last)
        return 0;
    *last = done;
    PyObject *r = PyObject_CallFunction(b->progress, "KK", done, total);
    Py_XDECREF(r);
    return r ? 0 : -1;
}

static int job_cancelled(void *ctx) {
    return atomic_load(&((job_base *)ctx)->cancel);
}

static void *job_main(void *arg) {
    job_base *b = arg;
    b->fn(b);
    pthread_mutex_lock(&b->mu);
    b->done = 1;
    pthread_cond_signal(&b->cv);
    pthread_mutex_unlock(&b->mu);
    return NULL;
}

/* Runs b->fn(b) (b is the first member of the job); -1 with the exception set if a signal
 * handler raised (the job was cancelled and joined). */
static int run_job(job_base *b) {
    atomic_init(&b->cancel, 0);
    atomic_init(&b->pdone, 0);
    atomic_init(&b->ptotal, 0);
    unsigned long long last = 0;
    b->done = 0;
    pthread_mutex_init(&b->mu, NULL);
    pthread_cond_init(&b->cv, NULL);
    pthread_t th;
    if (pthread_create(&th, NULL, job_main, b) != 0) {
        PyErr_SetString(PyExc_RuntimeError, "cannot start a worker thread");
        return -1;
    }
    int rc = 0, finished = 0;
    while (!finished) {
        Py_BEGIN_ALLOW_THREADS;
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 50000000L;
        if (ts.tv_nsec >= 1000000000L) {
            ts.tv_sec++;
            ts.tv_nsec -= 1000000000L;
        }
        pthread_mutex_lock(&b->mu);
        if (!b->done)
            pthread_cond_timedwait(&b->cv, &b->mu, &ts);
        finished = b->done;
        pthread_mutex_unlock(&b->mu);
        Py_END_ALLOW_THREADS;
        if (!finished && rc == 0 && (PyErr_CheckSignals() < 0 || report_progress(b, &last) < 0)) {
            atomic_store(&b->cancel, 1);
            rc = -1;
        }
    }
    if (rc == 0 && report_progress(b, &last) < 0)
        rc = -1;
    Py_BEGIN_ALLOW_THREADS;
    pthread_join(th, NULL);
    Py_END_ALLOW_THREADS;
    pthread_mutex_destroy(&b->mu);
    pthread_cond_destroy(&b->cv);
    return rc;
}

/* ---------------------------------------------------------------- Swarm */

typedef struct {
    PyObject_HEAD ds_swarm *s;
    PyThread_type_lock lock;
    int locked;          /* the lock is held by the thread `owner` */
    unsigned long owner; /* (all four read and written with the GIL held) */
    int in_callback;
} SwarmObject;

static PyTypeObject SwarmType;

/* Takes the swarm's lock (waiting with the GIL released): 1, or 0 for a read from inside the
 * owner's own integrate() callback (no lock taken), or -1 with an exception. */
static int swarm_enter(SwarmObject *o, int mutating) {
    unsigned long me = PyThread_get_thread_ident();
    if (o->locked && o->owner == me) {
        if (mutating || !o->in_callback) {
            PyErr_SetString(PyExc_RuntimeError,
                            "this Swarm is busy in a call of the same thread (a callback may "
                            "read the swarm but not step it)");
            return -1;
        }
        return 0;
    }
    if (!PyThread_acquire_lock(o->lock, NOWAIT_LOCK)) {
        Py_BEGIN_ALLOW_THREADS;
        PyThread_acquire_lock(o->lock, WAIT_LOCK);
        Py_END_ALLOW_THREADS;
    }
    o->locked = 1;
    o->owner = me;
    if (!o->s) {
        o->locked = 0;
        PyThread_release_lock(o->lock);
        PyErr_SetString(PyExc_RuntimeError, "the Swarm is not initialised");
        return -1;
    }
    return 1;
}

static void swarm_leave(SwarmObject *o, int taken) {
    if (taken == 1) {
        o->locked = 0;
        PyThread_release_lock(o->lock);
    }
}

static PyObject *Swarm_new(PyTypeObject *type, PyObject *args, PyObject *kwds) {
    (void)args;
    (void)kwds;
    SwarmObject *o = (SwarmObject *)type->tp_alloc(type, 0);
    if (!o)
        return NULL;
    o->lock = PyThread_allocate_lock();
    if (!o->lock) {
        Py_DECREF(o);
        return PyErr_NoMemory();
    }
    return (PyObject *)o;
}

static void Swarm_dealloc(SwarmObject *o) {
    ds_swarm_free(o->s);
    if (o->lock)
        PyThread_free_lock(o->lock);
    Py_TYPE(o)->tp_free((PyObject *)o);
}

/* The model's parameters from the Swarm keywords (the arrays kept in *h), checked by the
 * library: 0, or -1 with ParameterError naming the keyword (who: the caller, for TypeError). */
static int params_from(PyObject *kwargs, const char *who, ds_params *p, held_arrays *h) {
    *p = ds_params_default();
    if (apply_kwargs(kwargs, p, &p->delay, h, who))
        return -1;
    ds_param_id id = DS_PARAM_NONE;
    char msg[512] = "";
    /* mu and sigma: the Gaussian's parameters, another law's mean and sd (as runs and sweeps). */
    const int mu_given = kwargs && PyDict_GetItemString(kwargs, ds_param_name(DS_PARAM_MU));
    const int sigma_given = kwargs && PyDict_GetItemString(kwargs, ds_param_name(DS_PARAM_SIGMA));
    ds_status st = ds_delay_dist_apply_moments(&p->delay, mu_given, p->delay.mu, sigma_given,
                                               p->delay.sigma, &id, msg, sizeof msg);
    if (st == DS_OK) {
        Py_BEGIN_ALLOW_THREADS;
        st = ds_params_check_field(p, &id, msg, sizeof msg);
        Py_END_ALLOW_THREADS;
    }
    if (st != DS_OK) {
        raise_param_id(st, id, msg);
        return -1;
    }
    return 0;
}

static int Swarm_init(SwarmObject *o, PyObject *args, PyObject *kwargs) {
    if (PyTuple_GET_SIZE(args) > 0) {
        PyErr_SetString(PyExc_TypeError, "Swarm() takes keyword arguments only");
        return -1;
    }
    ds_params p;
    held_arrays h = {0};
    int rc = -1;
    char msg[512] = "";
    if (params_from(kwargs, "Swarm", &p, &h))
        goto done;
    ds_status st;
    ds_swarm *s = NULL;
    Py_BEGIN_ALLOW_THREADS;
    st = ds_swarm_create(&p, &s);
    Py_END_ALLOW_THREADS;
    if (st != DS_OK) {
        if (st == DS_ERR_TOO_BIG) {
            snprintf(msg, sizeof msg, "the run needs about %zu bytes, more than max_memory allows",
                     ds_params_memory_estimate(&p));
            raise_status(st, "max_memory", msg);
        } else {
            raise_status(st, "Swarm", NULL);
        }
        goto done;
    }
    if (o->s) { /* __init__ called again: replace the swarm under its lock */
        int taken = swarm_enter(o, 1);
        if (taken < 0) {
            ds_swarm_free(s);
            goto done;
        }
        ds_swarm_free(o->s);
        o->s = s;
        swarm_leave(o, taken);
    } else {
        o->s = s;
    }
    rc = 0;
done:
    release_held(&h);
    return rc;
}

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define CHUNK_S 0.05 /* seconds between signal checks */

typedef struct {
    double deadline;
    uint64_t every;
    int hit; /* stopped at a multiple of every */
} chunk_ctx;

static int chunk_cb(void *ctx, const ds_swarm *s) {
    chunk_ctx *c = ctx;
    if (c->every && ds_swarm_step_count(s) % c->every == 0) {
        c->hit = 1;
        return 1;
    }
    return now_s() > c->deadline;
}

static PyObject *Swarm_step(SwarmObject *o, PyObject *args, PyObject *kwargs) {
    static char *kw[] = {"k", NULL};
    PyObject *kobj = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "|O:step", kw, &kobj))
        return NULL;
    unsigned long long k = 1;
    if (kobj && get_uint("k", kobj, UINT64_MAX, &k))
        return NULL;
    int taken = swarm_enter(o, 1);
    if (taken < 0)
        return NULL;
    ds_status st = DS_OK;
    size_t n = ds_swarm_n(o->s);
    if ((double)n * (double)n * (double)k < 4096.0) {
        /* A small amount of work: the GIL is kept (releasing it costs more than the steps). */
        for (unsigned long long i = 0; i < k && st == DS_OK; i++) {
            st = ds_swarm_step(o->s);
            if (ds_swarm_stop_reason(o->s) == DS_STOP_DIVERGED)
                break;
        }
    } else {
        unsigned long long i = 0;
        while (i < k && st == DS_OK) {
            Py_BEGIN_ALLOW_THREADS;
            double deadline = now_s() + CHUNK_S;
            for (; i < k; i++) {
                st = ds_swarm_step(o->s);
                if (st != DS_OK || ds_swarm_stop_reason(o->s) == DS_STOP_DIVERGED) {
                    i = k;
                    break;
                }
                if ((i & 15) == 15 && now_s() > deadline) {
                    i++;
                    break;
                }
            }
            Py_END_ALLOW_THREADS;
            if (i < k && PyErr_CheckSignals() < 0) {
                swarm_leave(o, taken);
                return NULL;
            }
        }
    }
    swarm_leave(o, taken);
    if (st != DS_OK)
        return raise_status(st, "step", NULL);
    Py_RETURN_NONE;
}

static PyObject *Swarm_integrate(SwarmObject *o, PyObject *args, PyObject *kwargs) {
    static char *kw[] = {"t_end", "callback", "every", NULL};
    PyObject *tobj, *callback = Py_None, *everyobj = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "O|OO:integrate", kw, &tobj, &callback,
                                     &everyobj))
        return NULL;
    double t_end;
    unsigned long long every = 1;
    if (get_double("t_end", tobj, &t_end) ||
        (everyobj && get_uint("every", everyobj, UINT64_MAX, &every)))
        return NULL;
    if (callback != Py_None && !PyCallable_Check(callback)) {
        PyErr_SetString(PyExc_TypeError, "callback: expected a callable or None");
        return NULL;
    }
    if (every == 0)
        return raise_field(DS_ERR_INVALID, "every", "must be >= 1");
    int taken = swarm_enter(o, 1);
    if (taken < 0)
        return NULL;
    ds_swarm *s = o->s;
    double dt = ds_swarm_params(s)->dt, now = ds_swarm_time(s);
    char msg[256] = "";
    if (!isfinite(t_end) || t_end < 0.0)
        snprintf(msg, sizeof msg, "must be finite and >= 0, got %g", t_end);
    else if (!(floor(t_end / dt + 0.5) <= DS_MAX_STEPS))
        snprintf(msg, sizeof msg, "%g is more than 2^52 steps of dt = %g", t_end, dt);
    else if (floor(t_end / dt + 0.5) < (double)ds_swarm_step_count(s))
        snprintf(msg, sizeof msg, "%g lies before the swarm's time %g", t_end, now);
    if (msg[0]) {
        swarm_leave(o, taken);
        return raise_field(DS_ERR_INVALID, "t_end", msg);
    }
    chunk_ctx c = {0, callback != Py_None ? every : 0, 0};
    ds_stop_reason reason = DS_STOP_NONE;
    ds_status st;
    for (;;) {
        c.hit = 0;
        Py_BEGIN_ALLOW_THREADS;
        c.deadline = now_s() + CHUNK_S;
        st = ds_swarm_integrate(s, t_end, chunk_cb, &c, &reason);
        Py_END_ALLOW_THREADS;
        if (st != DS_OK || reason != DS_STOP_INTERRUPTED)
            break;
        if (c.hit) {
            o->in_callback = 1;
            PyObject *r = PyObject_CallOneArg(callback, (PyObject *)o);
            o->in_callback = 0;
            if (!r) {
                swarm_leave(o, taken);
                return NULL;
            }
            Py_DECREF(r);
        }
        if (PyErr_CheckSignals() < 0) {
            swarm_leave(o, taken);
            return NULL;
        }
    }
    swarm_leave(o, taken);
    if (st == DS_ERR_INVALID)
        return raise_field(st, "t_end",
                           "the automatic averaging window (the last 20% of [0, t_end]) starts "
                           "before now: set one with set_window()");
    if (st != DS_OK)
        return raise_status(st, "integrate", NULL);
    return PyUnicode_FromString(ds_stop_reason_name(reason));
}

/* An n x cols float64 array filled by fill(s, data). */
static PyObject *Swarm_array(SwarmObject *o, void (*fill)(const ds_swarm *, double *)) {
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    npy_intp dims[2] = {(npy_intp)ds_swarm_n(o->s), 2};
    PyObject *a = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (a)
        fill(o->s, (double *)PyArray_DATA((PyArrayObject *)a));
    swarm_leave(o, taken);
    return a;
}

static PyObject *Swarm_positions(SwarmObject *o, void *c) {
    (void)c;
    return Swarm_array(o, ds_swarm_positions);
}

static PyObject *Swarm_velocities(SwarmObject *o, void *c) {
    (void)c;
    return Swarm_array(o, ds_swarm_velocities);
}

static PyObject *Swarm_delays(SwarmObject *o, void *c) {
    (void)c;
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    size_t n = ds_swarm_n(o->s);
    npy_intp dims[2] = {(npy_intp)n, (npy_intp)n};
    PyObject *a = PyArray_SimpleNew(2, dims, NPY_DOUBLE);
    if (a) {
        double *d = PyArray_DATA((PyArrayObject *)a);
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < n; j++)
                d[i * n + j] = ds_swarm_delay(o->s, i, j);
    }
    swarm_leave(o, taken);
    return a;
}

static PyObject *Swarm_time(SwarmObject *o, void *c) {
    (void)c;
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    double t = ds_swarm_time(o->s);
    swarm_leave(o, taken);
    return PyFloat_FromDouble(t);
}

static PyObject *Swarm_steps(SwarmObject *o, void *c) {
    (void)c;
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    uint64_t k = ds_swarm_step_count(o->s);
    swarm_leave(o, taken);
    return PyLong_FromUnsignedLongLong(k);
}

static PyObject *Swarm_n(SwarmObject *o, void *c) {
    (void)c;
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    size_t n = ds_swarm_n(o->s);
    swarm_leave(o, taken);
    return PyLong_FromSize_t(n);
}

static PyObject *Swarm_stop_reason(SwarmObject *o, void *c) {
    (void)c;
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    ds_stop_reason r = ds_swarm_stop_reason(o->s);
    swarm_leave(o, taken);
    return PyUnicode_FromString(ds_stop_reason_name(r));
}

/* The resolved parameters as a dict (the rows that apply to the swarm's delay law). */
static PyObject *params_dict(const ds_params *p) {
    PyObject *d = PyDict_New();
    for (size_t k = 0; d && k < nrows; k++) {
        if (rows[k].kinds &&
            !((unsigned)p->delay.kind < 32u && (rows[k].kinds & (1u << (unsigned)p->delay.kind))))
            continue;
        PyObject *v = row_value(k, (const unsigned char *)p, 0);
        if (!v || PyDict_SetItemString(d, rows[k].name, v)) {
            Py_XDECREF(v);
            Py_CLEAR(d);
            break;
        }
        Py_DECREF(v);
    }
    return d;
}

static PyObject *Swarm_params(SwarmObject *o, void *c) {
    (void)c;
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    PyObject *d = params_dict(ds_swarm_params(o->s));
    swarm_leave(o, taken);
    return d;
}

static PyObject *Swarm_observe(SwarmObject *o, PyObject *unused) {
    (void)unused;
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    ds_observables ob;
    ds_swarm_observe(o->s, &ob);
    swarm_leave(o, taken);
    return Py_BuildValue("{s:d,s:(dd),s:(dd),s:d,s:d,s:d,s:d,s:n,s:n}", "time", ob.time, "com",
                         ob.com[0], ob.com[1], "com_vel", ob.com_vel[0], ob.com_vel[1],
                         "mean_distance", ob.mean_distance, "polarization", ob.polarization,
                         "angular_momentum", ob.angular_momentum, "mean_speed", ob.mean_speed,
                         "n_ccw", (Py_ssize_t)ob.n_ccw, "n_cw", (Py_ssize_t)ob.n_cw);
}

static PyObject *Swarm_summary(SwarmObject *o, PyObject *args, PyObject *kwargs) {
    static char *kw[] = {"ring_fraction", "speed_tol", "alignment", NULL};
    ds_classify_params cp = ds_classify_params_default();
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "|ddd:summary", kw, &cp.ring_fraction,
                                     &cp.speed_tol, &cp.alignment))
        return NULL;
    ds_param_id id = DS_PARAM_NONE;
    char msg[200];
    if (ds_classify_params_check(&cp, &id, msg, sizeof msg) != DS_OK)
        return raise_param_id(DS_ERR_INVALID, id, msg);
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    ds_summary sm;
    ds_status st = ds_swarm_summary(o->s, &cp, &sm);
    swarm_leave(o, taken);
    if (st == DS_ERR_STATE)
        return raise_status(st, "summary",
                            "no averaging window yet: call integrate() first, or set_window()");
    if (st != DS_OK)
        return raise_status(st, "summary", NULL);
    return Py_BuildValue(
        "{s:d,s:d,s:n,s:d,s:d,s:(dd),s:d,s:d,s:d,s:s,s:d,s:d,s:K,s:K}", "t1", sm.t1, "t2", sm.t2,
        "samples", (Py_ssize_t)sm.samples, "mean_distance", sm.mean_distance, "com_speed",
        sm.com_speed, "com_vel_mean", sm.com_vel_mean[0], sm.com_vel_mean[1], "polarization",
        sm.polarization, "angular_momentum", sm.angular_momentum, "mean_speed", sm.mean_speed,
        "state", ds_state_name(sm.state), "ring_time", sm.ring_time, "compact_time",
        sm.compact_time, "ring_exits", (unsigned long long)sm.ring_exits, "compact_exits",
        (unsigned long long)sm.compact_exits);
}

static PyObject *Swarm_set_window(SwarmObject *o, PyObject *args) {
    double t1, t2;
    if (!PyArg_ParseTuple(args, "dd:set_window", &t1, &t2))
        return NULL;
    int taken = swarm_enter(o, 1);
    if (taken < 0)
        return NULL;
    ds_status st = ds_swarm_set_window(o->s, t1, t2);
    swarm_leave(o, taken);
    if (st == DS_ERR_INVALID)
        return raise_field(st, "window",
                           "needs 0 <= t1 <= t2 < inf (or both < 0: automatic) and, for a new "
                           "window, t1 >= the swarm's time");
    if (st != DS_OK)
        return raise_status(st, "set_window", NULL);
    Py_RETURN_NONE;
}

static PyObject *Swarm_set_threads(SwarmObject *o, PyObject *arg) {
    unsigned long long k;
    if (get_uint("threads", arg, INT_MAX, &k))
        return NULL;
    int taken = swarm_enter(o, 1);
    if (taken < 0)
        return NULL;
    ds_status st = ds_swarm_set_threads(o->s, (int)k);
    swarm_leave(o, taken);
    if (st != DS_OK)
        return raise_field(st, "threads", "must be at most 1024 (DS_MAX_THREADS)");
    Py_RETURN_NONE;
}

static PyObject *Swarm_checkpoint(SwarmObject *o, PyObject *arg) {
    PyObject *path = NULL;
    if (!PyUnicode_FSConverter(arg, &path))
        return NULL;
    int taken = swarm_enter(o, 0);
    if (taken < 0) {
        Py_DECREF(path);
        return NULL;
    }
    ds_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = ds_swarm_checkpoint_save(o->s, PyBytes_AS_STRING(path));
    Py_END_ALLOW_THREADS;
    swarm_leave(o, taken);
    if (st != DS_OK)
        raise_status(st, PyBytes_AS_STRING(path), NULL);
    Py_DECREF(path);
    if (st != DS_OK)
        return NULL;
    Py_RETURN_NONE;
}

static PyObject *Swarm_restart(PyObject *cls, PyObject *args, PyObject *kwargs) {
    static char *kw[] = {"path", "max_memory", NULL};
    PyObject *path = NULL, *maxmem_arg = NULL;
    size_t maxmem = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "O&|O:restart", kw, PyUnicode_FSConverter, &path,
                                     &maxmem_arg))
        return NULL;
    if (get_max_memory(maxmem_arg, &maxmem)) {
        Py_DECREF(path);
        return NULL;
    }
    ds_swarm *s = NULL;
    char msg[512] = "";
    ds_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = ds_swarm_checkpoint_read(PyBytes_AS_STRING(path), maxmem, &s, msg, sizeof msg);
    Py_END_ALLOW_THREADS;
    if (st != DS_OK) {
        raise_status(st, PyBytes_AS_STRING(path), msg);
        Py_DECREF(path);
        return NULL;
    }
    Py_DECREF(path);
    PyTypeObject *type = (PyTypeObject *)cls;
    PyObject *empty = PyTuple_New(0);
    SwarmObject *o = empty ? (SwarmObject *)type->tp_new(type, empty, NULL) : NULL;
    Py_XDECREF(empty);
    if (!o) {
        ds_swarm_free(s);
        return NULL;
    }
    o->s = s;
    return (PyObject *)o;
}

/* Attaches K tangent copies (ds_swarm_lyapunov_start): ParameterError naming the keyword of a
 * model they do not cover, or "k", "interval", "batches" for a value out of range. */
static PyObject *Swarm_lyapunov_start(SwarmObject *o, PyObject *args, PyObject *kwargs) {
    static char *kw[] = {"k", "interval", "seed", "batches", NULL};
    ds_lyapunov_params lp;
    ds_lyapunov_params_default(&lp);
    unsigned long long seed = lp.seed;
    Py_ssize_t k = 0, nb = (Py_ssize_t)lp.batches;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "n|dKn:lyapunov_start", kw, &k, &lp.interval,
                                     &seed, &nb))
        return NULL;
    if (k < 1)
        return raise_field(DS_ERR_INVALID, "k", "must be between 1 and 4 N");
    if (nb < 2)
        return raise_field(DS_ERR_INVALID, "batches", "must be at least 2");
    lp.k = (size_t)k;
    lp.seed = seed;
    lp.batches = (size_t)nb;
    int taken = swarm_enter(o, 1);
    if (taken < 0)
        return NULL;
    ds_param_id id = DS_PARAM_NONE;
    char msg[256] = "";
    ds_status st = ds_swarm_lyapunov_start(o->s, &lp, &id, msg, sizeof msg);
    swarm_leave(o, taken);
    if (st == DS_ERR_INVALID && id != DS_PARAM_NONE)
        return raise_param_id(st, id, msg);
    if (st == DS_ERR_INVALID)
        return raise_field(st, strstr(msg, "interval") ? "interval" : "k", msg);
    if (st != DS_OK)
        return raise_status(st, "lyapunov_start", msg);
    Py_RETURN_NONE;
}

/* The exponents so far (ds_swarm_lyapunov) as a dict of two arrays and the info. */
static PyObject *Swarm_lyapunov(SwarmObject *o, PyObject *unused) {
    (void)unused;
    int taken = swarm_enter(o, 0);
    if (taken < 0)
        return NULL;
    ds_lyapunov_info in;
    ds_status st = ds_swarm_lyapunov(o->s, NULL, NULL, &in);
    PyObject *e = NULL, *se = NULL;
    if (st == DS_OK) {
        npy_intp dims[1] = {(npy_intp)in.k};
        e = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
        se = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
        if (e && se)
            st = ds_swarm_lyapunov(o->s, PyArray_DATA((PyArrayObject *)e),
                                   PyArray_DATA((PyArrayObject *)se), &in);
    }
    swarm_leave(o, taken);
    if (st != DS_OK || !e || !se) {
        Py_XDECREF(e);
        Py_XDECREF(se);
        if (st == DS_ERR_STATE)
            return raise_status(st, "lyapunov",
                                "no tangent copies (lyapunov_start) or no QR interval inside "
                                "the window yet");
        return st != DS_OK ? raise_status(st, "lyapunov", NULL) : NULL;
    }
    return Py_BuildValue("{s:N,s:N,s:n,s:n,s:d,s:d,s:d}", "exponents", e, "stderr", se, "intervals",
                         (Py_ssize_t)in.intervals, "batches", (Py_ssize_t)in.batches, "interval",
                         in.interval, "t1", in.t1, "t2", in.t2);
}

static PyMethodDef Swarm_methods[] = {
    {"step", (PyCFunction)(void (*)(void))Swarm_step, METH_VARARGS | METH_KEYWORDS,
     "step(k=1): k Heun steps of dt."},
    {"integrate", (PyCFunction)(void (*)(void))Swarm_integrate, METH_VARARGS | METH_KEYWORDS,
     "integrate(t_end, callback=None, every=1) -> stop reason ('finished' or 'diverged')."},
    {"observe", (PyCFunction)Swarm_observe, METH_NOARGS, "Instantaneous observables (dict)."},
    {"_summary", (PyCFunction)(void (*)(void))Swarm_summary, METH_VARARGS | METH_KEYWORDS,
     "Window averages and the state (dict)."},
    {"set_window", (PyCFunction)Swarm_set_window, METH_VARARGS, "set_window(t1, t2)."},
    {"lyapunov_start", (PyCFunction)(void (*)(void))Swarm_lyapunov_start,
     METH_VARARGS | METH_KEYWORDS,
     "lyapunov_start(k, interval=1.0, seed=1, batches=10): K tangent copies from now on."},
    {"_lyapunov", (PyCFunction)Swarm_lyapunov, METH_NOARGS, "The exponents so far (dict)."},
    {"set_threads", (PyCFunction)Swarm_set_threads, METH_O, "set_threads(k)."},
    {"checkpoint", (PyCFunction)Swarm_checkpoint, METH_O, "checkpoint(path)."},
    {"restart", (PyCFunction)(void (*)(void))Swarm_restart,
     METH_VARARGS | METH_KEYWORDS | METH_CLASS, "restart(path, max_memory=0) -> Swarm."},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef Swarm_getset[] = {
    {"t", (getter)Swarm_time, NULL, "time k dt", NULL},
    {"steps", (getter)Swarm_steps, NULL, "steps taken", NULL},
    {"n", (getter)Swarm_n, NULL, "number of agents N", NULL},
    {"stop_reason", (getter)Swarm_stop_reason, NULL, "why the last run stopped", NULL},
    {"positions", (getter)Swarm_positions, NULL, "r_i, an N x 2 copy", NULL},
    {"velocities", (getter)Swarm_velocities, NULL, "v_i, an N x 2 copy", NULL},
    {"delays", (getter)Swarm_delays, NULL, "tau_ij, an N x N copy", NULL},
    {"params", (getter)Swarm_params, NULL, "the resolved parameters (dict)", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject SwarmType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "delayswarm._core._Swarm",
    .tp_basicsize = sizeof(SwarmObject),
    .tp_dealloc = (destructor)Swarm_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "The swarm (use delayswarm.Swarm).",
    .tp_methods = Swarm_methods,
    .tp_getset = Swarm_getset,
    .tp_init = (initproc)Swarm_init,
    .tp_new = Swarm_new,
};

/* ---------------------------------------------------------------- sweep */

/* A 1-d float64 array of a list or a number (kept in *hold). */
static int values_of(const char *name, PyObject *val, PyArrayObject **hold, const double **v,
                     size_t *n) {
    if (!val || val == Py_None) {
        *v = NULL;
        *n = 0;
        return 0;
    }
    PyArrayObject *a = as_array(name, val, 0);
    if (!a)
        return -1;
    if (PyArray_NDIM(a) > 1) {
        Py_DECREF(a);
        raise_field(DS_ERR_INVALID, name, "expected a number or a list of numbers");
        return -1;
    }
    if (PyArray_SIZE(a) == 0) { /* None, not [], means the model's own value */
        Py_DECREF(a);
        raise_field(DS_ERR_INVALID, name, "no values (None: the model's own)");
        return -1;
    }
    *hold = a;
    *v = PyArray_DATA(a);
    *n = (size_t)PyArray_SIZE(a);
    return 0;
}

typedef struct {
    job_base base;
    ds_sweep *sw;
    int threads;
    ds_status st;
} sweep_job;

static void sweep_fn(void *arg) {
    sweep_job *j = arg;
    ds_sweep_exec ex = {j->threads, job_cancelled, j->base.progress ? job_progress : NULL, j};
    j->st = ds_sweep_run(j->sw, &ex);
}

typedef struct {
    const char *name, *fmt;
    size_t off;
} rec_field;

#define RF(name, fmt)                                                                              \
    { #name, fmt, offsetof(ds_run_record, name) }
static const rec_field run_fields[] = {
    RF(run, "i8"),
    RF(point, "i8"),
    RF(realization, "i8"),
    RF(ic, "i8"),
    RF(n, "u8"),
    RF(a, "f8"),
    RF(mu, "f8"),
    RF(sigma, "f8"),
    RF(seed, "u8"),
    RF(delay_seed, "u8"),
    RF(mean_distance, "f8"),
    RF(state, "i4"),
    RF(stop_reason, "i4"),
    RF(com_speed, "f8"),
    RF(polarization, "f8"),
    RF(angular_momentum, "f8"),
    RF(mean_speed, "f8"),
    RF(final_time, "f8"),
    RF(wall_time, "f8"),
    RF(ring_time, "f8"),
    RF(compact_time, "f8"),
    RF(ring_exits, "u8"),
    RF(compact_exits, "u8"),
};
#undef RF

/* A structured array of nrec records of itemsize bytes described by fields. */
static PyObject *structured(const rec_field *fields, size_t nf, size_t itemsize, const void *data,
                            size_t nrec) {
    PyObject *names = PyList_New((Py_ssize_t)nf), *fmts = PyList_New((Py_ssize_t)nf),
             *offs = PyList_New((Py_ssize_t)nf), *spec = NULL, *arr = NULL;
    PyArray_Descr *descr = NULL;
    if (!names || !fmts || !offs)
        goto done;
    for (size_t k = 0; k < nf; k++) {
        PyList_SET_ITEM(names, (Py_ssize_t)k, PyUnicode_FromString(fields[k].name));
        PyList_SET_ITEM(fmts, (Py_ssize_t)k, PyUnicode_FromString(fields[k].fmt));
        PyList_SET_ITEM(offs, (Py_ssize_t)k, PyLong_FromSize_t(fields[k].off));
    }
    spec = Py_BuildValue("{s:O,s:O,s:O,s:n}", "names", names, "formats", fmts, "offsets", offs,
                         "itemsize", (Py_ssize_t)itemsize);
    if (!spec || !PyArray_DescrConverter(spec, &descr))
        goto done;
    npy_intp dims[1] = {(npy_intp)nrec};
    arr = PyArray_NewFromDescr(&PyArray_Type, descr, 1, dims, NULL, NULL, 0, NULL);
    if (arr && nrec)
        memcpy(PyArray_DATA((PyArrayObject *)arr), data, nrec * itemsize);
done:
    Py_XDECREF(names);
    Py_XDECREF(fmts);
    Py_XDECREF(offs);
    Py_XDECREF(spec);
    return arr;
}

static PyObject *raise_sweep(ds_status st, const ds_sweep_error *err) {
    char kw[64];
    switch (err->field) {
    case DS_SWEEP_P_AGENTS:
        snprintf(kw, sizeof kw, "n");
        break;
    case DS_SWEEP_P_REALIZATIONS:
        snprintf(kw, sizeof kw, "realizations");
        break;
    case DS_SWEEP_P_MODEL:
        keyword_of(ds_param_name(err->model), kw, sizeof kw);
        break;
    case DS_SWEEP_P_MAX_MEMORY:
        snprintf(kw, sizeof kw, "max_memory");
        break;
    default:
        keyword_of(ds_sweep_param_name(err->field), kw, sizeof kw);
        break;
    }
    return raise_field(st, kw, err->msg);
}

static PyObject *core_sweep(PyObject *self, PyObject *args, PyObject *kwargs) {
    (void)self;
    static char *kw[] = {"n",
                         "a",
                         "mu",
                         "sigma",
                         "realizations",
                         "ics",
                         "seed",
                         "delay_seed",
                         "per_run_initial",
                         "box",
                         "dt",
                         "t_end",
                         "window_t1",
                         "window_t2",
                         "delay_min",
                         "delay_max",
                         "ring_fraction",
                         "speed_tol",
                         "alignment",
                         "max_memory",
                         "threads",
                         "model",
                         "axes",
                         "progress",
                         NULL};
    ds_sweep_spec spec = ds_sweep_spec_default();
    PyObject *nv = NULL, *av = NULL, *muv = NULL, *sv = NULL, *model = NULL, *axes = NULL,
             *maxmem = NULL, *progress = NULL;
    unsigned long long R = spec.realizations, ics = spec.ics, seed = spec.seed,
                       dseed = spec.delay_seed;
    int per_run = 0, threads = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "|OOOOKKKKpddddddddddOiOOO:sweep", kw, &nv, &av,
                                     &muv, &sv, &R, &ics, &seed, &dseed, &per_run, &spec.box,
                                     &spec.dt, &spec.t_end, &spec.window_t1, &spec.window_t2,
                                     &spec.delay_min, &spec.delay_max, &spec.classify.ring_fraction,
                                     &spec.classify.speed_tol, &spec.classify.alignment, &maxmem,
                                     &threads, &model, &axes, &progress))
        return NULL;
    if (progress == Py_None)
        progress = NULL;
    if (progress && !PyCallable_Check(progress)) {
        PyErr_SetString(PyExc_TypeError, "progress: expected a callable(done, total) or None");
        return NULL;
    }
    spec.realizations = R;
    spec.ics = ics;
    spec.seed = seed;
    spec.delay_seed = dseed;
    spec.per_run_initial = per_run;
    spec.max_memory = 0;
    if (get_max_memory(maxmem, &spec.max_memory))
        return NULL;
    PyArrayObject *hold[4] = {NULL, NULL, NULL, NULL}, **axis_hold = NULL;
    ds_sweep_axis *ax = NULL;
    size_t nax = 0;
    held_arrays h = {0};
    PyObject *result = NULL;
    ds_sweep *sw = NULL;
    if (values_of("n", nv, &hold[0], &spec.agents, &spec.n_agents) ||
        values_of("a", av, &hold[1], &spec.coupling, &spec.n_coupling) ||
        values_of("mu", muv, &hold[2], &spec.mu, &spec.n_mu) ||
        values_of("sigma", sv, &hold[3], &spec.sigma, &spec.n_sigma))
        goto done;
    if (model && model != Py_None) {
        if (!PyDict_Check(model)) {
            PyErr_SetString(PyExc_TypeError, "model: expected a dict");
            goto done;
        }
        if (apply_kwargs(model, &spec.model, &spec.model.delay, &h, "sweep"))
            goto done;
        if (h.delays || h.initial || h.graph_matrix) {
            PyErr_SetString(PyExc_TypeError,
                            "sweep() takes no delays, initial or graph_matrix array (they belong "
                            "to one N)");
            goto done;
        }
    }
    if (axes && axes != Py_None) {
        if (!PyDict_Check(axes)) {
            PyErr_SetString(PyExc_TypeError, "axes: expected a dict of name: values");
            goto done;
        }
        size_t cap = (size_t)PyDict_Size(axes);
        ax = PyMem_Calloc(cap ? cap : 1, sizeof *ax);
        axis_hold = PyMem_Calloc(cap ? cap : 1, sizeof *axis_hold);
        if (!ax || !axis_hold) {
            PyErr_NoMemory();
            goto done;
        }
        PyObject *key, *val;
        Py_ssize_t pos = 0;
        while (PyDict_Next(axes, &pos, &key, &val)) {
            const char *name = PyUnicode_AsUTF8(key);
            if (!name || values_of(name, val, &axis_hold[nax], &ax[nax].values, &ax[nax].count))
                goto done;
            ax[nax++].param = name;
        }
        spec.axes = ax;
        spec.n_axes = nax;
    }
    ds_sweep_error err;
    memset(&err, 0, sizeof err);
    ds_status st = ds_sweep_create_ex(&spec, &sw, &err);
    if (st != DS_OK) {
        raise_sweep(st, &err);
        goto done;
    }
    sweep_job job = {
        .base.fn = sweep_fn, .base.progress = progress, .sw = sw, .threads = threads, .st = DS_OK};
    if (run_job(&job.base) < 0)
        goto done;
    if (job.st != DS_OK) {
        raise_status(job.st, "sweep", NULL);
        goto done;
    }
    ds_run_record *recs = NULL;
    size_t nrec = 0;
    st = ds_sweep_records(sw, &recs, &nrec);
    if (st != DS_OK) {
        raise_status(st, "sweep", NULL);
        goto done;
    }
    result = structured(run_fields, sizeof run_fields / sizeof run_fields[0], sizeof(ds_run_record),
                        recs, nrec);
    free(recs);
done:
    ds_sweep_free(sw);
    for (int k = 0; k < 4; k++)
        Py_XDECREF(hold[k]);
    for (size_t k = 0; axis_hold && k < nax; k++)
        Py_XDECREF(axis_hold[k]);
    PyMem_Free(axis_hold);
    PyMem_Free(ax);
    release_held(&h);
    return result;
}

/* ---------------------------------------------------------------- delay laws */

static PyObject *core_law_check(PyObject *self, PyObject *law) {
    (void)self;
    ds_delay_dist d;
    held_arrays h = {0};
    int rc = law_from(law, &d, &h);
    PyObject *out = NULL;
    if (rc == 0) {
        out = PyDict_New();
        for (size_t k = 0; out && k < nrows; k++) {
            if (!is_delay_row(k) || !strcmp(rows[k].name, "nsamples") ||
                (rows[k].kinds && !(rows[k].kinds & (1u << (unsigned)d.kind))))
                continue;
            PyObject *v = row_value(k, (const unsigned char *)&d, offsetof(ds_params, delay));
            if (!v || PyDict_SetItemString(out, rows[k].name, v))
                Py_CLEAR(out);
            Py_XDECREF(v);
        }
        PyObject *m =
            out ? Py_BuildValue("(dd)", ds_delay_dist_mean(&d), ds_delay_dist_variance(&d)) : NULL;
        PyObject *tuple = m ? Py_BuildValue("(OO)", out, m) : NULL;
        Py_XDECREF(m);
        Py_XDECREF(out);
        out = tuple;
    }
    release_held(&h);
    return out;
}

/* pdf, cdf or quantile of a law over an array. */
static PyObject *core_law_eval(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *law, *x;
    const char *what;
    if (!PyArg_ParseTuple(args, "OsO:law_eval", &law, &what, &x))
        return NULL;
    ds_delay_dist d;
    held_arrays h = {0};
    PyObject *out = NULL;
    PyArrayObject *xa = NULL;
    if (law_from(law, &d, &h))
        goto done;
    xa = as_array("x", x, 0);
    if (!xa)
        goto done;
    out = PyArray_SimpleNew(PyArray_NDIM(xa), PyArray_DIMS(xa), NPY_DOUBLE);
    if (!out)
        goto done;
    const double *in = PyArray_DATA(xa);
    double *o = PyArray_DATA((PyArrayObject *)out);
    npy_intp m = PyArray_SIZE(xa);
    for (npy_intp i = 0; i < m; i++)
        o[i] = what[0] == 'p'                 ? ds_delay_dist_pdf(&d, in[i])
               : what[0] == 'c'               ? ds_delay_dist_cdf(&d, in[i])
               : (in[i] > 0.0 && in[i] < 1.0) ? ds_delay_dist_quantile(&d, in[i])
                                              : NAN;
done:
    Py_XDECREF(xa);
    release_held(&h);
    return out;
}

static PyObject *core_law_laplace(PyObject *self, PyObject *args) {
    (void)self;
    PyObject *law, *lam;
    int exact = 1;
    if (!PyArg_ParseTuple(args, "OO|p:laplace", &law, &lam, &exact))
        return NULL;
    ds_delay_dist d;
    held_arrays h = {0};
    PyObject *out = NULL, *la = NULL;
    if (law_from(law, &d, &h))
        goto done;
    if (d.kind == DS_DELAY_MATRIX) {
        raise_field(DS_ERR_INVALID, "delay_kind", "a delay matrix has no Laplace transform");
        goto done;
    }
    la = PyArray_FROMANY(lam, NPY_CDOUBLE, 0, 0, NPY_ARRAY_CARRAY | NPY_ARRAY_FORCECAST);
    if (!la) {
        PyErr_Clear();
        PyErr_SetString(PyExc_TypeError, "lambda: expected a complex number or array");
        goto done;
    }
    PyArrayObject *a = (PyArrayObject *)la;
    out = PyArray_SimpleNew(PyArray_NDIM(a), PyArray_DIMS(a), NPY_CDOUBLE);
    if (!out)
        goto done;
    const double _Complex *in = PyArray_DATA(a);
    double _Complex *o = PyArray_DATA((PyArrayObject *)out);
    for (npy_intp i = 0; i < PyArray_SIZE(a); i++) {
        double _Complex L = NAN;
        if (ds_delay_dist_laplace_eval(&d, exact ? DS_LAPLACE_EXACT : DS_LAPLACE_APPROX, in[i], &L,
                                       NULL) != DS_OK)
            L = NAN;
        o[i] = L;
    }
done:
    Py_XDECREF(la);
    release_held(&h);
    return out;
}

/* ---------------------------------------------------------------- stability, bifurcation */

static PyObject *core_stability(PyObject *self, PyObject *args, PyObject *kwargs) {
    (void)self;
    static char *kw[] = {"a", "law", "shift", "nodes", "tail", NULL};
    ds_stability_params sp = ds_stability_params_default();
    PyObject *law = Py_None;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "d|Odid:stability", kw, &sp.a, &law, &sp.shift,
                                     &sp.nodes, &sp.tail))
        return NULL;
    held_arrays h = {0};
    PyObject *out = NULL;
    if (law_from(law, &sp.delay, &h))
        goto done;
    ds_param_id id = DS_PARAM_NONE;
    char msg[512] = "";
    ds_status st = ds_stability_check(&sp, &id, msg, sizeof msg);
    if (st != DS_OK) {
        if (id == DS_PARAM_NONE)
            raise_field(st, "nodes", msg);
        else
            raise_param_id(st, id, msg);
        goto done;
    }
    ds_stability_result r;
    Py_BEGIN_ALLOW_THREADS;
    st = ds_stability_compute(&sp, &r);
    Py_END_ALLOW_THREADS;
    if (st != DS_OK) {
        raise_status(st, "stability", NULL);
        goto done;
    }
    npy_intp dims[1] = {(npy_intp)r.count};
    PyObject *roots = PyArray_SimpleNew(1, dims, NPY_CDOUBLE);
    PyObject *res = PyArray_SimpleNew(1, dims, NPY_DOUBLE);
    if (roots && res) {
        memcpy(PyArray_DATA((PyArrayObject *)roots), r.root, r.count * sizeof r.root[0]);
        memcpy(PyArray_DATA((PyArrayObject *)res), r.residual, r.count * sizeof r.residual[0]);
        Py_complex triv = {creal(r.trivial), cimag(r.trivial)};
        out =
            Py_BuildValue("{s:O,s:O,s:i,s:D,s:d,s:i}", "roots", roots, "residual", res, "unstable",
                          r.unstable, "trivial", &triv, "bound", r.bound, "nodes", r.nodes);
    }
    Py_XDECREF(roots);
    Py_XDECREF(res);
done:
    release_held(&h);
    return out;
}

static PyObject *curve_dict(const ds_curve *c) {
    npy_intp dims[1] = {(npy_intp)c->count};
    PyObject *om = PyArray_SimpleNew(1, dims, NPY_DOUBLE),
             *a = PyArray_SimpleNew(1, dims, NPY_DOUBLE),
             *mu = PyArray_SimpleNew(1, dims, NPY_DOUBLE), *out = NULL;
    if (om && a && mu) {
        double *po = PyArray_DATA((PyArrayObject *)om), *pa = PyArray_DATA((PyArrayObject *)a),
               *pm = PyArray_DATA((PyArrayObject *)mu);
        for (size_t i = 0; i < c->count; i++) {
            po[i] = c->pts[i].omega;
            pa[i] = c->pts[i].a;
            pm[i] = c->pts[i].mu;
        }
        out =
            Py_BuildValue("{s:s,s:i,s:O,s:O,s:O,s:d,s:(ddd)}", "kind", ds_curve_kind_name(c->kind),
                          "n", c->n, "omega", om, "a", a, "mu", mu, "max_deviation",
                          c->max_deviation, "part", c->part.omega, c->part.a, c->part.mu);
    }
    Py_XDECREF(om);
    Py_XDECREF(a);
    Py_XDECREF(mu);
    return out;
}

static PyObject *core_bifurcation(PyObject *self, PyObject *args, PyObject *kwargs) {
    (void)self;
    static char *kw[] = {"sigma",  "law",    "lower",    "upper", "n_max", "a_max",
                         "mu_max", "points", "part_tol", "exact", NULL};
    ds_bifurcation_params bp = ds_bifurcation_params_default();
    PyObject *law = Py_None;
    Py_ssize_t points = (Py_ssize_t)bp.points;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "|dOddiddndp:bifurcation", kw, &bp.sigma, &law,
                                     &bp.lower, &bp.upper, &bp.n_max, &bp.a_max, &bp.mu_max,
                                     &points, &bp.part_tol, &bp.exact))
        return NULL;
    bp.points = points < 0 ? 0 : (size_t)points;
    held_arrays h = {0};
    PyObject *out = NULL;
    if (law != Py_None && law_from(law, &bp.delay, &h))
        goto done;
    ds_bifurcation *b = NULL;
    ds_status st;
    Py_BEGIN_ALLOW_THREADS;
    st = ds_bifurcation_create(&bp, &b);
    Py_END_ALLOW_THREADS;
    if (st != DS_OK) {
        raise_status(st, "bifurcation",
                     st == DS_ERR_INVALID ? "parameters out of range (sigma >= 0, n_max >= 0, "
                                            "a_max >= 0, mu_max > 0, points >= 2)"
                                          : NULL);
        goto done;
    }
    size_t nc = ds_bifurcation_curve_count(b);
    out = PyList_New((Py_ssize_t)nc);
    for (size_t i = 0; out && i < nc; i++) {
        PyObject *c = curve_dict(ds_bifurcation_curve(b, i));
        if (!c)
            Py_CLEAR(out);
        else
            PyList_SET_ITEM(out, (Py_ssize_t)i, c);
    }
    ds_bifurcation_free(b);
done:
    release_held(&h);
    return out;
}

/* ---------------------------------------------------------------- mean field */

typedef struct {
    job_base base;
    ds_meanfield *m;
    ds_stop_reason reason;
    ds_status st;
} meanfield_job;

static void meanfield_fn(void *arg) {
    meanfield_job *j = arg;
    j->st = ds_meanfield_integrate_cb(j->m, job_cancelled, j, &j->reason);
}

static PyObject *core_meanfield(PyObject *self, PyObject *args, PyObject *kwargs) {
    (void)self;
    static char *kw[] = {"a",     "t_end", "law",       "dt",        "r0",         "v0", "history",
                         "swirl", "tail",  "window_t1", "window_t2", "max_memory", NULL};
    ds_meanfield_params mp = ds_meanfield_params_default();
    double t_end;
    PyObject *law = Py_None;
    const char *history = "constant";
    PyObject *maxmem = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "dd|Od(dd)(dd)sddddO:meanfield", kw, &mp.a,
                                     &t_end, &law, &mp.dt, &mp.r0[0], &mp.r0[1], &mp.v0[0],
                                     &mp.v0[1], &history, &mp.swirl, &mp.tail, &mp.window_t1,
                                     &mp.window_t2, &maxmem))
        return NULL;
    if (get_max_memory(maxmem, &mp.max_memory))
        return NULL;
    if (!strcmp(history, "constant"))
        mp.history = DS_HISTORY_CONSTANT;
    else if (!strcmp(history, "linear"))
        mp.history = DS_HISTORY_LINEAR;
    else
        return raise_field(DS_ERR_INVALID, "history", "must be 'constant' or 'linear'");
    held_arrays h = {0};
    PyObject *out = NULL;
    ds_meanfield *m = NULL;
    if (law_from(law, &mp.delay, &h))
        goto done;
    ds_param_id id = DS_PARAM_NONE;
    char msg[512] = "";
    ds_status st = ds_meanfield_check(&mp, t_end, &id, msg, sizeof msg);
    if (st != DS_OK) {
        if (id == DS_PARAM_NONE)
            raise_field(st, "meanfield", msg);
        else
            raise_param_id(st, id, msg);
        goto done;
    }
    st = ds_meanfield_create(&mp, t_end, &m);
    if (st != DS_OK) {
        raise_status(st, "meanfield", NULL);
        goto done;
    }
    meanfield_job job = {.base.fn = meanfield_fn, .m = m, .reason = DS_STOP_NONE, .st = DS_OK};
    if (run_job(&job.base) < 0)
        goto done;
    if (job.st != DS_OK) {
        raise_status(job.st, "meanfield", NULL);
        goto done;
    }
    const double *R, *V;
    size_t cnt = ds_meanfield_samples(m, &R, &V);
    double dt = ds_meanfield_dt(m);
    npy_intp d1[1] = {(npy_intp)cnt}, d2[2] = {(npy_intp)cnt, 2};
    PyObject *t = PyArray_SimpleNew(1, d1, NPY_DOUBLE), *Ra = PyArray_SimpleNew(2, d2, NPY_DOUBLE),
             *Va = PyArray_SimpleNew(2, d2, NPY_DOUBLE), *sm = NULL;
    ds_meanfield_summary s;
    if (t && Ra && Va) {
        double *pt = PyArray_DATA((PyArrayObject *)t);
        for (size_t i = 0; i < cnt; i++)
            pt[i] = (double)i * dt;
        memcpy(PyArray_DATA((PyArrayObject *)Ra), R, cnt * 2 * sizeof *R);
        memcpy(PyArray_DATA((PyArrayObject *)Va), V, cnt * 2 * sizeof *V);
        st = ds_meanfield_summarize(m, &s);
        if (st == DS_OK)
            sm = Py_BuildValue("{s:d,s:d,s:s,s:d,s:d,s:d,s:(dd),s:(dd)}", "t1", s.t1, "t2", s.t2,
                               "state", ds_state_name(s.state), "speed", s.speed, "radius",
                               s.radius, "frequency", s.frequency, "center", s.center[0],
                               s.center[1], "velocity", s.velocity[0], s.velocity[1]);
        else
            raise_status(st, "meanfield", NULL);
    }
    if (sm)
        out = Py_BuildValue("{s:O,s:O,s:O,s:O,s:s}", "t", t, "R", Ra, "V", Va, "summary", sm,
                            "stop_reason", ds_stop_reason_name(job.reason));
    Py_XDECREF(t);
    Py_XDECREF(Ra);
    Py_XDECREF(Va);
    Py_XDECREF(sm);
done:
    ds_meanfield_free(m);
    release_held(&h);
    return out;
}

/* ---------------------------------------------------------------- rotating waves */

/* One wave computation on the worker thread: Newton from the start, the spectrum at the wave
 * (roots > 0), the continuation (cont >= 0) with the spectrum as its stability; each call polls
 * the job's cancel (a pending signal), exactly as the CLI's `wave` makes them. */
typedef struct {
    job_base base;
    const ds_params *p;
    const ds_wave_system *sys;
    ds_wave_start start;
    const double *state;
    ds_wave_options opt;
    size_t roots, points, every;
    int cont, want_vectors;
    double from, to;
    ds_wave w;
    ds_wave_spectrum_result *spec, *cspec;
    double _Complex *vectors;
    ds_wave_cont_result cr;
    ds_status st, spec_st; /* Newton's or the continuation's; the spectrum's */
    int stage;             /* where st failed: 0 Newton, 1 spectrum, 2 continuation */
    char msg[512], spec_msg[512];
} wave_job;

/* The continuation's stability: the certified count and the rightmost non-trivial root (the
 * CLI's stability_cb); DS_ERR_INTERRUPTED when the job was cancelled. */
static ds_status wave_stability(void *ctx, const ds_wave_system *sys, const ds_wave *w,
                                ds_wave_stability *out) {
    wave_job *j = ctx;
    ds_wave_spectrum_params sp = ds_wave_spectrum_params_default();
    sp.roots = j->roots;
    ds_stop_reason why = DS_STOP_FINISHED;
    ds_status st = ds_wave_spectrum(sys, w->rho, w->omega, &sp, j->cspec, NULL, job_cancelled, j,
                                    &why, NULL, 0);
    if (st == DS_OK && why == DS_STOP_INTERRUPTED)
        return DS_ERR_INTERRUPTED;
    if (st != DS_OK)
        return st;
    out->unstable = j->cspec->unstable;
    out->re = out->im = NAN;
    for (size_t k = 0; k < j->cspec->count; k++)
        if (j->cspec->root[k].kind == DS_WAVE_ROOT_NONTRIVIAL) {
            out->re = creal(j->cspec->root[k].lambda);
            out->im = fabs(cimag(j->cspec->root[k].lambda));
            break;
        }
    return DS_OK;
}

static void wave_fn(void *arg) {
    wave_job *j = arg;
    j->st = ds_wave_find(j->sys, j->start, j->state, &j->opt, &j->w, j->msg, sizeof j->msg);
    if (j->st != DS_OK)
        return;
    j->spec_st = DS_OK;
    if (j->roots) {
        ds_wave_spectrum_params sp = ds_wave_spectrum_params_default();
        sp.roots = j->roots;
        ds_stop_reason why = DS_STOP_FINISHED;
        j->spec_st = ds_wave_spectrum(j->sys, j->w.rho, j->w.omega, &sp, j->spec, j->vectors,
                                      job_cancelled, j, &why, j->spec_msg, sizeof j->spec_msg);
        if (j->spec_st == DS_OK && why == DS_STOP_INTERRUPTED)
            j->spec_st = DS_ERR_INTERRUPTED;
        if (j->spec_st == DS_ERR_INVALID || j->spec_st == DS_ERR_INTERRUPTED) {
            j->st = j->spec_st;
            j->stage = 1;
            snprintf(j->msg, sizeof j->msg, "%s", j->spec_msg);
            return;
        }
    }
    if (j->cont < 0)
        return;
    ds_wave_cont_options co = ds_wave_cont_options_default();
    co.param = (ds_wave_cont_param)j->cont;
    co.from = j->from;
    co.to = j->to;
    co.points = j->points;
    co.stability_every = j->every;
    co.newton.tol = j->opt.tol;
    co.newton.max_iter = j->opt.max_iter;
    co.cancel = job_cancelled;
    co.cancel_ctx = j;
    if (j->roots) {
        co.stability = wave_stability;
        co.stability_ctx = j;
    }
    j->stage = 2;
    j->st = ds_wave_continue(j->p, &j->w, &co, &j->cr, j->msg, sizeof j->msg);
}

static PyObject *array_of(int nd, npy_intp *dims, int type, const void *data, size_t bytes) {
    PyObject *a = PyArray_SimpleNew(nd, dims, type);
    if (a && bytes)
        memcpy(PyArray_DATA((PyArrayObject *)a), data, bytes);
    return a;
}

static PyObject *wave_dict(const ds_wave *w) {
    npy_intp d2[2] = {(npy_intp)w->n, 2}, dh[1] = {(npy_intp)w->iterations + 1};
    PyObject *rho = array_of(2, d2, NPY_DOUBLE, w->rho, 2 * w->n * sizeof *w->rho);
    PyObject *hist = array_of(1, dh, NPY_DOUBLE, w->history, (w->iterations + 1) * sizeof(double));
    PyObject *d =
        rho && hist
            ? Py_BuildValue("{s:d,s:O,s:(dd),s:d,s:d,s:d,s:d,s:n,s:O}", "omega", w->omega, "rho",
                            rho, "center", w->center[0], w->center[1], "com_radius", w->com_radius,
                            "mean_distance", w->mean_distance, "radius", w->radius, "residual",
                            w->residual, "iterations", (Py_ssize_t)w->iterations, "history", hist)
            : NULL;
    Py_XDECREF(rho);
    Py_XDECREF(hist);
    return d;
}

static PyObject *spectrum_dict(const ds_wave_spectrum_result *r, const double _Complex *vec,
                               size_t n) {
    static const char *kinds[] = {"nontrivial", "rotation", "translation"};
    npy_intp d1[1] = {(npy_intp)r->count}, dv[2] = {(npy_intp)r->count, (npy_intp)(2 * n)};
    PyObject *roots = PyArray_SimpleNew(1, d1, NPY_CDOUBLE),
             *mult = PyArray_SimpleNew(1, d1, NPY_INT), *res = PyArray_SimpleNew(1, d1, NPY_DOUBLE),
             *kind = PyList_New((Py_ssize_t)r->count);
    PyObject *vectors = vec ? array_of(2, dv, NPY_CDOUBLE, vec, r->count * 2 * n * sizeof *vec)
                            : Py_NewRef(Py_None);
    PyObject *d = NULL;
    if (roots && mult && res && kind && vectors) {
        for (size_t k = 0; k < r->count; k++) {
            ((double _Complex *)PyArray_DATA((PyArrayObject *)roots))[k] = r->root[k].lambda;
            ((int *)PyArray_DATA((PyArrayObject *)mult))[k] = r->root[k].multiplicity;
            ((double *)PyArray_DATA((PyArrayObject *)res))[k] = r->root[k].residual;
            PyList_SET_ITEM(kind, (Py_ssize_t)k, PyUnicode_FromString(kinds[r->root[k].kind]));
        }
        d = Py_BuildValue("{s:O,s:O,s:O,s:O,s:O,s:i,s:i,s:d,s:d,s:l,s:i}", "roots", roots,
                          "multiplicity", mult, "kind", kind, "residual", res, "vectors", vectors,
                          "unstable", r->unstable, "listed_unstable", r->listed_unstable, "bound",
                          r->bound, "wave_residual", r->wave_residual, "evaluations",
                          r->evaluations, "expansions", r->expansions);
    }
    Py_XDECREF(roots);
    Py_XDECREF(mult);
    Py_XDECREF(res);
    Py_XDECREF(kind);
    Py_XDECREF(vectors);
    return d;
}

static PyObject *branch_dict(const ds_wave_cont_result *r, const char *param) {
    npy_intp d1[1] = {(npy_intp)r->npoints}, df[1] = {(npy_intp)r->nfolds},
             dh[1] = {(npy_intp)r->nhopf};
    enum { NCOL = 10 };
    static const char *names[NCOL] = {"param",  "omega",    "com_radius", "mean_distance",
                                      "radius", "residual", "fold",       "unstable",
                                      "re",     "im"};
    PyObject *col[NCOL] = {NULL}, *d = PyDict_New();
    int ok = d != NULL;
    for (int c = 0; ok && c < NCOL; c++) {
        const int type = c == 6 ? NPY_BOOL : c == 7 ? NPY_INT : NPY_DOUBLE;
        ok = (col[c] = PyArray_SimpleNew(1, d1, type)) != NULL;
    }
    for (size_t k = 0; ok && k < r->npoints; k++) {
        const ds_wave_cont_point *p = &r->points[k];
        const double v[6] = {p->param,         p->omega,  p->com_radius,
                             p->mean_distance, p->radius, p->residual};
        for (int c = 0; c < 6; c++)
            ((double *)PyArray_DATA((PyArrayObject *)col[c]))[k] = v[c];
        ((npy_bool *)PyArray_DATA((PyArrayObject *)col[6]))[k] = p->fold != 0;
        ((int *)PyArray_DATA((PyArrayObject *)col[7]))[k] = p->has_stability ? p->unstable : -1;
        ((double *)PyArray_DATA((PyArrayObject *)col[8]))[k] = p->has_stability ? p->re : NAN;
        ((double *)PyArray_DATA((PyArrayObject *)col[9]))[k] = p->has_stability ? p->im : NAN;
    }
    for (int c = 0; ok && c < NCOL; c++)
        ok = PyDict_SetItemString(d, names[c], col[c]) == 0;
    PyObject *folds = ok ? array_of(1, df, NPY_DOUBLE, r->folds, r->nfolds * sizeof(double)) : NULL;
    PyObject *hopf = ok ? array_of(1, dh, NPY_DOUBLE, r->hopf, r->nhopf * sizeof(double)) : NULL;
    PyObject *more = folds && hopf
                         ? Py_BuildValue("{s:s,s:O,s:O,s:s,s:s,s:d}", "name", param, "folds", folds,
                                         "hopf", hopf, "end", ds_wave_cont_end_name(r->end), "loss",
                                         ds_wave_loss_name(r->loss), "param_c", r->param_c)
                         : NULL;
    ok = more && PyDict_Update(d, more) == 0;
    for (int c = 0; c < NCOL; c++)
        Py_XDECREF(col[c]);
    Py_XDECREF(folds);
    Py_XDECREF(hopf);
    Py_XDECREF(more);
    if (!ok)
        Py_CLEAR(d);
    return d;
}

/* The keyword a library refusal of the wave's options is about: the message's "name:" prefix
 * (the library names its options so), else the stage's. */
static const char *wave_field(const wave_job *j) {
    static const char *const map[][2] = {{"tol", "tol"},       {"max-iter", "max_iter"},
                                         {"points", "points"}, {"sigma", "to"},
                                         {"a", "to"},          {"mu", "to"},
                                         {"N", "to"}};
    const char *colon = strchr(j->msg, ':');
    const size_t len = colon ? (size_t)(colon - j->msg) : 0;
    for (size_t k = 0; k < sizeof map / sizeof map[0]; k++)
        if (len == strlen(map[k][0]) && !strncmp(j->msg, map[k][0], len))
            return map[k][1];
    if (j->stage == 1)
        return j->p->repulsion > 0 ? "repulsion" : "roots";
    return j->stage == 2 ? "cont" : "state";
}

/* The job's outcome as a dict, or NULL with the exception of its failure. */
static PyObject *wave_result(const wave_job *j, const char *start_name, const char *cont_name) {
    if (j->st == DS_ERR_INVALID)
        return raise_field(j->st, wave_field(j), j->msg);
    if (j->st != DS_OK) {
        char what[96];
        snprintf(what, sizeof what,
                 j->stage == 2 ? "wave, continuation in %s" : "wave from the %s start",
                 j->stage == 2 ? cont_name : start_name);
        return raise_status(j->st, what, j->msg);
    }
    PyObject *w = wave_dict(&j->w), *spec = NULL, *branch = NULL, *out = NULL;
    if (j->roots && j->spec_st == DS_OK)
        spec = spectrum_dict(j->spec, j->vectors, j->w.n);
    else
        spec = Py_NewRef(Py_None);
    branch = j->cont >= 0 ? branch_dict(&j->cr, cont_name) : Py_NewRef(Py_None);
    if (w && spec && branch)
        out = Py_BuildValue("{s:s,s:O,s:O,s:s,s:O}", "start", start_name, "wave", w, "spectrum",
                            spec, "spectrum_error",
                            j->roots && j->spec_st != DS_OK ? j->spec_msg : "", "branch", branch);
    Py_XDECREF(w);
    Py_XDECREF(spec);
    Py_XDECREF(branch);
    return out;
}

/* The start's name into *start (state given: "state"), or -1 with ParameterError. */
static int wave_start_of(const char *name, int have_state, ds_wave_start *start) {
    static const ds_wave_start all[] = {DS_WAVE_START_COLLAPSED, DS_WAVE_START_SPLAY,
                                        DS_WAVE_START_STATE};
    if (!name) {
        *start = have_state ? DS_WAVE_START_STATE : DS_WAVE_START_COLLAPSED;
        return 0;
    }
    for (size_t k = 0; k < 3; k++)
        if (!strcmp(name, ds_wave_start_name(all[k]))) {
            *start = all[k];
            if ((*start == DS_WAVE_START_STATE) != (have_state != 0)) {
                raise_field(DS_ERR_INVALID, have_state ? "state" : "start",
                            have_state ? "only with start='state'" : "'state' needs state=");
                return -1;
            }
            return 0;
        }
    raise_field(DS_ERR_INVALID, "start", "must be 'collapsed', 'splay' or 'state'");
    return -1;
}

/* _wave(swarm, params, start, state, tol, max_iter, roots, vectors, cont, to, points,
 * stability_every): see delayswarm.wave. */
static PyObject *core_wave(PyObject *self, PyObject *args, PyObject *kwargs) {
    (void)self;
    static char *kw[] = {"swarm",    "params",          "start",   "state", "tol",
                         "max_iter", "roots",           "vectors", "cont",  "to",
                         "points",   "stability_every", NULL};
    PyObject *swarm = Py_None, *params = Py_None, *state_obj = Py_None;
    const char *start_name = NULL, *cont_name = NULL;
    ds_wave_options opt = ds_wave_options_default();
    Py_ssize_t max_iter = (Py_ssize_t)opt.max_iter, roots = 20, points = 100, every = 1;
    int want_vectors = 0;
    double to = NAN;
    if (!PyArg_ParseTupleAndKeywords(args, kwargs, "|OOzOdnnpzdnn:wave", kw, &swarm, &params,
                                     &start_name, &state_obj, &opt.tol, &max_iter, &roots,
                                     &want_vectors, &cont_name, &to, &points, &every))
        return NULL;
    if (max_iter < 0 || roots < 0 || points < 0 || every < 0)
        return raise_field(DS_ERR_INVALID,
                           max_iter < 0 ? "max_iter"
                           : roots < 0  ? "roots"
                           : points < 0 ? "points"
                                        : "stability_every",
                           "must be >= 0");
    opt.max_iter = (size_t)max_iter;
    int cont = -1;
    if (cont_name) {
        for (int k = 0; k <= DS_WAVE_CONT_N; k++)
            if (!strcmp(cont_name, ds_wave_cont_param_name((ds_wave_cont_param)k)))
                cont = k;
        if (cont < 0)
            return raise_field(DS_ERR_INVALID, "cont", "must be 'sigma', 'a', 'mu' or 'N'");
        if (isnan(to))
            return raise_field(DS_ERR_INVALID, "to", "cont needs to=, the continuation's end");
    } else if (!isnan(to)) {
        return raise_field(DS_ERR_INVALID, "to", "only with cont=");
    }
    ds_params p;
    held_arrays h = {0};
    ds_wave_system sys = {0};
    PyArrayObject *state_arr = NULL;
    double *state = NULL;
    PyObject *out = NULL;
    wave_job j = {.base.fn = wave_fn, .cont = cont, .to = to};
    const int from_swarm = swarm != Py_None;
    char msg[512] = "";
    if (from_swarm) {
        if (!PyObject_TypeCheck(swarm, &SwarmType) || !((SwarmObject *)swarm)->s) {
            PyErr_SetString(PyExc_TypeError, "wave: swarm must be a delayswarm.Swarm");
            goto done;
        }
        SwarmObject *so = (SwarmObject *)swarm;
        int taken = swarm_enter(so, 0);
        if (taken < 0)
            goto done;
        const size_t n = ds_swarm_n(so->s);
        p = *ds_swarm_params(so->s);
        state = malloc(4 * n * sizeof *state);
        double *rv = malloc(4 * n * sizeof *rv);
        ds_status st =
            state && rv ? ds_wave_system_from_swarm(so->s, &sys, msg, sizeof msg) : DS_ERR_NOMEM;
        if (st == DS_OK) {
            ds_swarm_positions(so->s, rv);
            ds_swarm_velocities(so->s, rv + 2 * n);
            for (size_t i = 0; i < n; i++)
                for (int c = 0; c < 2; c++) {
                    state[4 * i + c] = rv[2 * i + c];
                    state[4 * i + 2 + c] = rv[2 * n + 2 * i + c];
                }
        }
        free(rv);
        swarm_leave(so, taken);
        if (st != DS_OK) {
            raise_field(st, "swarm", msg);
            goto done;
        }
        /* The swarm's arrays (delays, graph_matrix, samples, initial) were the caller's, gone. */
        if (cont >= 0 && (p.delay_matrix || p.graph_matrix || p.delay.samples)) {
            raise_field(DS_ERR_INVALID, "cont",
                        "a Swarm made with arrays cannot be continued (pass its keywords)");
            goto done;
        }
        p.initial = NULL;
        if (!start_name)
            start_name = "state";
    } else {
        if (params != Py_None && !PyDict_Check(params)) {
            PyErr_SetString(PyExc_TypeError, "wave: params must be a dict");
            goto done;
        }
        if (params_from(params == Py_None ? NULL : params, "wave", &p, &h))
            goto done;
        ds_param_id field = DS_PARAM_NONE;
        ds_status st = ds_wave_system_from_params(&p, &sys, &field, msg, sizeof msg);
        if (st != DS_OK) {
            if (field != DS_PARAM_NONE)
                raise_param_id(st, field, msg);
            else
                raise_status(st, "wave", msg);
            goto done;
        }
        if (state_obj != Py_None) {
            if (!(state_arr = as_array("state", state_obj, 2)) ||
                check_square("state", state_arr, p.n, 4))
                goto done;
            state = malloc(4 * p.n * sizeof *state);
            if (!state) {
                PyErr_NoMemory();
                goto done;
            }
            memcpy(state, PyArray_DATA(state_arr), 4 * p.n * sizeof *state);
        }
    }
    if (wave_start_of(start_name, from_swarm || state_arr, &j.start))
        goto done;
    j.p = &p;
    j.sys = &sys;
    j.state = state;
    j.opt = opt;
    j.roots = (size_t)roots;
    j.points = (size_t)points;
    j.every = (size_t)every;
    j.from = cont >= 0 ? ds_wave_cont_value(&p, (ds_wave_cont_param)cont) : 0.0;
    if (roots) {
        j.spec = malloc(sizeof *j.spec);
        j.cspec = cont >= 0 ? malloc(sizeof *j.cspec) : NULL;
        j.vectors = want_vectors
                        ? malloc((DS_WAVE_SPECTRUM_MAX_ROOTS + 3) * 2 * sys.n * sizeof *j.vectors)
                        : NULL;
        if (!j.spec || (cont >= 0 && !j.cspec) || (want_vectors && !j.vectors)) {
            PyErr_NoMemory();
            goto done;
        }
    }
    j.opt.cancel = job_cancelled;
    j.opt.cancel_ctx = &j;
    if (run_job(&j.base) < 0)
        goto done;
    out = wave_result(&j, ds_wave_start_name(j.start),
                      cont >= 0 ? ds_wave_cont_param_name((ds_wave_cont_param)cont) : "");
done:
    ds_wave_release(&j.w);
    ds_wave_cont_result_release(&j.cr);
    free(j.spec);
    free(j.cspec);
    free(j.vectors);
    free(state);
    Py_XDECREF(state_arr);
    ds_wave_system_release(&sys);
    release_held(&h);
    return out;
}

/* ---------------------------------------------------------------- the module */

static PyObject *core_param_table(PyObject *self, PyObject *unused) {
    (void)self;
    (void)unused;
    static const char *types[] = {"float", "uint64", "size", "int", "enum"};
    PyObject *list = PyList_New(0);
    for (size_t k = 0; list && k < nrows; k++) {
        PyObject *names = PyList_New(0);
        for (int v = 0; names && rows[k].type == DS_PTYPE_ENUM && v < 64; v++) {
            const char *nm = ds_param_enum_name(k, v);
            if (!nm || !strcmp(nm, "unknown"))
                break;
            PyObject *s = PyUnicode_FromString(nm);
            if (!s || PyList_Append(names, s))
                Py_CLEAR(names);
            Py_XDECREF(s);
        }
        ds_params def = ds_params_default();
        PyObject *dv = row_value(k, (const unsigned char *)&def, 0);
        PyObject *row = names && dv ? Py_BuildValue("(ssOIOi)", rows[k].name, types[rows[k].type],
                                                    dv, rows[k].kinds, names, is_delay_row(k))
                                    : NULL;
        Py_XDECREF(names);
        Py_XDECREF(dv);
        if (!row || PyList_Append(list, row))
            Py_CLEAR(list);
        Py_XDECREF(row);
    }
    return list;
}

/* The C cost of one step, for the overhead measurement of docs/python.md: the mean seconds of
 * ds_swarm_step over k steps of the swarm (no Python in the loop). */
static PyObject *core_time_c_steps(PyObject *self, PyObject *args) {
    (void)self;
    SwarmObject *o;
    unsigned long long k;
    if (!PyArg_ParseTuple(args, "O!K:_time_c_steps", &SwarmType, &o, &k))
        return NULL;
    int taken = swarm_enter(o, 1);
    if (taken < 0)
        return NULL;
    double t0 = now_s();
    for (unsigned long long i = 0; i < k; i++)
        ds_swarm_step(o->s);
    double t1 = now_s();
    swarm_leave(o, taken);
    return PyFloat_FromDouble(k ? (t1 - t0) / (double)k : 0.0);
}

static PyMethodDef core_methods[] = {
    {"_param_table", core_param_table, METH_NOARGS,
     "Rows (name, type, default, kinds, enum names, is a delay-law field)."},
    {"_sweep", (PyCFunction)(void (*)(void))core_sweep, METH_VARARGS | METH_KEYWORDS,
     "A sweep in memory: the run records as a structured array."},
    {"_law_check", core_law_check, METH_O, "The law's resolved fields and (mean, variance)."},
    {"_law_eval", core_law_eval, METH_VARARGS, "pdf, cdf or quantile over an array."},
    {"_law_laplace", core_law_laplace, METH_VARARGS, "E[exp(-lambda tau)] over an array."},
    {"_stability", (PyCFunction)(void (*)(void))core_stability, METH_VARARGS | METH_KEYWORDS,
     "Rightmost roots of the characteristic equation."},
    {"_bifurcation", (PyCFunction)(void (*)(void))core_bifurcation, METH_VARARGS | METH_KEYWORDS,
     "The bifurcation curves of one sigma."},
    {"_meanfield", (PyCFunction)(void (*)(void))core_meanfield, METH_VARARGS | METH_KEYWORDS,
     "The mean-field DDE integrated to t_end."},
    {"_wave", (PyCFunction)(void (*)(void))core_wave, METH_VARARGS | METH_KEYWORDS,
     "A rotating wave, its spectrum and its continuation (dict)."},
    {"_time_c_steps", core_time_c_steps, METH_VARARGS,
     "Mean seconds of one ds_swarm_step over k steps."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef core_module = {PyModuleDef_HEAD_INIT,
                                         "_core",
                                         "The C extension of delayswarm (use the package).",
                                         -1,
                                         core_methods,
                                         NULL,
                                         NULL,
                                         NULL,
                                         NULL};

PyMODINIT_FUNC PyInit__core(void) {
    import_array();
    load_rows();
    if (PyType_Ready(&SwarmType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&core_module);
    if (!m)
        return NULL;
    ParameterError = PyErr_NewExceptionWithDoc(
        "delayswarm.ParameterError",
        "A parameter the library refused; .field is the keyword it is about.", PyExc_ValueError,
        NULL);
    if (!ParameterError || PyModule_AddObjectRef(m, "ParameterError", ParameterError) < 0 ||
        PyModule_AddObjectRef(m, "_Swarm", (PyObject *)&SwarmType) < 0 ||
        PyModule_AddStringConstant(m, "version", ds_version_string()) < 0 ||
        PyModule_AddIntConstant(m, "MAX_THREADS", DS_MAX_THREADS) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
