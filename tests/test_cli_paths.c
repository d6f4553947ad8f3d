/*
 * test_cli_paths.c - collisions between the files of one command line (cli/paths.c): the same
 * name, a name through a symbolic link, a hard link, a relative and an absolute spelling, and
 * a file that does not exist yet; two inputs may coincide, an output may never.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#include "paths.h"
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void touch(const char *path) {
    FILE *f = fopen(path, "w");
    if (f)
        fclose(f);
}

int main(void) {
    const char *d = tu_tmpdir();
    char a[512], b[512], link_a[512], hard_a[512], sub[512], rel[1024], missing[512];
    snprintf(a, sizeof a, "%s/a.h5", d);
    snprintf(b, sizeof b, "%s/b.h5", d);
    snprintf(link_a, sizeof link_a, "%s/link.h5", d);
    snprintf(hard_a, sizeof hard_a, "%s/hard.h5", d);
    snprintf(sub, sizeof sub, "%s/sub", d);
    snprintf(rel, sizeof rel, "%s/sub/../a.h5", d);
    snprintf(missing, sizeof missing, "%s/sub/../new.csv", d);
    touch(a);
    touch(b);
    tu_check(symlink(a, link_a) == 0 && link(a, hard_a) == 0 && mkdir(sub, 0755) == 0, "setup",
             "%s", d);
    tu_check(cli_same_file(a, a), "same name", "%s", a);
    tu_check(!cli_same_file(a, b), "different files", "%s %s", a, b);
    tu_check(cli_same_file(a, link_a), "symbolic link", "%s", link_a);
    tu_check(cli_same_file(a, hard_a), "hard link", "%s", hard_a);
    tu_check(cli_same_file(a, rel), "'..' in the path", "%s", rel);
    char newc[512];
    snprintf(newc, sizeof newc, "%s/new.csv", d);
    tu_check(cli_same_file(missing, newc), "a file that does not exist yet", "%s", missing);
    tu_check(!cli_same_file(missing, a), "a new file and an existing one", "%s", missing);

    cli_path ok[] = {{"--output", a, 0},
                     {"--csv", newc, 0},
                     {"--initial", b, 1},
                     {"--delays", b, 1},
                     {"--final", NULL, 0}};
    tu_check(cli_check_paths(ok, 5) == 0, "distinct outputs, two equal inputs pass", "%s", d);
    cli_path two_out[] = {{"--output", a, 0}, {"--checkpoint", link_a, 0}};
    tu_check(cli_check_paths(two_out, 2) == 2, "two outputs in one file refused", "%s", d);
    cli_path over_in[] = {{"--continuation", rel, 1}, {"--csv", a, 0}};
    tu_check(cli_check_paths(over_in, 2) == 2, "an output over an input refused", "%s", d);
    return tu_finish();
}
