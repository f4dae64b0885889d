#include "fixtures.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Points of pts on the plane (n, d), ordered counter-clockwise seen from the side n points to. */
static int face_points(const vec3 *pts, int n, vec3 nrm, double d, double tol, int *out)
{
    int m = 0;
    vec3 c = {0, 0, 0};
    for (int i = 0; i < n; i++)
        if (fabs(vec3_dot(nrm, pts[i]) - d) <= tol) {
            out[m++] = i;
            c = vec3_add(c, pts[i]);
        }
    c = vec3_scale(c, 1.0 / m);
    vec3 u = vec3_normalize(vec3_sub(pts[out[0]], c)), w = vec3_cross(nrm, u);
    double ang[64];
    for (int i = 0; i < m; i++) {
        vec3 e = vec3_sub(pts[out[i]], c);
        ang[i] = atan2(vec3_dot(e, w), vec3_dot(e, u));
    }
    for (int i = 1; i < m; i++)
        for (int j = i; j > 0 && ang[j - 1] > ang[j]; j--) {
            double t = ang[j];
            ang[j] = ang[j - 1];
            ang[j - 1] = t;
            int k = out[j];
            out[j] = out[j - 1];
            out[j - 1] = k;
        }
    return m;
}

static void hull_local(scene_polyhedron *p, const vec3 *pts, int n);

/* The hull is found relative to the bounding-box centre (exact planes far from the origin). */
void fixture_hull(scene_polyhedron *p, const vec3 *pts, int n)
{
    vec3 lo = pts[0], hi = pts[0], local[64];
    for (int i = 0; i < n; i++)
        lo = vec3_min(lo, pts[i]), hi = vec3_max(hi, pts[i]);
    vec3 c = vec3_scale(vec3_add(lo, hi), 0.5);
    for (int i = 0; i < n && i < 64; i++)
        local[i] = vec3_sub(pts[i], c);
    hull_local(p, local, n);
    for (int i = 0; i < n; i++)
        p->vertices[i] = pts[i];
    for (int f = 0; f < p->face_count; f++)
        p->face_planes[f].d += vec3_dot(p->face_planes[f].normal, c);
    p->bounds_min = lo, p->bounds_max = hi;
}

static void hull_local(scene_polyhedron *p, const vec3 *pts, int n)
{
    memset(p, 0, sizeof *p);
    p->vertex_count = n;
    p->vertices = malloc(sizeof *p->vertices * (size_t)n);
    memcpy(p->vertices, pts, sizeof *pts * (size_t)n);
    p->face_first = malloc(sizeof(int) * 4096);
    p->face_vertex_count = malloc(sizeof(int) * 4096);
    p->face_vertices = malloc(sizeof(int) * 4096 * 8);
    p->face_planes = malloc(sizeof(scene_plane) * 4096);
    vec3 lo = pts[0], hi = pts[0];
    for (int i = 0; i < n; i++)
        lo = vec3_min(lo, pts[i]), hi = vec3_max(hi, pts[i]);
    double tol = 1e-9 * vec3_length(vec3_sub(hi, lo));
    int used = 0;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            for (int k = j + 1; k < n; k++) {
                vec3 nrm = vec3_cross(vec3_sub(pts[j], pts[i]), vec3_sub(pts[k], pts[i]));
                if (vec3_length(nrm) < 1e-12)
                    continue;
                nrm = vec3_normalize(nrm);
                double d = vec3_dot(nrm, pts[i]);
                int above = 0, below = 0;
                for (int q = 0; q < n; q++) {
                    double s = vec3_dot(nrm, pts[q]) - d;
                    above += s > tol, below += s < -tol;
                }
                if (above && below)
                    continue;
                if (above)
                    nrm = vec3_neg(nrm), d = -d;
                bool dup = false;
                for (int f = 0; f < p->face_count && !dup; f++)
                    dup = vec3_dot(p->face_planes[f].normal, nrm) > 1 - 1e-12 &&
                          fabs(p->face_planes[f].d - d) <= tol;
                if (dup)
                    continue;
                int f = p->face_count++;
                p->face_planes[f] = (scene_plane){nrm, d};
                p->face_first[f] = used;
                p->face_vertex_count[f] = face_points(pts, n, nrm, d, tol, p->face_vertices + used);
                used += p->face_vertex_count[f];
            }
    p->bounds_min = lo, p->bounds_max = hi;
    p->closed = p->convex = true;
}

void fixture_box(scene_polyhedron *p, vec3 lo, vec3 hi)
{
    vec3 v[8];
    for (int i = 0; i < 8; i++)
        v[i] = vec3_make(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    fixture_hull(p, v, 8);
}

void fixture_free_poly(scene_polyhedron *p)
{
    free(p->vertices);
    free(p->face_first);
    free(p->face_vertex_count);
    free(p->face_vertices);
    free(p->face_planes);
    memset(p, 0, sizeof *p);
}

void fixture_init(fixture *fx, const scene_polyhedron *poly, double ior, vec3 light_dir,
                  vec3 plane_normal, double plane_d)
{
    memset(fx, 0, sizeof *fx);
    strcpy(fx->caster.name, "test caster");
    fx->caster.node = fx->caster.mesh = -1;
    fx->caster.material = (scene_material){
        .ior = ior, .attenuation_distance = INFINITY, .attenuation_color = {1, 1, 1}};
    fx->caster.poly = *poly;
    fx->light = (scene_light){.type = SCENE_LIGHT_DIRECTIONAL,
                              .direction = vec3_normalize(light_dir),
                              .color = {1, 1, 1},
                              .intensity = 1.0};
    strcpy(fx->light.name, "test sun");
    fx->scene.caster_count = 1;
    fx->scene.casters = &fx->caster;
    fx->scene.light_count = 1;
    fx->scene.lights = &fx->light;
    fx->scene.plane = (scene_plane){vec3_normalize(plane_normal), plane_d};
    fixture_samples(fx, 1, NULL);
}

void fixture_samples(fixture *fx, int count, const double *lambdas)
{
    optics_samples_deinit(&fx->samples);
    cx_diag d = {0};
    optics_samples_desc desc = {
        .count = count, .lambdas = lambdas, .spectrum = OPTICS_SPECTRUM_D65};
    if (optics_samples_init(&fx->samples, &desc, &d) != CX_OK) {
        diag_print(&d);
        abort();
    }
}

void fixture_free(fixture *fx)
{
    optics_samples_deinit(&fx->samples);
}

int fixture_face_towards(const scene_polyhedron *p, vec3 n)
{
    int best = 0;
    for (int f = 1; f < p->face_count; f++)
        if (vec3_dot(p->face_planes[f].normal, n) > vec3_dot(p->face_planes[best].normal, n))
            best = f;
    return best;
}
