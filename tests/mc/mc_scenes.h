/* Hand-built scenes for the Monte Carlo tests: one convex caster (a box or a triangular
 * prism), a directional light and a plane, built through scene_polyhedron_build. */
#ifndef CAUSTICS_TEST_MC_SCENES_H
#define CAUSTICS_TEST_MC_SCENES_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene.h"

#define MC_TEST_PI 3.14159265358979323846

/* Fills everything but the caster's polyhedron; returns false on allocation failure. */
static inline bool mc_test_scene_init(scene *s, vec3 light_dir, double lux, vec3 plane_n,
                                      double plane_d, double ior)
{
    *s = (scene){0};
    s->casters = calloc(1, sizeof *s->casters);
    s->lights = calloc(1, sizeof *s->lights);
    if (!s->casters || !s->lights)
        return false;
    s->caster_count = 1;
    s->light_count = 1;
    s->lights[0] = (scene_light){.name = "test sun", .type = SCENE_LIGHT_DIRECTIONAL,
                                 .direction = vec3_normalize(light_dir),
                                 .color = {1.0, 1.0, 1.0}, .intensity = lux};
    s->plane = (scene_plane){vec3_normalize(plane_n), plane_d};
    s->plane_source = SCENE_PLANE_OPTION;
    scene_caster *c = &s->casters[0];
    strcpy(c->name, "test caster");
    c->node = c->mesh = -1;
    c->material = (scene_material){.name = "test", .ior = ior, .transmission = 1.0,
                                   .attenuation_distance = INFINITY,
                                   .attenuation_color = {1.0, 1.0, 1.0}};
    return true;
}

/* Quads (a, b, c, d), counter-clockwise seen from outside, into triangles. */
static inline int mc_test_quads(const int (*quads)[4], int n, int *tri)
{
    for (int q = 0; q < n; q++) {
        const int *v = quads[q];
        int t[6] = {v[0], v[1], v[2], v[0], v[2], v[3]};
        memcpy(tri + 6 * q, t, sizeof t);
    }
    return 2 * n;
}

/* Axis-aligned box lo..hi. */
static inline bool mc_test_box(scene *s, vec3 lo, vec3 hi)
{
    vec3 p[8];
    for (int k = 0; k < 8; k++)
        p[k] = vec3_make(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    static const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                    {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    int tri[36];
    int nt = mc_test_quads(quads, 6, tri);
    cx_diag d = {0};
    scene_polyhedron *poly = &s->casters[0].poly;
    return scene_polyhedron_build(poly, p, 8, tri, nt, "box", &d) == CX_OK && poly->closed &&
           poly->convex;
}

/* Prism along z (length len, centred on z = 0) whose cross-section is the isosceles triangle
 * with base (−b/2, 0)..(b/2, 0) on y = 0 and apex angle `apex` (radians) at the top. */
static inline bool mc_test_prism(scene *s, double b, double apex, double len)
{
    double h = 0.5 * b / tan(0.5 * apex);
    double xy[3][2] = {{-0.5 * b, 0.0}, {0.5 * b, 0.0}, {0.0, h}};
    vec3 p[6];
    for (int k = 0; k < 6; k++)
        p[k] = vec3_make(xy[k % 3][0], xy[k % 3][1], k < 3 ? -0.5 * len : 0.5 * len);
    static const int quads[3][4] = {{0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
    int tri[24];
    int nt = mc_test_quads(quads, 3, tri);
    int ends[6] = {0, 2, 1, 3, 4, 5};
    memcpy(tri + 3 * nt, ends, sizeof ends);
    nt += 2;
    cx_diag d = {0};
    scene_polyhedron *poly = &s->casters[0].poly;
    return scene_polyhedron_build(poly, p, 6, tri, nt, "prism", &d) == CX_OK && poly->closed &&
           poly->convex;
}

static inline double mc_test_luminance(const float *rgb)
{
    return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
}

#endif
