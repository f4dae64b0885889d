#include "stiff.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void stiff_extrude(scene_polyhedron *p, const double (*xy)[2], int n, double z0, double z1)
{
    memset(p, 0, sizeof *p);
    p->vertex_count = 2 * n;
    p->face_count = n + 2;
    p->vertices = malloc(sizeof *p->vertices * (size_t)(2 * n));
    p->face_first = malloc(sizeof(int) * (size_t)(n + 2));
    p->face_vertex_count = malloc(sizeof(int) * (size_t)(n + 2));
    p->face_vertices = malloc(sizeof(int) * (size_t)(6 * n));
    p->face_planes = malloc(sizeof(scene_plane) * (size_t)(n + 2));
    for (int i = 0; i < n; i++) {
        p->vertices[i] = vec3_make(xy[i][0], xy[i][1], z0);
        p->vertices[n + i] = vec3_make(xy[i][0], xy[i][1], z1);
    }
    int used = 0;
    /* caps: z1 seen from +z counter-clockwise, z0 reversed */
    p->face_first[0] = used, p->face_vertex_count[0] = n;
    for (int i = 0; i < n; i++)
        p->face_vertices[used++] = n + i;
    p->face_planes[0] = (scene_plane){{0, 0, 1}, z1};
    p->face_first[1] = used, p->face_vertex_count[1] = n;
    for (int i = 0; i < n; i++)
        p->face_vertices[used++] = n - 1 - i;
    p->face_planes[1] = (scene_plane){{0, 0, -1}, -z0};
    for (int i = 0; i < n; i++) {
        int j = (i + 1) % n, f = 2 + i;
        p->face_first[f] = used, p->face_vertex_count[f] = 4;
        p->face_vertices[used++] = i;
        p->face_vertices[used++] = j;
        p->face_vertices[used++] = n + j;
        p->face_vertices[used++] = n + i;
        /* outward normal of edge i → j of a counter-clockwise polygon: (dy, −dx) */
        vec3 nrm = vec3_normalize(vec3_make(xy[j][1] - xy[i][1], xy[i][0] - xy[j][0], 0));
        p->face_planes[f] = (scene_plane){nrm, nrm.x * xy[i][0] + nrm.y * xy[i][1]};
    }
    p->bounds_min = p->bounds_max = p->vertices[0];
    for (int i = 1; i < 2 * n; i++) {
        p->bounds_min = vec3_min(p->bounds_min, p->vertices[i]);
        p->bounds_max = vec3_max(p->bounds_max, p->vertices[i]);
    }
    p->closed = p->convex = true;
}

static void plane_axes(vec3 d, vec3 *u, vec3 *w)
{
    vec3 a = fabs(d.x) < 0.6 ? vec3_make(1, 0, 0) : vec3_make(0, 1, 0);
    *u = vec3_normalize(vec3_sub(a, vec3_scale(d, vec3_dot(a, d))));
    *w = vec3_cross(d, *u);
}

static int cmp_pt(const void *a, const void *b)
{
    const double *p = a, *q = b;
    if (p[0] != q[0])
        return p[0] < q[0] ? -1 : 1;
    return (p[1] > q[1]) - (p[1] < q[1]);
}

