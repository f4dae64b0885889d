/* The glTF document as plain C data: what the one C++ file (gltf_doc.cpp, wrapping tinygltf)
 * extracts, already validated and flattened to world space. Private to the scene module.
 *
 * Every accessor, buffer view and index has been bounds-checked; every number is finite.
 * No C++ exception crosses this interface. */
#ifndef CAUSTICS_GLTF_DOC_H
#define CAUSTICS_GLTF_DOC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "common/diag.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gltf_doc_material {
    char name[64];
    double ior, dispersion, transmission, thickness, attenuation_distance;
    double attenuation_color[3];
    bool has_ior, has_dispersion, has_volume, has_transmission;
} gltf_doc_material;

/* The triangles of one mesh instance with one material, in world space. */
typedef struct gltf_doc_primitive {
    char name[64];        /* node name, or "mesh M" */
    int node, mesh, material; /* material −1: the glTF default material */
    bool receiver;        /* node extras.caustics_receiver == true */
    int position_count;
    double *positions;    /* xyz × position_count */
    int triangle_count;
    int *indices;         /* 3 × triangle_count, each < position_count */
} gltf_doc_primitive;

enum { GLTF_LIGHT_DIRECTIONAL, GLTF_LIGHT_POINT, GLTF_LIGHT_SPOT };

typedef struct gltf_doc_light {
    char name[64];
    int type;
    double color[3], intensity, range, inner_cone, outer_cone;
    double world[16]; /* column-major world matrix of the node */
} gltf_doc_light;

typedef struct gltf_doc_camera {
    char name[64];
    bool perspective;
    double yfov, aspect_ratio, znear, zfar, xmag, ymag;
    double world[16];
} gltf_doc_camera;

typedef struct gltf_doc {
    int material_count;
    gltf_doc_material *materials;
    int primitive_count;
    gltf_doc_primitive *primitives;
    int light_count;
    gltf_doc_light *lights;
    int camera_count;
    gltf_doc_camera *cameras;
    int skipped_primitive_count; /* points, lines, strips we do not use */
} gltf_doc;

cx_status gltf_doc_load(const char *path, gltf_doc *doc, cx_diag *d);
/* The same from bytes in memory (external URIs resolve against the working directory); `name`
 * stands for the file in messages. */
cx_status gltf_doc_load_memory(const void *bytes, size_t size, const char *name, gltf_doc *doc,
                               cx_diag *d);
void gltf_doc_free(gltf_doc *doc);

#ifdef __cplusplus
}
#endif

#endif
