/*
 * sweep_journal.c - the journal of a sweep (OUTPUT.journal), text, one line each:
 *
 *   # delayswarm sweep journal 3
 *   # signature 0123456789abcdef
 *   # shard k/K
 *   # total_runs T
 *   # param NAME V1,V2,...        one per fixed parameter (ds_sweep_param order, %.17g)
 *   # axis NAME V1,V2,...         one per extra axis, in order
 *   # param NAME V                one per model row (the signature's order; integers, the
 *                                 codes of enumerations), then "samples" of an empirical law
 *   # end HHHHHHHHHHHHHHHH        FNV-1a 64 of every header byte before this line
 *   RUN-RECORD,HHHHHHHHHHHHHHHH   one per finished run (records.h journal form + its FNV-1a)
 *
 * The header is written to OUTPUT.journal.tmp, fsync'ed and renamed, so a journal is either
 * complete with its header or absent; each run line is appended with fflush (fsync at most every
 * DS__JOURNAL_SYNC_S seconds and at ds_sweep_free: group commit). Loading
 * drops a torn last line (no line end: the write in flight when the process died) and truncates
 * the file there; a complete line whose checksum fails is damage, and refused.
 *
 * Bounds (issue 30): a journal must be a regular file (a FIFO or a device under its name is
 * refused before reading: /dev/zero would be endless), so that no line is longer than the file;
 * a run line longer than JOURNAL_RUN_LINE bytes is damage (a record's line is under 1 KiB).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "sweep_internal.h"
#include "atomic.h"
#include "textin.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#define MAGIC "# delayswarm sweep journal "
#define JOURNAL_RUN_LINE 65536

/* 1 if f is a regular file (its lines are then bounded by its size). */
static int regular(FILE *f) {
    struct stat sb;
    return fstat(fileno(f), &sb) == 0 && S_ISREG(sb.st_mode);
}

/* 1 if path exists and is not a regular file: looked at before it is opened, since opening a
 * FIFO to read waits for a writer. */
static int other_than_regular(const char *path) {
    struct stat sb;
    return stat(path, &sb) == 0 && !S_ISREG(sb.st_mode);
}

typedef struct {
    int version;  /* from the first line; 0 if none */
    int complete; /* the "# end" line was found and its checksum holds */
    char signature[64];
    uint64_t shard_k, shard_K, total;
    ds__sread r;  /* the parameters */
    long end;     /* file offset after the header */
    long line;    /* lines read */
    int too_long; /* a header line beyond the bound: ds_text_input_max(the sweep's max_memory) */
} header;

/* Parses "V1,V2,..." into a malloc'ed array of p->kind. */
static int parse_list(const char *s, ds__pvalue *p) {
    size_t cap = 1;
    for (const char *c = s; *c; c++)
        cap += *c == ',';
    size_t elem = p->kind == DS__PV_U64 ? sizeof(uint64_t) : sizeof(double);
    char *vals = malloc(cap * elem);
    size_t n = 0;
    if (!vals)
        return -1;
    if (*s == '\n' || *s == '\0') { /* an empty list (an empty mu or sigma axis) */
        free(p->values);
        p->values = vals;
        p->count = 0;
        return 0;
    }
    for (;;) {
        char *end = NULL;
        errno = 0;
        if (p->kind == DS__PV_U64) {
            uint64_t u = strtoull(s, &end, 10);
            memcpy(vals + n * elem, &u, elem);
        } else {
            double d = strtod(s, &end);
            memcpy(vals + n * elem, &d, elem);
        }
        if (end == s || errno != 0 || n >= cap)
            break;
        n++;
        if (*end == ',') {
            s = end + 1;
            continue;
        }
        if (*end == '\n' || *end == '\0') {
            free(p->values);
            p->values = vals;
            p->count = n;
            return 0;
        }
        break;
    }
    free(vals);
    return -1;
}

/* Interprets one header line (without its "# "); -1 if malformed. */
static int header_line(header *h, const char *s) {
    char name[64];
    int used = 0;
    unsigned long long k, K;
    if (sscanf(s, "signature %63s", h->signature) == 1)
        return 0;
    if (sscanf(s, "shard %llu/%llu", &k, &K) == 2) {
        h->shard_k = k;
        h->shard_K = K;
        return 0;
    }
    if (sscanf(s, "total_runs %" SCNu64, &h->total) == 1)
        return 0;
    int axis = strncmp(s, "axis ", 5) == 0;
    if (sscanf(s, axis ? "axis %63s%n" : "param %63s%n", name, &used) == 1 && used > 0 &&
        (s[used] == ' ' || s[used] == '\n')) {
        ds__pvalue *slot = ds__sread_slot(&h->r, name, axis);
        return slot ? parse_list(s + used + (s[used] == ' '), slot) : -1;
    }
    return -1;
}

