/*
 * docgen.h - the manual page and the bash completion script of the command line, generated from
 * the command registry and the option tables (options.h), so that neither can drift from
 * --help: `delayswarm --man` and `delayswarm --bash-completion` (main.c) print them; the build
 * writes them into build/delayswarm.1 and build/delayswarm.bash and installs them
 * (CMakeLists.txt).
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef DS_CLI_DOCGEN_H
#define DS_CLI_DOCGEN_H

#include <stdio.h>

/* The program's one-paragraph description (delayswarm --help, the man page's DESCRIPTION). */
extern const char cli_about[];

/* The manual page, roff (man macros), on standard output (where the commands print --help): NAME,
 * SYNOPSIS, DESCRIPTION with the commands, the global options, then one subsection per command with
 * its usage, description, every option (metavar, help, default: what its --help prints, defaults
 * included, because each command is run with --help while the roff renderer replaces the text) and
 * its epilog; EXIT STATUS. Returns an exit code (errors.h). */
int cli_write_man(void);

/* A bash completion script on f: `complete -F _delayswarm delayswarm`, completing the commands,
 * then per command its options; after an option that takes a value: the choices of a CLI_CHOICE,
 * the names of a CLI_SPEC, file names for files, nothing for numbers. Returns an exit code. */
int cli_write_bash_completion(FILE *f);

#endif /* DS_CLI_DOCGEN_H */
