/* Random sweeps for the sweep tests, shared by the C and the C++ (GLSL-on-CPU) test: affine
 * families (translation, rotation, scaling, collapse to a segment or a point, standing still,
 * a flip through a line focus), Minkowski-matched pairs of different convex polygons, repeated
 * vertices and reversed orientation. Seeded, so every run sees the same cases. */
#ifndef CAUSTICS_TEST_SWEEP_CASES_H
#define CAUSTICS_TEST_SWEEP_CASES_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "gpu/sweep.h"

#define PI 3.14159265358979323846

typedef struct sweep_case {
    int n;
    double a[SWEEP_MAX_VERTICES][2], b[SWEEP_MAX_VERTICES][2];
} sweep_case;

typedef enum sweep_kind {
    KIND_TRANSLATE, KIND_ROTATE, KIND_SCALE, KIND_SEGMENT, KIND_POINT, KIND_STILL, KIND_FLIP,
    KIND_AFFINE, KIND_MINKOWSKI, KIND_COUNT
} sweep_kind;

static const char *const kind_names[KIND_COUNT] = {
    "translate", "rotate", "scale", "segment", "point", "still", "flip", "affine", "minkowski",
};

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;

static inline double rng_uniform(double lo, double hi)
{
    /* splitmix64 */
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return lo + (hi - lo) * (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

static inline int rng_int(int lo, int hi) { return lo + (int)rng_uniform(0.0, hi - lo + 1 - 1e-9); }

#define CONST2(p) ((const double (*)[2])(p))

/* m points on a rotated ellipse at sorted random angles: convex, CCW. */
static inline void make_convex(double (*p)[2], int m, double cx, double cy, double r)
{
    double ang[SWEEP_MAX_VERTICES], rx = r * rng_uniform(0.4, 1.0), ry = r * rng_uniform(0.4, 1.0);
    double rot = rng_uniform(0.0, 2.0 * PI);
    for (int i = 0; i < m; i++) ang[i] = rng_uniform(0.0, 2.0 * PI);
    for (int i = 1; i < m; i++)
        for (int j = i; j > 0 && ang[j] < ang[j - 1]; j--) {
            double s = ang[j];
            ang[j] = ang[j - 1];
            ang[j - 1] = s;
        }
    for (int i = 0; i < m; i++) {
        double ex = rx * cos(ang[i]), ey = ry * sin(ang[i]);
        p[i][0] = cx + ex * cos(rot) - ey * sin(rot);
        p[i][1] = cy + ex * sin(rot) + ey * cos(rot);
    }
}

/* P_b = M (P_a − c) + c + δ: every P(t) is an affine image of P_a, hence convex (a segment or a
 * point where the blended matrix is singular, CW where its determinant is negative). */
static inline void make_affine(sweep_case *s, int m, sweep_kind kind)
{
    double m00 = 1, m01 = 0, m10 = 0, m11 = 1, dx = 0, dy = 0, th = rng_uniform(-2.5, 2.5);
    double k = rng_uniform(0.2, 3.0), ux = cos(th), uy = sin(th), cx = rng_uniform(-0.3, 0.3);
    double cy = rng_uniform(-0.3, 0.3);
    s->n = m;
    make_convex(s->a, m, 0.0, 0.0, 1.0);
    switch (kind) {
    case KIND_TRANSLATE: dx = rng_uniform(-2, 2), dy = rng_uniform(-2, 2); break;
    case KIND_ROTATE: m00 = m11 = cos(th), m01 = -sin(th), m10 = sin(th); break;
    case KIND_SCALE: m00 = m11 = k, dx = rng_uniform(-0.5, 0.5), dy = rng_uniform(-0.5, 0.5); break;
    case KIND_SEGMENT: /* projection onto u: P_b is a segment */
        m00 = ux * ux, m01 = m10 = ux * uy, m11 = uy * uy, dx = rng_uniform(-1, 1);
        break;
    case KIND_POINT: m00 = m11 = 0, dx = rng_uniform(-1, 1), dy = rng_uniform(-1, 1); break;
    case KIND_STILL: break;
    case KIND_FLIP: m00 = -k * ux, m01 = 0.3 * uy, m10 = uy, m11 = ux; break;
    default:
        m00 = rng_uniform(-2, 2), m01 = rng_uniform(-2, 2), m10 = rng_uniform(-2, 2);
        m11 = rng_uniform(-2, 2), dx = rng_uniform(-1, 1), dy = rng_uniform(-1, 1);
        break;
    }
    for (int i = 0; i < m; i++) {
        double px = s->a[i][0] - cx, py = s->a[i][1] - cy;
        s->b[i][0] = m00 * px + m01 * py + cx + dx;
        s->b[i][1] = m10 * px + m11 * py + cy + dy;
    }
}

static inline double edge_angle(const double *p, const double *q)
{
    double a = atan2(q[1] - p[1], q[0] - p[0]);
    return a < 0.0 ? a + 2.0 * PI : a;
}

static inline int min_angle_start(const double (*p)[2], int m)
{
    int best = 0;
    for (int i = 1; i < m; i++)
        if (edge_angle(p[i], p[(i + 1) % m]) < edge_angle(p[best], p[(best + 1) % m])) best = i;
    return best;
}

/* Two different convex polygons matched as DESIGN §4.4 does it: the union of their edge
 * directions in angular order, an edge one polygon lacks being a zero-length edge (a repeated
 * vertex). Every P(t) is then the Minkowski blend (1 − t)Q ⊕ tS, which is convex. */
static inline void make_minkowski(sweep_case *s, int m1, int m2)
{
    double q[SWEEP_MAX_VERTICES][2], r[SWEEP_MAX_VERTICES][2];
    make_convex(q, m1, 0.0, 0.0, 1.0);
    make_convex(r, m2, rng_uniform(-1, 1), rng_uniform(-1, 1), rng_uniform(0.3, 1.5));
    int iq = min_angle_start(CONST2(q), m1), ir = min_angle_start(CONST2(r), m2), kq = 0, kr = 0;
    s->n = m1 + m2;
    for (int v = 0; v < s->n; v++) {
        const double *qa = q[(iq + kq) % m1], *ra = r[(ir + kr) % m2];
        s->a[v][0] = qa[0], s->a[v][1] = qa[1], s->b[v][0] = ra[0], s->b[v][1] = ra[1];
        double aq = kq < m1 ? edge_angle(qa, q[(iq + kq + 1) % m1]) : 1e9;
        double ar = kr < m2 ? edge_angle(ra, r[(ir + kr + 1) % m2]) : 1e9;
        if (aq < ar) kq++;
        else kr++;
    }
}

/* Repeats `count` random vertices in both polygons at the same place: zero-length edges in
 * P_a and P_b alike, which must not exclude anything. */
static inline void add_repeats(sweep_case *s, int count)
{
    for (int c = 0; c < count && s->n < SWEEP_MAX_VERTICES; c++) {
        int at = rng_int(0, s->n - 1);
        memmove(s->a[at + 1], s->a[at], sizeof s->a[0] * (size_t)(s->n - at));
        memmove(s->b[at + 1], s->b[at], sizeof s->b[0] * (size_t)(s->n - at));
        s->n++;
    }
}

/* Moves the second vertex of every repeated pair by `rel` · extent in a random direction, in
 * P_a and P_b independently: the rounding noise that clipping leaves on matched vertices. */
static inline void jitter_repeats(sweep_case *s, double rel)
{
    double ext = sweep_extent(CONST2(s->a), CONST2(s->b), s->n);
    for (int i = 1; i < s->n; i++) {
        if (s->a[i][0] != s->a[i - 1][0] || s->a[i][1] != s->a[i - 1][1]) continue;
        if (s->b[i][0] != s->b[i - 1][0] || s->b[i][1] != s->b[i - 1][1]) continue;
        double u = rng_uniform(0, 2 * PI), v = rng_uniform(0, 2 * PI);
        s->a[i][0] += rel * ext * cos(u), s->a[i][1] += rel * ext * sin(u);
        s->b[i][0] += rel * ext * cos(v), s->b[i][1] += rel * ext * sin(v);
    }
}

static inline void reverse_case(sweep_case *s)
{
    for (int i = 0, j = s->n - 1; i < j; i++, j--)
        for (int c = 0; c < 2; c++) {
            double t = s->a[i][c];
            s->a[i][c] = s->a[j][c], s->a[j][c] = t;
            t = s->b[i][c];
            s->b[i][c] = s->b[j][c], s->b[j][c] = t;
        }
}

static inline void make_case(sweep_case *s, sweep_kind kind)
{
    if (kind == KIND_MINKOWSKI) make_minkowski(s, rng_int(3, 10), rng_int(3, 10));
    else make_affine(s, rng_int(3, 12), kind);
    if (rng_uniform(0, 1) < 0.4) add_repeats(s, rng_int(1, 3));
    if (rng_uniform(0, 1) < 0.2) reverse_case(s);
}

static inline void blend(const sweep_case *s, double t, double (*p)[2])
{
    for (int i = 0; i < s->n; i++)
        for (int c = 0; c < 2; c++) p[i][c] = (1.0 - t) * s->a[i][c] + t * s->b[i][c];
}

static inline void bbox(const sweep_case *s, double lo[2], double hi[2])
{
    lo[0] = lo[1] = INFINITY;
    hi[0] = hi[1] = -INFINITY;
    for (int i = 0; i < s->n; i++)
        for (int c = 0; c < 2; c++) {
            lo[c] = fmin(lo[c], fmin(s->a[i][c], s->b[i][c]));
            hi[c] = fmax(hi[c], fmax(s->a[i][c], s->b[i][c]));
        }
}

/* Points where coverage is interesting: anywhere around the sweep, and near the vertices of
 * an intermediate polygon (close to the boundaries of T), within 2% of the sweep's size. */
static inline void pick_point(const sweep_case *s, int k, double x[2])
{
    double lo[2], hi[2], p[SWEEP_MAX_VERTICES][2];
    bbox(s, lo, hi);
    if (k % 2 == 0) {
        for (int c = 0; c < 2; c++) {
            double pad = 0.1 * (hi[c] - lo[c]);
            x[c] = rng_uniform(lo[c] - pad, hi[c] + pad);
        }
        return;
    }
    blend(s, rng_uniform(0, 1), p);
    int v = rng_int(0, s->n - 1);
    double r = 0.02 * fmax(hi[0] - lo[0], hi[1] - lo[1]);
    x[0] = p[v][0] + rng_uniform(-r, r);
    x[1] = p[v][1] + rng_uniform(-r, r);
}

#endif