/* Reads the header from the start of f: h->complete if it ends with a valid "# end" line; a line
 * of line_max bytes or more stops it with h->too_long (a regular file's size bounds its lines,
 * but not within the run's memory). */
static void read_header(FILE *f, header *h, size_t line_max) {
    ds__textin in;
    size_t got;
    uint64_t sum = DS__FNV_START;
    int e;
    memset(h, 0, sizeof *h);
    if (ds__sread_init(&h->r) != DS_OK)
        return;
    ds__textin_attach(&in, f, SIZE_MAX, line_max);
    while ((e = ds__textin_next(&in, &got)) == DS__TEXT_OK) {
        char *line = in.line;
        if (line[got - 1] != '\n' || line[0] != '#')
            break;
        h->line++;
        if (h->line == 1) {
            if (strncmp(line, MAGIC, strlen(MAGIC)) != 0)
                break;
            h->version = atoi(line + strlen(MAGIC));
        } else {
            unsigned long long want;
            if (sscanf(line, "# end %llx", &want) == 1) {
                h->complete = want == sum;
                h->end = ftell(f);
                break;
            }
            if (h->version == DS_SWEEP_FORMAT_VERSION && header_line(h, line + 2) != 0)
                break;
        }
        sum = ds__fnv(line, got, sum);
    }
    h->too_long = e == DS__TEXT_LONG;
    free(in.line);
}

/* The refusal of a journal with a line beyond line_max. */
static ds_status too_long(const char *path, size_t line_max, char *msg, size_t len) {
    snprintf(msg, len,
             "the journal '%s' has a line of more than %zu bytes, a quarter of the memory limit",
             path, line_max);
    return DS_ERR_TOO_BIG;
}

static int is_prefix_of_magic(const char *s, size_t n) {
    size_t m = strlen(MAGIC);
    return !strncmp(s, MAGIC, n < m ? n : m);
}

ds_status ds__journal_probe(const char *path, size_t max_memory, ds__journal_kind *kind, char *msg,
                            size_t len) {
    const size_t line_max = ds_text_input_max(max_memory);
    *kind = DS__JOURNAL_ABSENT;
    FILE *f = other_than_regular(path) ? NULL : fopen(path, "r");
    if (!f && other_than_regular(path)) {
        snprintf(msg, len, "the journal '%s' is not a regular file", path);
        return DS_ERR_FORMAT;
    }
    if (!f) {
        if (errno == ENOENT)
            return DS_OK;
        snprintf(msg, len, "cannot read the journal '%s': %s", path, strerror(errno));
        return errno == ENOMEM ? DS_ERR_NOMEM : DS_ERR_IO;
    }
    if (!regular(f)) {
        fclose(f);
        snprintf(msg, len, "the journal '%s' is not a regular file", path);
        return DS_ERR_FORMAT;
    }
    header h;
    read_header(f, &h, line_max);
    ds__sread_free(&h.r);
    ds_status st = DS_OK;
    if (h.too_long) {
        st = too_long(path, line_max, msg, len);
    } else if (h.complete && h.version == DS_SWEEP_FORMAT_VERSION) {
        *kind = DS__JOURNAL_VALID;
    } else {
        /* No complete header: absent if it holds no run (only header lines, the last perhaps
         * torn), so that a sweep killed while creating it (or an older version's empty journal)
         * blocks nothing. */
        rewind(f);
        ds__textin in;
        size_t got;
        int runs = 0, first = 1, ours = 1, e;
        ds__textin_attach(&in, f, SIZE_MAX, line_max);
        while ((e = ds__textin_next(&in, &got)) == DS__TEXT_OK) {
            if (first)
                ours = is_prefix_of_magic(in.line, got);
            else if (in.line[0] != '#')
                runs = 1;
            first = 0;
        }
        free(in.line);
        if (e == DS__TEXT_LONG) {
            st = too_long(path, line_max, msg, len);
        } else if (!ours) {
            snprintf(msg, len, "'%s' is not a delayswarm sweep journal", path);
            st = DS_ERR_FORMAT;
        } else if (runs) {
            snprintf(msg, len,
                     "'%s' is a journal of another version (format %d, this is %d) or its "
                     "header is damaged; finish it with that version or delete it",
                     path, h.version, DS_SWEEP_FORMAT_VERSION);
            st = DS_ERR_FORMAT;
        }
    }
    fclose(f);
    return st;
}

/* The directory entry of a rename is durable once the directory is fsync'ed. */
static void sync_dir(const char *path) {
    const char *slash = strrchr(path, '/');
    char dir[4096];
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path) ? (int)(slash - path) : 1, path);
    int fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

