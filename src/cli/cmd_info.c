#include <stdio.h>

#include "cli/cli.h"

int cli_info(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "caustics: 'info' is not available in this build yet\n");
    return 1;
}
