/* The tracer's plane geometry against brute force: the exponential integral over triangles
 * (Beer–Lambert across a beam), convex clipping with labels, the convexity of blends. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "trace/trace_internal.h"

/* Mean of exp(f) over the triangle by the midpoint rule on an N×N barycentric grid. */
static double brute_mean(double f0, double f1, double f2)
{
    const int n = 600;
    double sum = 0.0;
    int count = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; i + j < n; j++)
            for (int up = 0; up < (i + j + 1 < n ? 2 : 1); up++) {
                /* centroids of the small triangles, upright and inverted */
                double a = up ? (i + 2.0 / 3) / n : (i + 1.0 / 3) / n;
                double b = up ? (j + 2.0 / 3) / n : (j + 1.0 / 3) / n;
                double c = 1.0 - a - b;
                sum += exp(a * f1 + b * f2 + c * f0);
                count++;
            }
    return sum / count;
}

static void exp_integral(void)
{
    const double cases[][3] = {{0, 0, 0},        {-1, -1, -1},      {-0.3, -0.1, -0.2},
                               {0, -1e-9, 2e-9}, {-0.05, 0, -0.02}, {-3, -0.5, -1},
                               {-20, -1, -5},    {-0.09, -0.1, 0},  {-8, -8, -8.00001}};
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const double *f = cases[k];
        double got = trace_exp_mean_triangle(f[0], f[1], f[2]);
        double want = brute_mean(f[0], f[1], f[2]);
        double spread = fmax(fmax(fabs(f[0] - f[1]), fabs(f[1] - f[2])), fabs(f[0] - f[2]));
        /* midpoint rule error ~ spread² / n² */
        CHECK_REL(got, want,
                  1e-10 + 1e-6 * spread * spread); /* the brute sum's own rounding: 1e-11 */
        /* symmetric in its arguments */
        CHECK_REL(trace_exp_mean_triangle(f[2], f[0], f[1]), got, 1e-14);
    }
    /* equal values: exactly exp(f); either side of the series switch agrees */
    CHECK_REL(trace_exp_mean_triangle(-2, -2, -2), exp(-2), 1e-15);
    CHECK_REL(trace_exp_mean_triangle(0, -0.0999999, -0.05),
              trace_exp_mean_triangle(0, -0.1000001, -0.05), 1e-6);
}

static void clipping(void)
{
    trace_pt2 sq[4] = {{0, 0, 10}, {1, 0, 11}, {1, 1, 12}, {0, 1, 13}}, out[8];
    /* keep x ≤ 0.25: the line x = 0.25 directed upwards (its left side is x < 0.25) */
    int n = trace_clip_halfplane(sq, 4, 0.25, 0, 0.25, 1, 99, 0.0, out);
    CHECK(n == 4);
    CHECK_NEAR(trace_polygon_area(out, n), 0.25, 1e-15);
    int labels = 0;
    for (int i = 0; i < n; i++)
        labels |= 1 << (out[i].label == 99 ? 0 : out[i].label - 9);
    CHECK(labels == (1 | 2 | 8 | 16)); /* 99; 10 and 12 cut short; 13; edge 11 is gone */
    /* ∫ path over the piece / area = path at its centroid (x = 0.125, y = 0.5) */
    double mean;
    trace_affine path = {0.5, 1.0, 2.0};
    trace_polygon_transmitted(out, n, 0.0, path, &mean);
    CHECK_NEAR(mean, 0.5 + 0.125 + 2.0 * 0.5, 1e-14);
    /* ∫ exp(−kappa path) over the piece [0, 0.25] × [0, 1] against a midpoint sum */
    double kappa = 0.7, sum = 0.0;
    int steps = 400;
    for (int i = 0; i < steps; i++)
        for (int j = 0; j < steps; j++) {
            double x = 0.25 * (i + 0.5) / steps, y = (j + 0.5) / steps;
            sum += exp(-kappa * trace_affine_at(path, x, y)) * (0.25 / steps) * (1.0 / steps);
        }
    CHECK_REL(trace_polygon_transmitted(out, n, kappa, path, NULL), sum, 1e-5);
    /* a line missing the polygon keeps or removes it whole */
    CHECK(trace_clip_halfplane(sq, 4, 2, 1, 2, 0, 7, 0.0, out) == 0);
    CHECK(trace_clip_halfplane(sq, 4, 2, 0, 2, 1, 7, 0.0, out) == -1); /* all inside */
    /* cleaning drops zero-length edges and keeps the labels of the real ones */
    trace_pt2 dup[5] = {{0, 0, 1}, {1, 0, 2}, {1, 0, 3}, {1, 1, 4}, {0, 1, 5}};
    trace_pt2 copy[5];
    CHECK(trace_polygon_clean(dup, 5, 1e-12, copy) == 4); /* into another buffer */
    CHECK(copy[1].label == 3 && copy[0].label == 1 && dup[1].label == 2);
    CHECK(trace_polygon_clean(dup, 5, 1e-12, dup) == 4); /* in place */
    CHECK(dup[1].label == 3 && dup[0].label == 1);
}

