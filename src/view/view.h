/* The interactive viewer: a GLFW window showing the receiving plane in perspective with its
 * caustic, the direct light and the shadow, and the gem as a glassy mesh with its facet edges.
 *
 *     view_desc desc = {.scene_path = "models/brilliant.gltf", .vsync = true};  // zero = default
 *     int code = view_run(&desc);   // the process exit code (DESIGN §10)
 *
 * Work per frame follows DESIGN §9: camera motion only redraws the view (the caustic is a
 * plane-space texture that stays on the GPU); a light, gem or setting change re-traces and
 * re-integrates once in that frame, however many events arrived, except that while the light
 * alone moves (interactively or in the benchmark) its new direction is traced on a worker
 * thread as the frame shows the direction before it (view_ahead.c); with nothing to do the
 * loop sleeps in glfwWaitEvents. A script (view_script_load) replays timed actions through the same
 * code paths as the mouse, the keyboard and drag-and-drop, so tests and benchmarks are
 * reproducible. */
#ifndef CAUSTICS_VIEW_H
#define CAUSTICS_VIEW_H

#include <stdbool.h>

#include "common/diag.h"
#include "optics/optics.h"
#include "scene/scene.h"

#define VIEW_DEFAULT_WIDTH 1280
#define VIEW_DEFAULT_HEIGHT 720
#define VIEW_DEFAULT_PLANE_SIZE 512
#define VIEW_MAX_WAVELENGTHS 64

/* Loads the scene at path with the caller's overrides; iors receives caster_count models
 * (malloc'd, the caller of the callback frees them). */
typedef cx_status (*view_load_fn)(const char *path, void *user, scene *out,
                                  optics_ior_model **iors, cx_diag *d);

typedef struct view_desc {
    const char *scene_path;  /* NULL: the caller's default, passed through load */
    view_load_fn load;       /* NULL: scene_load and the materials' own n(λ) */
    void *load_user;
    int width, height;       /* window size; 0 → VIEW_DEFAULT_WIDTH × VIEW_DEFAULT_HEIGHT */
    int plane_size;          /* caustic texture texels per side; 0 → VIEW_DEFAULT_PLANE_SIZE */
    bool vsync;
    int wavelengths;         /* 0 → 3 */
    int depth;               /* 0 → TRACE_DEFAULT_DEPTH */
    int integrate;           /* gpu_integrate */
    bool direct_off, gem_off, top;   /* start without direct light, without the gem, from above */
    bool overlay_off;        /* start without the readout */
    int frames;              /* > 0: render this many frames, then exit */
    const char *screenshot;  /* PNG of the last frame (with frames or a script) */
    const char *script;      /* timed actions, see view_script.c */
    const char *timings;     /* per-frame timings as JSON */
    bool bench;              /* the built-in benchmark; prints its summary as JSON */
    bool has_device;
    int device;
} view_desc;

int view_run(const view_desc *desc);

#endif
