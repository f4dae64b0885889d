/* Placeholder until the render command lands; it fails loudly rather than pretending. */
#include <stdio.h>

#include "cli/cli.h"

int cli_render(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "caustics: 'render' is not available in this build yet\n");
    return 1;
}
