/*
 * fuzz_results.c - libFuzzer harness of ds_results_read (HDF5 results files of sweeps, read by
 * `sweep --resume` and `merge`).
 *
 * The file goes to HDF5 as it is. HDF5 itself is not instrumented (Debian's build), so the
 * fuzzer is guided by the coverage of results.c and of HDF5's behaviour as seen from it; a
 * crash inside HDF5 is a finding about HDF5 on a malformed file, still one the reader must not
 * pass on to `merge`. The contract checked: a refusal is DS_ERR_IO or DS_ERR_FORMAT and leaves
 * no records; an accepted file gives NUL-terminated signature and description that fit their
 * buffers (deliberately short here, to exercise the truncation), and its records aggregate
 * (ds_point_summaries) into points whose run counts add up to the records. On every path, no
 * HDF5 object (file, dataset, attribute, type, space) is left open afterwards.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "fuzz_input.h"

#include "delayswarm.h"
#if __has_include("delayswarm_ensemble.h")
#include "delayswarm_ensemble.h"
#endif

#include <hdf5.h>

/* No HDF5 object left open; then HDF5's free lists are emptied, so that an input allocates no
 * more than it frees and libFuzzer does not run a leak scan after every input (10x slower). */
static void check_closed(void) {
    if (H5Fget_obj_count((hid_t)H5F_OBJ_ALL, H5F_OBJ_ALL) != 0)
        fuzz_fail("an HDF5 object is left open after ds_results_read");
    H5garbage_collect();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = fuzz_file(data, size);
    ds_run_record *runs = NULL;
    size_t nruns = 0;
    char sig[17], desc[33];
    memset(sig, 'x', sizeof sig);
    memset(desc, 'x', sizeof desc);
    uint64_t total = 0;
    ds_status st = ds_results_read(path, &runs, &nruns, sig, sizeof sig, desc, sizeof desc, &total);
    check_closed();
    if (st != DS_OK) {
        if (runs || nruns)
            fuzz_fail("a refused results file leaves records behind");
        if (st != DS_ERR_IO && st != DS_ERR_FORMAT && st != DS_ERR_NOMEM)
            fuzz_fail("a refused results file gives a status outside its contract");
        return 0;
    }
    if (!memchr(sig, '\0', sizeof sig) || !memchr(desc, '\0', sizeof desc))
        fuzz_fail("signature or description not terminated within its buffer");
    ds_point_summary *ps = NULL;
    size_t np = 0;
    if (ds_point_summaries(runs, nruns, &ps, &np) == DS_OK) {
        uint64_t sum = 0;
        for (size_t q = 0; q < np; q++)
            sum += ps[q].runs;
        if (sum != nruns || np > nruns)
            fuzz_fail("the points' run counts do not add up to the records");
    }
    free(ps);
    free(runs);
    return 0;
}
