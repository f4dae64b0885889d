/* Loading a model of models/ (or any glTF file in a directory) in a test. */
#ifndef CAUSTICS_TEST_MODELS_H
#define CAUSTICS_TEST_MODELS_H

#include <stdbool.h>
#include <stdio.h>

#include "check.h"
#include "scene/scene.h"

/* Loads dir/file into s, as a check: on failure the loader's message is printed, the check
 * fails and s is left unset. */
static inline bool check_load_model(const char *dir, const char *file, scene *s)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    cx_diag d = {0};
    bool ok = scene_load(path, &(scene_load_desc){0}, s, &d) == CX_OK;
    if (!ok)
        fprintf(stderr, "%s\n", d.message);
    CHECK(ok);
    return ok;
}

#endif
