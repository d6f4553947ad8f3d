/*
 * limit.c - the memory limit of a run: max_memory where given, else the physical memory. A leaf
 * of the model layer, so that the checks that bound their own work by it (a regular graph's
 * pairing, graph.c) call nothing that estimates through them.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "internal.h"

#include <stdint.h>
#include <unistd.h>

size_t ds_memory_limit(size_t max_memory) {
    if (max_memory)
        return max_memory;
    long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 && (size_t)pages <= SIZE_MAX / (size_t)page
               ? (size_t)pages * (size_t)page
               : SIZE_MAX;
}
