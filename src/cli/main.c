/* caustics: spectral caustics of faceted gems. main only dispatches to the sub-commands. */
#include <stdio.h>
#include <string.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "caustics_config.h"
#include "cli/cli.h"

typedef struct cli_command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} cli_command;

static const cli_command commands[] = {
    {"info", cli_info, "print a scene's casters, materials, light and plane"},
    {"trace", cli_trace, "run the CPU beam tracer and print its energy balance"},
    {"render", cli_render, "render the caustic on the plane to a PNG (headless Vulkan)"},
    {"view", cli_view, "open the interactive viewer"},
    {"bench", cli_bench, "print timings of the tracer and the renderer"},
    {"mc", cli_mc, "spectral Monte Carlo reference image of the caustic (CPU)"},
    {"report", cli_report, "error against run time of every mode: table, plot, contact sheet"},
};

static void print_usage(FILE *out)
{
    fprintf(out, "usage: caustics COMMAND [SCENE] [OPTIONS]\n\n"
                 "Physically based spectral caustics of faceted gems on a plane.\n"
                 "SCENE is a glTF 2.0 file (.gltf or .glb); the default is %s.\n\ncommands:\n",
            CLI_DEFAULT_SCENE);
    for (size_t k = 0; k < sizeof commands / sizeof commands[0]; k++)
        fprintf(out, "  %-8s %s\n", commands[k].name, commands[k].summary);
    fprintf(out, "\n  caustics COMMAND --help   options of a command\n"
                 "  caustics --version        print the version\n\n"
                 "Exit codes: 0 success, 1 runtime failure (no device, out of memory),\n"
                 "2 bad input or arguments (one line on stderr names the problem).\n");
}

/* The Vulkan driver (lavapipe above all, which bins and shades on the CPU) allocates and frees
 * tens of MB each frame. glibc returns the freed top of its heap to the system once it exceeds
 * 128 kB, and the next frame faults every page of it back in: keeping up to 256 MB of it cuts
 * page faults fourfold and the CPU time of `caustics bench render` by about a fifth. */
static void keep_freed_memory(void)
{
#ifdef __GLIBC__
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

int main(int argc, char **argv)
{
    keep_freed_memory();
    if (argc < 2) {
        fprintf(stderr, "caustics: no command given (try caustics --help)\n");
        return 2;
    }
    if (cli_is_help(argv[1])) {
        print_usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("caustics %s\n", CAUSTICS_VERSION);
        return 0;
    }
    for (size_t k = 0; k < sizeof commands / sizeof commands[0]; k++)
        if (strcmp(argv[1], commands[k].name) == 0)
            return commands[k].run(argc - 1, argv + 1);
    fprintf(stderr, "caustics: unknown command '%s' (try caustics --help)\n", argv[1]);
    return 2;
}
