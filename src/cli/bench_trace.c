/* Placeholder until this benchmark lands; it fails loudly rather than pretending. */
#include <stdio.h>

#include "cli/cli.h"

int cli_bench_trace(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "caustics: this benchmark is not available in this build yet\n");
    return 1;
}
