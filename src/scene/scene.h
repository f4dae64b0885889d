/* Scenes: casters (closed transparent polyhedra), one light, a receiving plane, cameras.
 *
 * Loaded from glTF 2.0 (.gltf with external or data-URI buffers, .glb); every input is
 * untrusted and validated. The scene holds the file's raw material values; turning them into
 * n(λ) is the optics module's job.
 *
 *     scene s; cx_diag d = {0};
 *     if (scene_load("models/brilliant.gltf", &(scene_load_desc){0}, &s, &d) != CX_OK) ...
 *     for (int i = 0; i < s.caster_count; i++) use(&s.casters[i].poly);
 *     scene_free(&s);
 */
#ifndef CAUSTICS_SCENE_H
#define CAUSTICS_SCENE_H

#include <stdbool.h>
#include <stddef.h>

#include "common/diag.h"
#include "common/vec3.h"

/* Limits on untrusted input (README "Guarantees"). */
#define SCENE_MAX_FILE_BYTES ((size_t)512 << 20)
#define SCENE_MAX_TRIANGLES 2000000
#define SCENE_MAX_NODE_DEPTH 64
#define SCENE_MAX_CASTERS 256

/* Points x with dot(normal, x) == d; normal is unit length. */
typedef struct scene_plane {
    vec3 normal;
    double d;
} scene_plane;

/* A polyhedron with convex polygon faces, counter-clockwise seen from outside.
 * Face f's vertices are face_vertices[face_first[f] .. face_first[f] + face_vertex_count[f]). */
typedef struct scene_polyhedron {
    int vertex_count;
    vec3 *vertices;
    int face_count;
    int *face_first;
    int *face_vertex_count;
    int *face_vertices;
    scene_plane *face_planes; /* outward normals */
    vec3 bounds_min, bounds_max;
    bool closed;  /* every edge shared by exactly two faces, orientations consistent */
    bool convex;  /* every vertex on or behind every face plane (tolerance relative to size) */
    int source_triangle_count;
} scene_polyhedron;

typedef struct scene_material {
    char name[64];
    double ior;                    /* KHR_materials_ior, default 1.5 */
    double dispersion;             /* KHR_materials_dispersion, 20 / V_d, default 0 */
    double transmission;           /* KHR_materials_transmission factor, default 0 */
    double thickness;              /* KHR_materials_volume thicknessFactor, default 0 */
    double attenuation_distance;   /* default +inf */
    double attenuation_color[3];   /* default 1, 1, 1 */
    bool has_ior, has_dispersion, has_volume, has_transmission;
} scene_material;

typedef struct scene_caster {
    char name[64];        /* node name, or "mesh N" */
    int node, mesh;       /* glTF indices, -1 for built-in geometry */
    scene_material material;
    scene_polyhedron poly; /* world space */
} scene_caster;

typedef enum scene_light_type {
    SCENE_LIGHT_DIRECTIONAL,
    SCENE_LIGHT_POINT,
    SCENE_LIGHT_SPOT,
} scene_light_type;

typedef struct scene_light {
    char name[64];
    scene_light_type type;
    vec3 direction;     /* unit, the direction light travels (node −Z) */
    vec3 position;      /* point and spot */
    double color[3];    /* linear RGB, default 1, 1, 1 */
    double intensity;   /* lux (directional) or candela */
    double range;       /* 0 = infinite */
    double inner_cone, outer_cone;
    bool is_default;    /* no light in the file: the built-in sun */
} scene_light;

typedef struct scene_camera {
    char name[64];
    bool perspective;
    double yfov, aspect_ratio, znear, zfar; /* perspective (aspect 0 = unset, zfar 0 = infinite) */
    double xmag, ymag;                      /* orthographic */
    double world_from_camera[16];           /* column-major, camera looks along its −Z */
} scene_camera;

typedef enum scene_plane_source {
    SCENE_PLANE_LOWEST_POINT, /* horizontal plane under the casters' lowest point */
    SCENE_PLANE_RECEIVER,     /* a node with extras.caustics_receiver = true */
    SCENE_PLANE_OPTION,       /* --plane */
} scene_plane_source;

typedef struct scene {
    char path[1024];
    int caster_count;
    scene_caster *casters;
    int light_count;          /* every light instanced by a node; light 0 is the one used */
    scene_light *lights;
    int camera_count;
    scene_camera *cameras;
    scene_plane plane;
    scene_plane_source plane_source;
    int ignored_primitive_count; /* non-triangle or non-caster primitives */
    char open_mesh_note[160];    /* first open transparent mesh, while loading */
} scene;

typedef struct scene_load_desc {
    int reserved; /* zero = defaults; nothing to set yet */
} scene_load_desc;

cx_status scene_load(const char *path, const scene_load_desc *desc, scene *out, cx_diag *d);
/* The same from bytes in memory (a .gltf's external URIs resolve against the working
 * directory); `name` stands for the file in messages. */
cx_status scene_load_memory(const void *bytes, size_t size, const char *name,
                            const scene_load_desc *desc, scene *out, cx_diag *d);
void scene_free(scene *s);

/* The default sun: D65, 1 lux, travelling down at 30° from the vertical (towards +x). */
scene_light scene_make_default_light(void);

/* Overrides from the command line; each validates its argument (finite, non-zero). */
cx_status scene_set_light_direction(scene *s, vec3 direction, cx_diag *d);
cx_status scene_set_plane(scene *s, vec3 normal, double dist, cx_diag *d);

/* Builds a polyhedron from a triangle soup (world space): welds vertices with a tolerance
 * relative to the bounding box, merges coplanar neighbouring triangles into polygon faces,
 * checks closedness and convexity. Fails (CX_INPUT) only on unusable geometry (NaN, no
 * triangles); an open or non-convex mesh is reported through the flags. `what` names the
 * mesh in messages. */
cx_status scene_polyhedron_build(scene_polyhedron *p, const vec3 *positions, int position_count,
                                 const int *indices, int triangle_count, const char *what,
                                 cx_diag *d);
void scene_polyhedron_free(scene_polyhedron *p);
/* The plane's 2-D axes, shared by every image of the plane (render, references, viewer):
 * u = the world x axis projected onto the plane (the z axis when the normal is nearly along x),
 * v = u × normal. For the horizontal plane with normal +y: u = +x, v = +z, so image columns run
 * along x and rows along z. Plane coordinates of a point p are (u·p, v·p). */
void scene_plane_basis(const scene_plane *plane, vec3 *u, vec3 *v);
/* Lowest point of the casters along `up` (a unit vector). */
double scene_lowest_point(const scene *s, vec3 up);

#endif
