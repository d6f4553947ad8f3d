/*
 * status.c - names of status codes, stop reasons and states, the version string, and the
 * one-line reasons that go with a failed status (ds__say).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stdarg.h>
#include <stdio.h>

ds_status ds__say(char *msg, size_t len, ds_status st, const char *fmt, ...) {
    if (msg && len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(msg, len, fmt, ap);
        va_end(ap);
    }
    return st;
}

const char *ds_strerror(ds_status status) {
    switch (status) {
    case DS_OK:
        return "success";
    case DS_ERR_INVALID:
        return "invalid parameter";
    case DS_ERR_NOMEM:
        return "out of memory";
    case DS_ERR_TOO_BIG:
        return "the run would need more memory than allowed";
    case DS_ERR_IO:
        return "input/output error";
    case DS_ERR_FORMAT:
        return "malformed input file";
    case DS_ERR_STATE:
        return "operation not allowed in the current state";
    case DS_ERR_EXTERNAL:
        return "a library dependency reported an error";
    case DS_ERR_NOT_FOUND:
        return "not found";
    case DS_ERR_RANGE:
        return "the run left the range it was sized for";
    case DS_ERR_INTERRUPTED:
        return "interrupted";
    }
    return "unknown status";
}

const char *ds_stop_reason_name(ds_stop_reason reason) {
    switch (reason) {
    case DS_STOP_NONE:
        return "none";
    case DS_STOP_FINISHED:
        return "finished";
    case DS_STOP_DIVERGED:
        return "diverged";
    case DS_STOP_INTERRUPTED:
        return "interrupted";
    }
    return "unknown";
}

const char *ds_state_name(ds_state s) {
    switch (s) {
    case DS_STATE_UNCLASSIFIED:
        return "unclassified";
    case DS_STATE_RING:
        return "ring";
    case DS_STATE_ROTATING:
        return "rotating";
    case DS_STATE_TRANSLATING:
        return "translating";
    case DS_STATE_STATIONARY:
        return "stationary";
    }
    return "unknown";
}

const char *ds_version_string(void) {
    return DS_VERSION_STRING;
}