/* The tracer's frame turn agrees with the optics module's for every quadrant. */
static void stokes_turn(void)
{
    optics_stokes in = {{1.0, 0.3, -0.5, 0.2}};
    for (int k = 0; k < 16; k++) {
        double phi = -3.0 + 0.4 * k;
        optics_stokes a = trace_stokes_turn(in, 2.0 * cos(phi), 2.0 * sin(phi));
        optics_stokes b = optics_stokes_rotate(in, phi);
        for (int i = 0; i < 4; i++)
            CHECK_NEAR(a.s[i], b.s[i], 1e-14);
    }
}

/* A convex counter-clockwise quadrilateral: four increasing angles on an ellipse, often a
 * long one, turned and moved at random. */
static double uniform(unsigned *seed)
{
    return rand_r(seed) / (double)RAND_MAX;
}
static void random_quad(unsigned *seed, double (*q)[2])
{
    double rx = 0.05 + 2.0 * uniform(seed), ry = 0.05 + 2.0 * uniform(seed);
    double cx = 2.0 * uniform(seed), turn = 6.28 * uniform(seed), a = 0.0;
    for (int i = 0; i < 4; i++) {
        a += 0.3 + 1.2 * uniform(seed); /* < 2π in all */
        double x = rx * cos(a), y = ry * sin(a);
        q[i][0] = cx + x * cos(turn) - y * sin(turn), q[i][1] = x * sin(turn) + y * cos(turn);
    }
}

/* The smallest turn (cross product of successive edges) of (1 − t)A + tB over a fine grid of
 * t: < 0 somewhere means a blend is not convex. */
static double brute_min_turn(const double (*a)[2], const double (*b)[2])
{
    double worst = INFINITY;
    for (int step = 0; step <= 2000; step++) {
        double t = step / 2000.0, p[4][2];
        for (int i = 0; i < 4; i++)
            for (int c = 0; c < 2; c++)
                p[i][c] = (1 - t) * a[i][c] + t * b[i][c];
        for (int i = 0; i < 4; i++) {
            const double *u = p[i], *v = p[(i + 1) % 4], *w = p[(i + 2) % 4];
            double turn = (v[0] - u[0]) * (w[1] - v[1]) - (v[1] - u[1]) * (w[0] - v[0]);
            worst = fmin(worst, turn);
        }
    }
    return worst;
}

/* trace_nonconvex_blends on batches of two quadrilaterals seen on the plane y = 0, built by
 * hand, against brute_min_turn. */
static void blend_convexity(void)
{
    enum { PAIRS = 400 };
    static trace_beam beams[2 * PAIRS];
    static trace_batch batches[PAIRS];
    static vec3 vertices[8 * PAIRS];
    scene_plane plane = {.normal = {0, 1, 0}, .d = 0.0};
    unsigned seed = 7u;
    long want = 0, ambiguous = 0;
    for (int k = 0; k < PAIRS; k++) {
        double a[4][2], b[4][2];
        random_quad(&seed, a);
        random_quad(&seed, b);
        double turn = brute_min_turn((const double (*)[2])a, (const double (*)[2])b);
        bool bad = turn < 0.0;
        ambiguous += fabs(turn) < 1e-6;
        want += bad;
        batches[k] = (trace_batch){.sample_count = 2, .vertex_count = 4,
                                   .vertex_first = 8 * k, .beam_first = 2 * k};
        for (int s = 0; s < 2; s++) {
            /* the polygon above the plane, travelling straight down onto it */
            beams[2 * k + s] = (trace_beam){.sample = s, .batch = k, .vertex_count = 4,
                                            .dir = {0, -1, 0}, .reaches_plane = true};
            for (int i = 0; i < 4; i++) {
                const double *p = s ? b[i] : a[i];
                vertices[8 * k + 4 * s + i] = vec3_make(p[0], 1.0, p[1]);
            }
        }
    }
    trace_result r = {.beam_count = 2 * PAIRS, .beams = beams, .batch_count = PAIRS,
                      .batches = batches, .batch_vertex_count = 8 * PAIRS,
                      .batch_vertices = vertices};
    CHECK(ambiguous == 0);
    CHECK(want > 20 && want < PAIRS - 20); /* both kinds occur */
    CHECK(trace_nonconvex_blends(&r, &plane) == want);
    printf("blends: %ld of %d pairs not convex, as brute force finds\n", want, PAIRS);
}

int main(void)
{
    exp_integral();
    clipping();
    blend_convexity();
    stokes_turn();
    return check_finish();
}
