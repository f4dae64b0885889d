/* Test scenes for the tracer built in code: convex polyhedra from point sets (brute-force
 * hull, faces oriented outward), one caster, a directional light and a plane. */
#ifndef CAUSTICS_TEST_TRACE_FIXTURES_H
#define CAUSTICS_TEST_TRACE_FIXTURES_H

#include "optics/optics.h"
#include "scene/scene.h"
#include "trace/trace.h"

typedef struct fixture {
    scene scene;
    scene_caster caster;
    scene_light light;
    optics_samples samples;
} fixture;

/* The convex hull of points (all of them hull vertices, no three collinear on an edge). */
void fixture_hull(scene_polyhedron *p, const vec3 *pts, int n);
void fixture_box(scene_polyhedron *p, vec3 lo, vec3 hi);
void fixture_free_poly(scene_polyhedron *p);
/* One caster with n_d = ior (no dispersion), light along light_dir (normalised here), plane. */
void fixture_init(fixture *fx, const scene_polyhedron *poly, double ior, vec3 light_dir,
                  vec3 plane_normal, double plane_d);
/* Samples at the given wavelengths (count > 0) or `count` spread ones (lambdas NULL). */
void fixture_samples(fixture *fx, int count, const double *lambdas);
void fixture_free(fixture *fx);
/* The face of p whose outward normal is closest to n. */
int fixture_face_towards(const scene_polyhedron *p, vec3 n);

#endif