static double cross3(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* Area of the convex hull of n points (x, y pairs; sorted in place). */
static double hull_area(double (*pt)[2], int n)
{
    qsort(pt, (size_t)n, sizeof *pt, cmp_pt);
    double(*h)[2] = malloc(sizeof *h * (size_t)(2 * n + 1));
    int k = 0;
    for (int i = 0; i < n; i++) {
        while (k >= 2 && cross3(h[k - 2], h[k - 1], pt[i]) <= 0)
            k--;
        memcpy(h[k++], pt[i], sizeof *h);
    }
    for (int i = n - 2, lo = k + 1; i >= 0; i--) {
        while (k >= lo && cross3(h[k - 2], h[k - 1], pt[i]) <= 0)
            k--;
        memcpy(h[k++], pt[i], sizeof *h);
    }
    double a = 0.0;
    for (int i = 1; i + 1 < k - 1; i++)
        a += cross3(h[0], h[i], h[i + 1]);
    free(h);
    return 0.5 * a;
}

double stiff_silhouette_area(const scene_polyhedron *p, vec3 d)
{
    vec3 u, w, c = vec3_scale(vec3_add(p->bounds_min, p->bounds_max), 0.5);
    plane_axes(d, &u, &w);
    double(*pt)[2] = malloc(sizeof *pt * (size_t)p->vertex_count);
    for (int i = 0; i < p->vertex_count; i++) {
        vec3 q = vec3_sub(p->vertices[i], c);
        pt[i][0] = vec3_dot(q, u), pt[i][1] = vec3_dot(q, w);
    }
    double a = hull_area(pt, p->vertex_count);
    free(pt);
    return a;
}

double stiff_footprint_area(const trace_result *r, const trace_beam *b, const scene_plane *pl)
{
    vec3 u, w;
    plane_axes(pl->normal, &u, &w);
    const vec3 *v = r->vertices + b->vertex_first;
    double nd = vec3_dot(pl->normal, b->dir), a = 0.0, x0 = 0, y0 = 0;
    for (int i = 0; i < b->vertex_count; i++) {
        /* relative to the first vertex's hit point: precision far from the origin */
        double t = (pl->d - vec3_dot(pl->normal, v[i])) / nd;
        vec3 q = vec3_sub(vec3_madd(v[i], b->dir, t), v[0]);
        double x = vec3_dot(q, u), y = vec3_dot(q, w);
        if (i == 0)
            x0 = x, y0 = y;
        else if (i + 1 < b->vertex_count) {
            double t2 = (pl->d - vec3_dot(pl->normal, v[i + 1])) / nd;
            vec3 q2 = vec3_sub(vec3_madd(v[i + 1], b->dir, t2), v[0]);
            a += (x - x0) * (vec3_dot(q2, w) - y0) - (vec3_dot(q2, u) - x0) * (y - y0);
        }
    }
    return 0.5 * fabs(a);
}

double stiff_fresnel_r(double cos_i, double n1, double n2)
{
    long double ci = cos_i, eta = (long double)n1 / n2;
    long double s2 = (1.0L - ci) * (1.0L + ci) * eta * eta;
    if (s2 >= 1.0L)
        return 1.0;
    long double ct = sqrtl((1.0L - s2));
    long double rs = (n1 * ci - n2 * ct) / (n1 * ci + n2 * ct);
    long double rp = (n2 * ci - n1 * ct) / (n2 * ci + n1 * ct);
    return (double)(0.5L * (rs * rs + rp * rp));
}

static bool beam_ok(const trace_result *r, const trace_beam *b)
{
    bool ok = vec3_is_finite(b->dir) && isfinite(b->flux) && b->flux >= 0.0 &&
              isfinite(b->optical_path) && b->optical_path >= 0.0 && b->vertex_count >= 3;
    for (int i = 0; i < 4; i++)
        ok = ok && isfinite(b->stokes[i]);
    for (int i = 0; i < b->vertex_count; i++)
        ok = ok && vec3_is_finite(r->vertices[b->vertex_first + i]);
    return ok;
}

static const scene_light *light_of(const scene *s)
{
    return &s->lights[0];
}

bool stiff_trace(const trace_desc *desc, trace_result *r, const char *what)
{
    cx_diag d = {0};
    if (trace_run(desc, r, &d) != CX_OK) {
        fprintf(stderr, "%s: %s\n", what, d.message);
        return false;
    }
    int bad = 0;
    for (int i = 0; i < r->beam_count; i++)
        bad += !beam_ok(r, &r->beams[i]);
    for (int i = 0; i < r->batch_vertex_count; i++)
        bad += !vec3_is_finite(r->batch_vertices[i]);
    const trace_stats *t = &r->stats;
    /* the light's cross-section the casters intercept, from the hull of their vertices */
    const scene_light *l = light_of(desc->scene);
    double sil = 0.0;
    for (int c = 0; c < desc->scene->caster_count; c++)
        sil += stiff_silhouette_area(&desc->scene->casters[c].poly, l->direction);
    sil *= l->intensity;
    bool ok = bad == 0 && t->energy_error <= 1e-12 && t->cutoff_flux >= 0.0 &&
              t->plane_flux <= t->exit_flux * (1 + 1e-15) &&
              fabs(t->incident_flux - sil) <= 1e-9 * sil;
    if (!ok)
        fprintf(stderr, "%s: %d bad beams, energy error %.3g, incident %.17g, silhouette %.17g\n",
                what, bad, t->energy_error, t->incident_flux, sil);
    return ok;
}

double stiff_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

double stiff_path_flux(const trace_result *r, const trace_event *path, int count)
{
    double sum = 0.0;
    for (int i = 0; i < r->beam_count; i++) {
        const trace_beam *b = &r->beams[i];
        if (b->event_count == count &&
            memcmp(r->events + b->event_first, path, sizeof *path * (size_t)count) == 0)
            sum += b->flux;
    }
    return sum;
}
