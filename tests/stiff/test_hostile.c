/* Hostile bytes: truncations and byte mutations of every model (models/, the fuzz seeds).
 * Each input is loaded from memory and, when it loads, traced with a bound (depth 4, at most
 * 2000 beams): the result is CX_OK or CX_INPUT with a one-line message, a trace that runs is
 * finite and balanced, and no input takes more than 5 s. Run under ASan and UBSan in CI.
 *
 * usage: test_hostile DIR...   (every .gltf / .glb directly inside each DIR) */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stiff.h"

typedef struct tally {
    long inputs, loaded, traced, refused;
    double worst_s;
} tally;

static bool one_line(const cx_diag *d)
{
    return d->message[0] != '\0' && strchr(d->message, '\n') == NULL;
}

static void bounded_trace(const scene *s, tally *t)
{
    optics_samples sm;
    cx_diag d = {0};
    CHECK(optics_samples_init(&sm, &(optics_samples_desc){.count = 3}, &d) == CX_OK);
    trace_desc desc = {.scene = s, .samples = &sm, .depth = 4, .max_beams = 2000};
    trace_result r = {0};
    cx_status st = trace_run(&desc, &r, &d);
    if (st == CX_OK) {
        bool ok =
            r.stats.energy_error <= 1e-9 && isfinite(r.stats.plane_flux) && r.beam_count <= 2000;
        for (int i = 0; i < r.vertex_count; i++)
            ok = ok && vec3_is_finite(r.vertices[i]);
        CHECK(ok);
        t->traced++;
    } else {
        CHECK(st == CX_INPUT && one_line(&d));
    }
    trace_result_free(&r);
    optics_samples_deinit(&sm);
}

static void one_input(const unsigned char *bytes, size_t size, const char *name, tally *t)
{
    double t0 = stiff_now();
    scene s;
    cx_diag d = {0};
    cx_status st = scene_load_memory(bytes, size, name, &(scene_load_desc){0}, &s, &d);
    t->inputs++;
    if (st == CX_OK) {
        t->loaded++;
        bounded_trace(&s, t);
        scene_free(&s);
    } else {
        t->refused++;
        if (!(st == CX_INPUT && one_line(&d)))
            fprintf(stderr, "%s (%zu bytes): status %d, '%s'\n", name, size, st, d.message);
        CHECK(st == CX_INPUT && one_line(&d));
    }
    double dt = stiff_now() - t0;
    t->worst_s = fmax(t->worst_s, dt);
    CHECK(dt < 5.0);
}

static unsigned char *read_all(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = n > 0 ? malloc((size_t)n) : NULL;
    if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    *size = b ? (size_t)n : 0;
    return b;
}

/* Truncations: 150 prefixes spread over the file, and every one of the last 48 bytes (the
 * closing brackets of JSON, the end of a GLB's binary chunk). Mutations: 150 inputs with 1 to
 * 8 bytes replaced by random ones, or by the characters that matter to JSON and numbers. */
static void hostile_file(const char *path, tally *t)
{
    size_t size;
    unsigned char *orig = read_all(path, &size);
    CHECK(orig != NULL);
    if (!orig)
        return;
    unsigned char *buf = malloc(size);
    for (size_t k = 0; k < 150; k++)
        one_input(orig, size * k / 150, path, t);
    for (size_t k = size > 48 ? size - 48 : 0; k < size; k++)
        one_input(orig, k, path, t);
    static const char special[] = "{}[]\",:0-9eE.+-\\\x00\xff";
    unsigned seed = 2024u;
    for (int k = 0; k < 150; k++) {
        memcpy(buf, orig, size);
        seed = seed * 1664525u + 1013904223u;
        int count = 1 + (int)((seed >> 16) % 8);
        for (int j = 0; j < count; j++) {
            seed = seed * 1664525u + 1013904223u;
            size_t at = (size_t)(seed >> 4) % size;
            seed = seed * 1664525u + 1013904223u;
            buf[at] = (seed >> 20) & 1 ? (unsigned char)(seed >> 8)
                                       : (unsigned char)special[(seed >> 8) % (sizeof special - 1)];
        }
        one_input(buf, size, path, t);
    }
    one_input(orig, size, path, t);
    free(buf);
    free(orig);
}

static bool is_model(const char *name)
{
    size_t n = strlen(name);
    return (n > 5 && strcmp(name + n - 5, ".gltf") == 0) ||
           (n > 4 && strcmp(name + n - 4, ".glb") == 0);
}

int main(int argc, char **argv)
{
    diag_set_quiet(1);
    tally t = {0};
    int files = 0;
    for (int a = 1; a < argc; a++) {
        DIR *dp = opendir(argv[a]);
        CHECK(dp != NULL);
        for (struct dirent *e; dp && (e = readdir(dp)) != NULL;) {
            if (!is_model(e->d_name))
                continue;
            char path[2048];
            snprintf(path, sizeof path, "%s/%s", argv[a], e->d_name);
            hostile_file(path, &t);
            files++;
        }
        if (dp)
            closedir(dp);
    }
    CHECK(files > 0 && t.traced > 0 && t.refused > 0);
    printf("%d files: %ld inputs, %ld loaded (%ld traced), %ld refused, slowest %.3f s\n", files,
           t.inputs, t.loaded, t.traced, t.refused, t.worst_s);
    return check_finish();
}
