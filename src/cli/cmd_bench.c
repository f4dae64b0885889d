/* caustics bench: timings printed as numbers (never asserted in tests). */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"

int cli_bench(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "trace") == 0)
        return cli_bench_trace(argc - 1, argv + 1);
    if (argc >= 2 && strcmp(argv[1], "render") == 0)
        return cli_bench_render(argc - 1, argv + 1);
    FILE *out = argc >= 2 && cli_is_help(argv[1]) ? stdout : stderr;
    fprintf(out, "usage: caustics bench trace|render [SCENE] [OPTIONS]\n"
                 "  trace    median CPU beam-tracing time and beams per second\n"
                 "  render   median GPU frame time per integration mode\n"
                 "  caustics bench trace --help, caustics bench render --help: their options\n");
    return out == stdout ? 0 : 2;
}
