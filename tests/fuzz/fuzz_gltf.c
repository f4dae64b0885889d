/* libFuzzer target: glTF bytes → scene build. Whatever the bytes, the loader must return
 * CX_OK or CX_INPUT with a one-line message, within bounded time and memory, with no
 * sanitizer report. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    diag_set_quiet(1);
    scene s;
    cx_diag d = {0};
    cx_status st = scene_load_memory(data, size, "fuzz input", &(scene_load_desc){0}, &s, &d);
    if (st == CX_OK) {
        /* A loaded scene is whole: every caster closed, every number finite. */
        for (int c = 0; c < s.caster_count; c++) {
            const scene_polyhedron *p = &s.casters[c].poly;
            if (!p->closed || p->face_count < 4)
                abort();
            for (int v = 0; v < p->vertex_count; v++)
                if (!vec3_is_finite(p->vertices[v]))
                    abort();
        }
        scene_free(&s);
    } else if (st != CX_INPUT || d.message[0] == '\0' || strchr(d.message, '\n')) {
        abort();
    }
    return 0;
}