/* One "# param NAME V1,V2,..." (or "# axis ...") line. */
static void header_list(FILE *m, const ds__sparam *e) {
    fprintf(m, "# %s %s ", e->role == DS__PR_AXIS ? "axis" : "param", e->pv.name);
    for (size_t i = 0; i < e->pv.count; i++) {
        if (e->pv.kind == DS__PV_U64)
            fprintf(m, "%s%" PRIu64, i ? "," : "", ((const uint64_t *)e->pv.values)[i]);
        else
            fprintf(m, "%s%.17g", i ? "," : "", ((const double *)e->pv.values)[i]);
    }
    fputc('\n', m);
}

static int write_header(FILE *f, const ds_sweep *sw) {
    ds__sparam *e = NULL;
    size_t n = 0;
    char *buf = NULL;
    size_t blen = 0;
    if (ds__sweep_serialise(&sw->spec, &e, &n) != DS_OK)
        return -1;
    FILE *m = open_memstream(&buf, &blen);
    if (!m) {
        free(e);
        return -1;
    }
    fprintf(m,
            MAGIC "%d\n# signature %s\n# shard %" PRIu64 "/%" PRIu64 "\n# total_runs %" PRIu64 "\n",
            DS_SWEEP_FORMAT_VERSION, sw->signature, sw->shard_k, sw->shard_K, sw->total);
    for (size_t k = 0; k < n; k++)
        header_list(m, &e[k]);
    free(e);
    if (fclose(m) != 0) {
        free(buf);
        return -1;
    }
    int rc = fwrite(buf, 1, blen, f) == blen &&
                     fprintf(f, "# end %016" PRIx64 "\n", ds__fnv(buf, blen, DS__FNV_START)) > 0
                 ? 0
                 : -1;
    free(buf);
    return rc;
}

ds_status ds__journal_create(ds_sweep *sw, char *msg, size_t len) {
    const char *path = sw->journal_path;
    char *tmp = ds__tmp_name(path);
    if (!tmp)
        return DS_ERR_NOMEM;
    FILE *f = fopen(tmp, "w");
    int ok = f && write_header(f, sw) == 0 && fflush(f) == 0 && fsync(fileno(f)) == 0;
    int err = errno;
    if (f && fclose(f) != 0 && ok) {
        ok = 0;
        err = errno;
    }
    errno = 0;
    if (ds__commit(tmp, path, ok ? DS_OK : DS_ERR_IO) != DS_OK) {
        if (ok) /* the rename failed */
            err = errno;
        snprintf(msg, len, "cannot write the journal '%s': %s", path, strerror(err));
        free(tmp);
        return DS_ERR_IO;
    }
    free(tmp);
    sync_dir(path);
    if (!(sw->journal = fopen(path, "a"))) {
        snprintf(msg, len, "cannot append to the journal '%s': %s", path, strerror(errno));
        return DS_ERR_IO;
    }
    return DS_OK;
}

ds_status ds__journal_append(ds_sweep *sw, const ds_run_record *rec) {
    char line[2048];
    int w = ds__record_journal_format(&ds__run_record_type, rec, line, sizeof line);
    if (w < 0)
        return DS_ERR_INVALID;
    uint64_t h = ds__fnv(line, (size_t)w, DS__FNV_START);
    if (fprintf(sw->journal, "%s,%016" PRIx64 "\n", line, h) < 0 || fflush(sw->journal) != 0)
        return DS_ERR_IO;
    /* Flushed, the line is the kernel's: a Ctrl-C or kill -9 of the process loses none of the
     * finished runs. Against a power cut the journal is fsync'ed at most every
     * DS__JOURNAL_SYNC_S seconds (group commit) and when the sweep is freed: an fsync costs
     * about 3 ms here, and one per run held every thread of a 10,000-run sweep for 31 s in
     * all; a power cut now loses at most the runs of the last half second and those in flight. */
    double now = ds__sweep_clock();
    if (now - sw->synced < DS__JOURNAL_SYNC_S)
        return DS_OK;
    sw->synced = now;
    return fsync(fileno(sw->journal)) == 0 ? DS_OK : DS_ERR_IO;
}

/* The header against this sweep: same parameters, same shard. */
static ds_status check_header(const ds_sweep *sw, header *h, char *msg, size_t len) {
    ds_sweep_spec theirs;
    char why[256];
    const char *path = sw->journal_path;
    if (ds__sread_spec(&h->r, &theirs, why, sizeof why) != DS_OK) {
        snprintf(msg, len, "the journal '%s': %s", path, why);
        return DS_ERR_FORMAT;
    }
    ds_sweep_difference d;
    if (ds_sweep_spec_diff(&sw->spec, &theirs, &d)) {
        ds__sweep_diff_message(&d, "this sweep", why, sizeof why);
        snprintf(msg, len, "the journal '%s' %s", path, why);
        return DS_ERR_INVALID;
    }
    if (h->shard_K != sw->shard_K || h->shard_k != sw->shard_k) {
        snprintf(msg, len,
                 "the journal '%s' is that of shard %" PRIu64 "/%" PRIu64 ", this is shard %" PRIu64
                 "/%" PRIu64,
                 path, h->shard_k, h->shard_K, sw->shard_k, sw->shard_K);
        return DS_ERR_INVALID;
    }
    return DS_OK;
}

