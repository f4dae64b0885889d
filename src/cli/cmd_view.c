/* Placeholder until the view command lands; it fails loudly rather than pretending. */
#include <stdio.h>

#include "cli/cli.h"

int cli_view(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "caustics: 'view' is not available in this build yet\n");
    return 1;
}
