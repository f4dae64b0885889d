/* The tracer's plane geometry against brute force: the exponential integral over triangles
 * (Beer–Lambert across a beam), convex clipping with labels. */
#include <math.h>
#include <stdio.h>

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

int main(void)
{
    exp_integral();
    clipping();
    stokes_turn();
    return check_finish();
}
