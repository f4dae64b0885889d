/* The orbit camera: a target, a distance, yaw and pitch about the plane's normal. */
#include <math.h>

#include "view/view_internal.h"

#define PI 3.14159265358979323846
#define DEFAULT_PITCH (35.0 * PI / 180.0)
#define DEFAULT_YFOV (40.0 * PI / 180.0)

static void casters_bounds(const scene *s, vec3 *lo, vec3 *hi)
{
    *lo = vec3_make(-0.01, -0.01, -0.01);
    *hi = vec3_make(0.01, 0.01, 0.01);
    for (int k = 0; k < s->caster_count; k++) {
        *lo = k ? vec3_min(*lo, s->casters[k].poly.bounds_min) : s->casters[k].poly.bounds_min;
        *hi = k ? vec3_max(*hi, s->casters[k].poly.bounds_max) : s->casters[k].poly.bounds_max;
    }
}

/* Yaw and pitch of the eye seen from the target, in the plane's (u, v, n) frame. */
static void set_angles(view_camera *c, vec3 offset)
{
    vec3 dir = vec3_normalize(offset);
    c->pitch = asin(fmax(-1.0, fmin(1.0, vec3_dot(dir, c->up))));
    c->yaw = atan2(vec3_dot(dir, c->v), vec3_dot(dir, c->u));
}

view_camera view_camera_make(const scene *s)
{
    vec3 lo, hi;
    casters_bounds(s, &lo, &hi);
    view_camera c = {.target = vec3_lerp(lo, hi, 0.5), .up = vec3_normalize(s->plane.normal),
                     .yfov = DEFAULT_YFOV};
    scene_plane_basis(&s->plane, &c.u, &c.v);
    c.size = fmax(vec3_length(vec3_sub(hi, lo)), 1e-6);
    c.distance = 4.0 * c.size;
    c.pitch = DEFAULT_PITCH;
    c.yaw = -PI / 2;
    for (int k = 0; k < s->camera_count; k++) {
        const scene_camera *cam = &s->cameras[k];
        const double *m = cam->world_from_camera;
        vec3 eye = vec3_make(m[12], m[13], m[14]);
        vec3 forward = vec3_normalize(vec3_make(-m[8], -m[9], -m[10]));
        double t = vec3_dot(vec3_sub(c.target, eye), forward);
        if (!vec3_is_finite(eye) || !vec3_is_finite(forward) || !(t > 0.0))
            continue;
        c.target = vec3_madd(eye, forward, t);
        c.distance = t;
        if (cam->perspective && cam->yfov > 0.0 && cam->yfov < PI)
            c.yfov = cam->yfov;
        set_angles(&c, vec3_sub(eye, c.target));
        break;
    }
    return c;
}

vec3 view_camera_eye(const view_camera *c)
{
    vec3 n = c->up, u = c->u, v = c->v;
    vec3 dir = vec3_add(vec3_scale(u, cos(c->pitch) * cos(c->yaw)),
                        vec3_scale(v, cos(c->pitch) * sin(c->yaw)));
    dir = vec3_madd(dir, n, sin(c->pitch));
    return vec3_madd(c->target, dir, c->distance);
}

/* out = a · b for column-major 4×4 matrices. */
static void multiply(const double a[16], const double b[16], double out[16])
{
    for (int col = 0; col < 4; col++)
        for (int row = 0; row < 4; row++) {
            double sum = 0.0;
            for (int k = 0; k < 4; k++)
                sum += a[k * 4 + row] * b[col * 4 + k];
            out[col * 4 + row] = sum;
        }
}

static void to_float(const double m[16], float out[4][4])
{
    for (int col = 0; col < 4; col++)
        for (int row = 0; row < 4; row++)
            out[col][row] = (float)m[col * 4 + row];
}

void view_camera_matrix(const view_camera *c, double aspect, float out[4][4])
{
    vec3 eye = view_camera_eye(c);
    vec3 f = vec3_normalize(vec3_sub(c->target, eye));
    vec3 r = vec3_normalize(vec3_cross(f, c->up));
    vec3 u = vec3_cross(r, f);
    double view[16] = {r.x, u.x, -f.x, 0, r.y, u.y, -f.y, 0, r.z, u.z, -f.z, 0,
                       -vec3_dot(r, eye), -vec3_dot(u, eye), vec3_dot(f, eye), 1};
    /* Right-handed camera looking along −z into Vulkan's clip space: y down, depth 0..1. */
    double near = 0.02 * c->distance, far = 200.0 * (c->distance + c->size);
    double g = 1.0 / tan(0.5 * c->yfov);
    double proj[16] = {g / aspect, 0, 0, 0, 0, -g, 0, 0, 0, 0, far / (near - far), -1,
                       0, 0, near * far / (near - far), 0};
    double m[16];
    multiply(proj, view, m);
    to_float(m, out);
}

void view_camera_top_matrix(const scene_plane *plane, const double extent[4], double depth,
                            float out[4][4])
{
    vec3 u, v, n = plane->normal;
    scene_plane_basis(plane, &u, &v);
    double sx = 2.0 / (extent[2] - extent[0]), sy = 2.0 / (extent[3] - extent[1]);
    double sz = -0.5 / depth;
    double m[16] = {sx * u.x, sy * v.x, sz * n.x, 0, sx * u.y, sy * v.y, sz * n.y, 0,
                    sx * u.z, sy * v.z, sz * n.z, 0,
                    -sx * extent[0] - 1.0, -sy * extent[1] - 1.0, 0.5 - sz * plane->d, 1};
    to_float(m, out);
}
