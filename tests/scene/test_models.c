/* Every committed model through the loader: face counts, closed and convex solids, materials
 * and n(λ) at the Fraunhofer lines against the literature (optics-data), light, receiver.
 *
 * usage: test_scene_models MODELS_DIR */
#include <string.h>

#include "check.h"
#include "models.h"
#include "optics/optics.h"
#include "scene/scene.h"

typedef struct expected_model {
    const char *file;
    int faces;
    double ior, dispersion;
} expected_model;

static const expected_model models[] = {
    {"brilliant.gltf", 57, 2.42, 0.36},  {"brilliant.glb", 57, 2.42, 0.36},
    {"oval.gltf", 57, 2.42, 0.36},       {"princess.gltf", 33, 2.42, 0.36},
    {"emerald.gltf", 57, 1.58, 0.3},     {"prism.gltf", 5, 1.5168, 20.0 / 64.17},
    {"slab.gltf", 6, 1.5168, 20.0 / 64.17}, {"cube.gltf", 6, 1.5, 0.0},
    {"octahedron.gltf", 8, 1.77, 0.28},
};

static void check_scene(const scene *s, const expected_model *m)
{
    CHECK(s->caster_count == 1);
    const scene_caster *c = &s->casters[0];
    CHECK(c->poly.face_count == m->faces);
    CHECK(c->poly.closed);
    CHECK(c->poly.convex);
    /* Euler: V − E + F = 2 for a closed polyhedron of genus 0; E = ½ Σ face sizes. */
    int edges2 = 0;
    for (int f = 0; f < c->poly.face_count; f++)
        edges2 += c->poly.face_vertex_count[f];
    CHECK(c->poly.vertex_count - edges2 / 2 + c->poly.face_count == 2);
    CHECK_NEAR(c->material.ior, m->ior, 1e-12);
    CHECK_NEAR(c->material.dispersion, m->dispersion, 1e-9);
    CHECK(c->material.transmission == 1.0);
    CHECK_NEAR(c->poly.bounds_min.y, 0.0, 1e-9);
    /* The generated sun travels down at 30° from the vertical, towards +x. */
    CHECK(!s->lights[0].is_default && s->lights[0].type == SCENE_LIGHT_DIRECTIONAL);
    CHECK_NEAR(s->lights[0].direction.x, 0.5, 1e-9);
    CHECK_NEAR(s->lights[0].direction.y, -sqrt(0.75), 1e-9);
    CHECK_NEAR(s->lights[0].intensity, 1.0, 0.0);
    /* Receiver 8 mm below the lowest point, facing up. */
    CHECK(s->plane_source == SCENE_PLANE_RECEIVER);
    CHECK_NEAR(s->plane.normal.y, 1.0, 1e-9);
    CHECK_NEAR(s->plane.d, -0.008, 1e-9);
    CHECK(s->camera_count == 1 && s->cameras[0].perspective);
}

/* The KHR diamond's n at F, d, C (optics-data, derived from the Cauchy law; 4 decimals). */
static void check_diamond_indices(const scene *s)
{
    optics_ior_model m = optics_make_khr_ior(s->casters[0].material.ior,
                                             s->casters[0].material.dispersion);
    CHECK_NEAR(optics_ior(&m, OPTICS_LAMBDA_F_NM), 2.4379, 5.5e-5);
    CHECK_NEAR(optics_ior(&m, OPTICS_LAMBDA_D_NM), 2.4200, 5.5e-5);
    CHECK_NEAR(optics_ior(&m, OPTICS_LAMBDA_C_NM), 2.4123, 5.5e-5);
}

/* N-BK7 as a two-term Cauchy law: exact n_d and n_F − n_C, the individual lines within the
 * law's own error against Schott's Sellmeier data (optics-data table). */
static void check_bk7_indices(const scene *s)
{
    optics_ior_model m = optics_make_khr_ior(s->casters[0].material.ior,
                                             s->casters[0].material.dispersion);
    double nf = optics_ior(&m, OPTICS_LAMBDA_F_NM), nc = optics_ior(&m, OPTICS_LAMBDA_C_NM);
    CHECK_NEAR(optics_ior(&m, OPTICS_LAMBDA_D_NM), 1.51680, 1e-12);
    CHECK_NEAR(nf - nc, (1.5168 - 1.0) / 64.17, 1e-12);
    CHECK_NEAR(nf, 1.52238, 2e-4);
    CHECK_NEAR(nc, 1.51432, 2e-4);
}

/* The .glb and the .gltf of the brilliant hold the same solid. */
static void check_same_solid(const scene *a, const scene *b)
{
    const scene_polyhedron *p = &a->casters[0].poly, *q = &b->casters[0].poly;
    CHECK(p->vertex_count == q->vertex_count && p->face_count == q->face_count);
    for (int v = 0; v < p->vertex_count && v < q->vertex_count; v++)
        CHECK(vec3_length(vec3_sub(p->vertices[v], q->vertices[v])) == 0.0);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s MODELS_DIR\n", argv[0]);
        return 2;
    }
    scene first = {0};
    for (size_t k = 0; k < sizeof models / sizeof models[0]; k++) {
        scene s;
        if (!check_load_model(argv[1], models[k].file, &s))
            continue;
        check_scene(&s, &models[k]);
        if (models[k].ior == 2.42)
            check_diamond_indices(&s);
        if (models[k].ior == 1.5168)
            check_bk7_indices(&s);
        if (k == 0) {
            first = s;
            continue;
        }
        if (k == 1)
            check_same_solid(&first, &s);
        scene_free(&s);
    }
    scene_free(&first);
    return check_finish();
}
