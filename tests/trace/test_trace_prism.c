/* A 60° N-BK7 prism at minimum deviation: n = sin((A + D)/2) / sin(A/2) (optics-data.md). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "fixtures.h"

static const double pi = 3.14159265358979323846;

static double angle_between(vec3 a, vec3 b)
{
    return atan2(vec3_length(vec3_cross(a, b)), vec3_dot(a, b));
}

int main(void)
{
    optics_ior_model m;
    CHECK(optics_ior_preset("n-bk7", &m));
    double lambda = OPTICS_LAMBDA_D_NM, n = optics_ior(&m, lambda);
    double apex = pi / 3, dev = 2 * asin(n * sin(apex / 2)) - apex, theta = (apex + dev) / 2;
    /* Cross-section in the x-y plane, apex up, base at y = 0; extruded along z. */
    double s = 1.0, hgt = s * sin(apex);
    vec3 pts[6];
    for (int k = 0; k < 2; k++) {
        double z = k ? 0.5 : -0.5;
        pts[3 * k + 0] = vec3_make(-s / 2, 0, z);
        pts[3 * k + 1] = vec3_make(s / 2, 0, z);
        pts[3 * k + 2] = vec3_make(0, hgt, z);
    }
    scene_polyhedron p;
    fixture_hull(&p, pts, 6);
    CHECK(p.face_count == 5);
    int face_a = fixture_face_towards(&p, vec3_make(-cos(pi / 6), sin(pi / 6), 0));
    int face_b = fixture_face_towards(&p, vec3_make(cos(pi / 6), sin(pi / 6), 0));
    /* −n_a points 30° below the horizontal; the ray comes in θ further round, so the ray
     * inside runs parallel to the base. */
    vec3 light = vec3_make(cos(theta - pi / 6), sin(theta - pi / 6), 0);
    CHECK_NEAR(angle_between(light, vec3_neg(p.face_planes[face_a].normal)), theta, 1e-12);
    fixture f;
    fixture_init(&f, &p, 1.5, light, vec3_make(-1, 0, 0), -5.0);
    fixture_samples(&f, 1, &lambda);
    trace_result r = {0};
    cx_diag d = {0};
    trace_desc desc = {.scene = &f.scene, .samples = &f.samples, .ior = &m, .depth = 8};
    CHECK(trace_run(&desc, &r, &d) == CX_OK);
    CHECK(r.stats.energy_error <= 1e-12);
    char want[64], buf[64];
    snprintf(want, sizeof want, "T%d T%d", face_a, face_b);
    int found = 0;
    for (int i = 0; i < r.beam_count; i++) {
        const trace_beam *b = &r.beams[i];
        if (strcmp(trace_path_string(&r, b, buf, sizeof buf), want) != 0)
            continue;
        found++;
        double got = angle_between(light, b->dir);
        CHECK_NEAR(got, dev, 1e-9);
        /* the exit ray is the mirror image of the entry ray */
        CHECK_NEAR(angle_between(b->dir, p.face_planes[face_b].normal), theta, 1e-9);
        printf("%s: deviation %.12f deg, minimum deviation %.12f deg (n = %.6f)\n", want,
               got * 180 / pi, dev * 180 / pi, n);
    }
    CHECK(found == 1);
    CHECK_NEAR(dev * 180 / pi, 38.6467, 1e-3); /* the literature value for N-BK7 */
    trace_result_free(&r);
    fixture_free(&f);
    fixture_free_poly(&p);
    return check_finish();
}
