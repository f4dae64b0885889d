/* Whether a linear blend of two matched polygons stays convex: the test the tracer makes of
 * each pair of neighbouring samples (trace_batch.c) and the renderer of each virtual black end
 * (src/gpu/sweep.c, and its float twin shaders/ends.comp). Header only: both modules take it
 * without depending on each other. */
#ifndef CAUSTICS_BLEND_CONVEX_H
#define CAUSTICS_BLEND_CONVEX_H

#include <math.h>
#include <stdbool.h>

static inline double blend_cross2(const double *a, const double *b)
{
    return a[0] * b[1] - a[1] * b[0];
}

/* Plain comparisons: fmax is a library call, and this runs for every pair of samples. */
static inline double blend_max2(double a, double b)
{
    return a > b ? a : b;
}

/* True when every polygon (1 − t)A + tB, t ∈ [0, 1], is convex and of one orientation; a and b
 * hold m vertices each as x, y pairs. Each turn of the blend is a quadratic in t with Bernstein
 * coefficients b0 = A's turn, b2 = B's turn and b1 their mixed term; it stays ≥ 0 on [0, 1] iff
 * b0, b2 ≥ 0 and b1 ≥ −√(b0 b2). Zero-length edges give zero turns, which count as convex. */
static inline bool blend_convex(const double *a, const double *b, int m)
{
    double area_a = 0.0, area_b = 0.0, ext = 0.0;
    for (int i = 0; i < m; i++) {
        int j = (i + 1) % m;
        area_a += blend_cross2(a + 2 * i, a + 2 * j);
        area_b += blend_cross2(b + 2 * i, b + 2 * j);
        ext = blend_max2(ext, blend_max2(fabs(a[2 * i] - a[0]) + fabs(a[2 * i + 1] - a[1]),
                                         fabs(b[2 * i] - b[0]) + fabs(b[2 * i + 1] - b[1])));
    }
    if (area_a * area_b < 0.0)
        return false;
    double sigma = area_a + area_b < 0.0 ? -1.0 : 1.0, tol = 1e-9 * ext * ext;
    for (int i = 0; i < m; i++) {
        int j = (i + 1) % m, k = (i + 2) % m;
        double ea0[2] = {a[2 * j] - a[2 * i], a[2 * j + 1] - a[2 * i + 1]};
        double ea1[2] = {a[2 * k] - a[2 * j], a[2 * k + 1] - a[2 * j + 1]};
        double eb0[2] = {b[2 * j] - b[2 * i], b[2 * j + 1] - b[2 * i + 1]};
        double eb1[2] = {b[2 * k] - b[2 * j], b[2 * k + 1] - b[2 * j + 1]};
        double b0 = sigma * blend_cross2(ea0, ea1), b2 = sigma * blend_cross2(eb0, eb1);
        double b1 = sigma * 0.5 * (blend_cross2(ea0, eb1) + blend_cross2(eb0, ea1));
        if (b0 < -tol || b2 < -tol || b1 < -sqrt(blend_max2(b0, 0.0) * blend_max2(b2, 0.0)) - tol)
            return false;
    }
    return true;
}

#endif