/* The run lines after the header; *good_end is the offset after the last good line. */
static ds_status read_runs(ds_sweep *sw, FILE *f, long line_no, long *good_end, char *msg,
                           size_t len) {
    ds__textin in;
    size_t got;
    ds_status st = DS_OK;
    int e;
    ds__textin_attach(&in, f, SIZE_MAX, JOURNAL_RUN_LINE);
    while ((e = ds__textin_next(&in, &got)) == DS__TEXT_OK) {
        char *line = in.line;
        line_no++;
        if (line[got - 1] != '\n')
            break; /* torn last line: the append in flight when the sweep died */
        ds_run_record r;
        int used = ds__record_journal_parse(&ds__run_record_type, line, &r);
        unsigned long long h = 0;
        char end = 0;
        if (used < 0 || sscanf(line + used, ",%16llx%c", &h, &end) != 2 || end != '\n' ||
            ds__fnv(line, (size_t)used, DS__FNV_START) != h) {
            snprintf(msg, len, "the journal '%s' is damaged: line %ld fails its checksum",
                     sw->journal_path, line_no);
            st = DS_ERR_FORMAT;
            break;
        }
        if ((uint64_t)r.run % sw->shard_K != sw->shard_k || !ds__sweep_matches_plan(sw, &r) ||
            r.stop_reason == DS_STOP_INTERRUPTED) {
            snprintf(msg, len, "the journal '%s', line %ld: run %lld is not a run of this sweep",
                     sw->journal_path, line_no, (long long)r.run);
            st = DS_ERR_FORMAT;
            break;
        }
        if (!sw->done[r.run])
            ds__sweep_store(sw, &r);
        *good_end = ftell(f);
    }
    if (st == DS_OK && e == DS__TEXT_NOMEM)
        st = DS_ERR_NOMEM;
    else if (st == DS_OK && e == DS__TEXT_LONG) {
        snprintf(msg, len, "the journal '%s' is damaged: line %ld is longer than %d bytes",
                 sw->journal_path, line_no + 1, JOURNAL_RUN_LINE);
        st = DS_ERR_FORMAT;
    }
    free(in.line);
    return st;
}

ds_status ds__journal_resume(ds_sweep *sw, char *msg, size_t len) {
    const char *path = sw->journal_path;
    if (other_than_regular(path)) {
        snprintf(msg, len, "the journal '%s' is not a regular file", path);
        return DS_ERR_FORMAT;
    }
    FILE *f = fopen(path, "r+");
    if (!f) {
        snprintf(msg, len, "cannot open the journal '%s': %s", path, strerror(errno));
        return errno == ENOMEM ? DS_ERR_NOMEM : DS_ERR_IO;
    }
    if (!regular(f)) {
        fclose(f);
        snprintf(msg, len, "the journal '%s' is not a regular file", path);
        return DS_ERR_FORMAT;
    }
    header h;
    const size_t line_max = ds_text_input_max(sw->spec.max_memory);
    read_header(f, &h, line_max);
    ds_status st = DS_ERR_FORMAT;
    if (h.too_long) {
        st = too_long(path, line_max, msg, len);
    } else if (!h.complete || h.version != DS_SWEEP_FORMAT_VERSION) {
        snprintf(msg, len, "'%s' is not a delayswarm sweep journal", path);
    } else if ((st = check_header(sw, &h, msg, len)) != DS_OK) {
        /* the first differing parameter, or the shard, is named */
    } else if (strcmp(h.signature, sw->signature) != 0) {
        snprintf(msg, len, "the journal '%s' has signature %s, this sweep %s", path, h.signature,
                 sw->signature);
        st = DS_ERR_INVALID;
    } else {
        long good_end = h.end;
        if (fseek(f, h.end, SEEK_SET) != 0)
            st = DS_ERR_IO;
        else
            st = read_runs(sw, f, h.line, &good_end, msg, len);
        if (st == DS_OK && (fflush(f) != 0 || ftruncate(fileno(f), good_end) != 0)) {
            snprintf(msg, len, "cannot repair the journal '%s': %s", path, strerror(errno));
            st = DS_ERR_IO;
        }
    }
    ds__sread_free(&h.r);
    fclose(f);
    if (st == DS_OK && !(sw->journal = fopen(path, "a"))) {
        snprintf(msg, len, "cannot append to the journal '%s': %s", path, strerror(errno));
        st = DS_ERR_IO;
    }
    return st;
}
