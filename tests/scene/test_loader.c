/* The loader on real files: Khronos samples, the validator's invalid corpus, hand-made hostile
 * files, and every truncated prefix of valid GLB files. Each file must load or fail with
 * CX_INPUT and a one-line message, quickly; the sanitizers watch for everything else.
 *
 * usage: test_scene_loader TESTDATA_DIR MODELS_DIR */
#define _XOPEN_SOURCE 700
#include <ftw.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "scene/scene.h"

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

/* Loads a file; returns the status and checks the contract every input must keep. */
static cx_status load_checked(const char *path, scene *s)
{
    cx_diag d = {0};
    double t0 = now_s();
    cx_status st = scene_load(path, &(scene_load_desc){0}, s, &d);
    double dt = now_s() - t0;
    CHECK(st == CX_OK || st == CX_INPUT);
    CHECK(dt < 5.0);
    if (st != CX_OK) {
        CHECK(d.message[0] != '\0' && strchr(d.message, '\n') == NULL);
        CHECK(strstr(d.message, path) != NULL); /* the message names the file */
    }
    return st;
}

static int corpus_files, corpus_loaded;

static int visit(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)ftw;
    size_t n = strlen(path);
    if (flag != FTW_F || !((n > 5 && strcmp(path + n - 5, ".gltf") == 0) ||
                           (n > 4 && strcmp(path + n - 4, ".glb") == 0)))
        return 0;
    scene s;
    corpus_files++;
    if (load_checked(path, &s) == CX_OK) {
        corpus_loaded++;
        CHECK(s.caster_count > 0);
        scene_free(&s);
    }
    return 0;
}

static void test_corpus(const char *data)
{
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/gltf-invalid", data);
    CHECK(nftw(dir, visit, 16, FTW_PHYS) == 0);
    printf("invalid corpus: %d files, %d loaded with a caster\n", corpus_files, corpus_loaded);
    CHECK(corpus_files >= 90);
}

static void test_hostile(const char *data)
{
    static const char *rejected[] = {
        "nan_vertex", "open_mesh", "bad_index", "huge_count", "node_cycle", "required_extension",
        "ior_below_one", "non_affine_matrix", "zero_scale", "deep_hierarchy", "not_json", "empty", "flat_sheet",
    };
    char path[1024];
    scene s;
    for (size_t k = 0; k < sizeof rejected / sizeof rejected[0]; k++) {
        snprintf(path, sizeof path, "%s/hostile/%s.gltf", data, rejected[k]);
        CHECK(load_checked(path, &s) == CX_INPUT);
    }
    snprintf(path, sizeof path, "%s/hostile/valid_cube.gltf", data);
    CHECK(load_checked(path, &s) == CX_OK);
    CHECK(s.caster_count == 1 && s.casters[0].poly.face_count == 6 && s.casters[0].poly.convex);
    CHECK(s.lights[0].is_default && s.lights[0].type == SCENE_LIGHT_DIRECTIONAL);
    CHECK(s.plane_source == SCENE_PLANE_LOWEST_POINT && s.plane.d == 0.0);
    scene_free(&s);
    snprintf(path, sizeof path, "%s/hostile/point_light.gltf", data);
    CHECK(load_checked(path, &s) == CX_OK);
    CHECK(s.light_count == 1 && s.lights[0].type == SCENE_LIGHT_POINT);
    CHECK_NEAR(s.lights[0].position.y, 5.0, 0.0);
    scene_free(&s);
    CHECK(load_checked("/nonexistent/file.gltf", &s) == CX_INPUT);
}

static void test_samples(const char *data)
{
    static const struct {
        const char *file;
        int casters; /* 0: a clean "no caster" error */
    } samples[] = {
        {"AttenuationTest/glTF/AttenuationTest.gltf", 16},
        {"AttenuationTest/glTF-Binary/AttenuationTest.glb", 16},
        {"TransmissionRoughnessTest/glTF/TransmissionRoughnessTest.gltf", -1},
        {"Box/glTF/Box.gltf", 0},
        {"Box/glTF-Binary/Box.glb", 0},
        {"Box/glTF-Embedded/Box.gltf", 0},
        {"Cube/glTF/Cube.gltf", 0},
    };
    for (size_t k = 0; k < sizeof samples / sizeof samples[0]; k++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/gltf-samples/%s", data, samples[k].file);
        scene s;
        cx_status st = load_checked(path, &s);
        if (samples[k].casters == 0) {
            CHECK(st == CX_INPUT);
            continue;
        }
        CHECK(st == CX_OK);
        if (st != CX_OK)
            continue;
        CHECK(samples[k].casters < 0 || s.caster_count == samples[k].casters);
        for (int c = 0; c < s.caster_count; c++)
            CHECK(s.casters[c].poly.closed);
        scene_free(&s);
    }
}

/* Every proper prefix of a valid GLB is rejected (meshoptimizer-style truncation sweep). */
static void test_truncation(const char *path)
{
    FILE *f = fopen(path, "rb");
    CHECK(f != NULL);
    if (!f)
        return;
    static unsigned char bytes[1 << 22];
    size_t n = fread(bytes, 1, sizeof bytes, f);
    fclose(f);
    char tmp[] = "/tmp/caustics-truncated-XXXXXX";
    int fd = mkstemp(tmp);
    CHECK(fd >= 0);
    close(fd);
    int rejected = 0;
    for (size_t len = 0; len < n; len++) {
        FILE *o = fopen(tmp, "wb");
        fwrite(bytes, 1, len, o);
        fclose(o);
        scene s;
        cx_diag d = {0};
        cx_status st = scene_load(tmp, &(scene_load_desc){0}, &s, &d);
        rejected += st == CX_INPUT;
        if (st == CX_OK)
            scene_free(&s);
    }
    remove(tmp);
    printf("%s: %d of %zu prefixes rejected\n", path, rejected, n);
    CHECK(rejected == (int)n);
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: %s TESTDATA_DIR MODELS_DIR\n", argv[0]);
        return 2;
    }
    diag_set_quiet(1);
    test_corpus(argv[1]);
    test_hostile(argv[1]);
    test_samples(argv[1]);
    char path[1024];
    snprintf(path, sizeof path, "%s/gltf-samples/Box/glTF-Binary/Box.glb", argv[1]);
    test_truncation(path);
    snprintf(path, sizeof path, "%s/brilliant.glb", argv[2]);
    test_truncation(path);
    return check_finish();
}
