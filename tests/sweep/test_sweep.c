/* Tests of the analytic sweep integral (src/gpu/sweep.c, the C twin of shaders/sweep.glsl).
 *
 * Every expected value is computed independently of the code under test: coverage against
 * the brute-force midpoint rule over t (and, for pure translation, a Cyrus–Beck clip of the
 * line x − tδ), areas against the trapezoid formula of the blended polygon, weights against
 * Simpson quadrature of |area(P(t))|, energy against a fine grid over the plane.
 *
 *     test_sweep SHADER_DIR        run the tests (SHADER_DIR holds sweep.glsl)
 *     test_sweep --bench           print the median time of one sweep_coverage call */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "gpu/sweep.h"
#include "tests/check.h"
#include "tests/sweep/sweep_cases.h"

#define BRUTE_STEPS 100000L
/* i0, i1 <= 1/2: the scale of the coverage tolerance, |Δ| <= 1e-4 · max(|ref|, 1/2).
 * The midpoint rule errs by at most 1/(2 steps) = 5e-6 per boundary of T, so this allows ten
 * boundaries, while a missed or spurious piece of T wider than 5e-5 fails. */
#define COVER_SCALE 0.5
#define COVER_REL 1e-4

static int near_cover(double got, double ref)
{
    return fabs(got - ref) <= COVER_REL * fmax(fabs(ref), COVER_SCALE);
}

static void test_coverage_brute(void)
{
    int cases = 0, fails = 0;
    double worst = 0.0;
    for (int kind = 0; kind < KIND_COUNT; kind++)
        for (int r = 0; r < 24; r++) {
            sweep_case s;
            make_case(&s, (sweep_kind)kind);
            for (int k = 0; k < 5; k++) {
                double x[2], i0, i1, b0, b1;
                pick_point(&s, k, x);
                sweep_coverage(x, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
                sweep_coverage_brute(x, CONST2(s.a), CONST2(s.b), s.n, BRUTE_STEPS, &b0, &b1);
                worst = fmax(worst, fmax(fabs(i0 - b0), fabs(i1 - b1)));
                cases++;
                if (near_cover(i0, b0) && near_cover(i1, b1)) continue;
                fails++;
                fprintf(stderr, "coverage %s n=%d x=(%g, %g): (%.9f, %.9f) brute (%.9f, %.9f)\n",
                        kind_names[kind], s.n, x[0], x[1], i0, i1, b0, b1);
            }
        }
    printf("coverage vs brute force: %d cases, worst |Δ| %.2e\n", cases, worst);
    CHECK(fails == 0);
    CHECK(cases >= 1000);
}

/* The split moments (each half of [0, 1] on its own) against the brute force, which splits
 * its steps the same way. */
static void test_split_brute(void)
{
    int cases = 0, fails = 0;
    for (int kind = 0; kind < KIND_COUNT; kind++)
        for (int r = 0; r < 12; r++) {
            sweep_case s;
            make_case(&s, (sweep_kind)kind);
            for (int k = 0; k < 5; k++) {
                double x[2], m[4], b[4], i0, i1;
                pick_point(&s, k, x);
                sweep_coverage_split(x, CONST2(s.a), CONST2(s.b), s.n, m);
                sweep_coverage_brute_split(x, CONST2(s.a), CONST2(s.b), s.n, BRUTE_STEPS, b);
                sweep_coverage(x, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
                int ok = i0 == m[0] - m[1] && i1 == m[1];
                for (int c = 0; c < 4; c++) ok = ok && near_cover(m[c], b[c]);
                cases++;
                if (ok) continue;
                fails++;
                fprintf(stderr, "split %s n=%d x=(%g, %g): (%.9f %.9f %.9f %.9f) brute (%.9f %.9f "
                        "%.9f %.9f)\n", kind_names[kind], s.n, x[0], x[1], m[0], m[1], m[2], m[3],
                        b[0], b[1], b[2], b[3]);
            }
        }
    printf("split moments vs brute force: %d cases\n", cases);
    CHECK(fails == 0);
    CHECK(cases >= 500);
}

/* One record for a virtual black end and the sweep it extends (SWEEP_PART_START, _END)
 * deposits, colour by colour, what the two sweeps deposit apart. */
static void test_merged_records(void)
{
    int points = 0, fails = 0, inside = 0;
    double worst = 0.0;
    for (int kind = 0; kind < KIND_COUNT; kind++)
        for (int r = 0; r < 8; r++) {
            sweep_case s;
            make_case(&s, (sweep_kind)kind);
            int n = s.n, start = r % 2 == 0;
            /* The sweep P_1 → P_2 is s; the black end is extrapolated vertex by vertex, before
             * P_1 (start) or after P_2 (end), as the projection pass does. */
            double black[SWEEP_MAX_VERTICES][2];
            for (int i = 0; i < n; i++)
                for (int c = 0; c < 2; c++)
                    black[i][c] = start ? 2.0 * s.a[i][c] - s.b[i][c] : 2.0 * s.b[i][c] - s.a[i][c];
            const double(*from)[2] = start ? CONST2(black) : CONST2(s.a);
            const double(*to)[2] = start ? CONST2(s.b) : CONST2(black);
            const double(*end_a)[2] = start ? CONST2(black) : CONST2(s.b);
            const double(*end_b)[2] = start ? CONST2(s.a) : CONST2(black);
            double coef[3], coef_end[3], wa, wb, we, unused;
            double phi_a = rng_uniform(0.2, 2.0), phi_b = rng_uniform(0.2, 2.0);
            sweep_area_quadratic(CONST2(s.a), CONST2(s.b), n, coef);
            sweep_area_quadratic(end_a, end_b, n, coef_end);
            if (sweep_weights(phi_a, phi_b, coef, &wa, &wb) != 0 ||
                sweep_weights(start ? 0.0 : phi_b, start ? phi_a : 0.0, coef_end,
                              start ? &unused : &we, start ? &we : &unused) != 0)
                continue; /* a singular side is deposited another way (sweeps.comp) */
            double rw_a[4], rw_b[4];
            sweep_record_weights(start ? SWEEP_PART_START : SWEEP_PART_END, wa, wb, we, rw_a, rw_b);
            for (int k = 0; k < 40; k++) {
                double x[2], m[4], i0, i1, e0, e1;
                pick_point(&s, k, x);
                sweep_coverage_split(x, from, to, n, m);
                sweep_coverage(x, CONST2(s.a), CONST2(s.b), n, &i0, &i1);
                sweep_coverage(x, end_a, end_b, n, &e0, &e1);
                double got_a = 0.0, got_b = 0.0;
                for (int c = 0; c < 4; c++) got_a += rw_a[c] * m[c], got_b += rw_b[c] * m[c];
                /* start: c_a is P_1's colour (the black end's side b and the sweep's side a);
                 * end: c_b is P_2's (the sweep's side b and the black end's side a). */
                double want_a = start ? we * e1 + wa * i0 : wa * i0;
                double want_b = start ? wb * i1 : wb * i1 + we * e0;
                double scale = 0.5 * (wa + wb + we);
                double err = fmax(fabs(got_a - want_a), fabs(got_b - want_b)) / scale;
                worst = fmax(worst, err);
                points++;
                inside += want_a + want_b > 0.0;
                if (err > 1e-9) {
                    fails++;
                    fprintf(stderr, "merged %s %s n=%d x=(%g, %g): (%.12g, %.12g) apart (%.12g, "
                            "%.12g)\n", start ? "start" : "end", kind_names[kind], n, x[0], x[1],
                            got_a, got_b, want_a, want_b);
                }
            }
        }
    printf("merged records vs their two sweeps: %d points (%d covered), worst %.2e of the weights\n",
           points, inside, worst);
    CHECK(fails == 0);
    CHECK(points >= 1000 && inside >= points / 4);
}

/* Repeated vertices carrying rounding noise (1e-15 of the extent, far below the coincidence
 * tolerance): an edge of noise has a random direction and, if it were not skipped, would cut
 * the plane through the vertex in half. The brute force sees the true tiny edge. */
static void test_noisy_repeats(void)
{
    int fails = 0;
    for (int r = 0; r < 60; r++) {
        sweep_case s;
        make_case(&s, (sweep_kind)(r % KIND_COUNT));
        add_repeats(&s, 3);
        jitter_repeats(&s, 1e-15);
        for (int k = 0; k < 5; k++) {
            double x[2], i0, i1, b0, b1;
            pick_point(&s, k, x);
            sweep_coverage(x, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
            sweep_coverage_brute(x, CONST2(s.a), CONST2(s.b), s.n, BRUTE_STEPS / 4, &b0, &b1);
            double tol = 4 * COVER_REL * COVER_SCALE; /* a quarter of the steps */
            if (fabs(i0 - b0) > tol || fabs(i1 - b1) > tol) fails++;
        }
    }
    CHECK(fails == 0);
}

/* Pure translation by δ: x ∈ P_a + tδ iff x − tδ ∈ P_a, a line clipped by P_a's half-planes
 * (Cyrus–Beck) — linear in t, solved without any quadratic. */
static void translation_interval(const sweep_case *s, const double x[2], double *lo, double *hi)
{
    double dx = s->b[0][0] - s->a[0][0], dy = s->b[0][1] - s->a[0][1];
    *lo = 0.0, *hi = 1.0;
    for (int i = 0; i < s->n; i++) {
        const double *p = s->a[i], *q = s->a[(i + 1) % s->n];
        double ex = q[0] - p[0], ey = q[1] - p[1];
        double f0 = ex * (x[1] - p[1]) - ey * (x[0] - p[0]), f1 = -(ex * dy - ey * dx);
        if (f1 == 0.0) { /* parallel: all or nothing */
            if (f0 < 0.0) *hi = -1.0;
            continue;
        }
        double root = -f0 / f1;
        if (f1 > 0.0) *lo = fmax(*lo, root);
        else *hi = fmin(*hi, root);
    }
}

static void test_translation_exact(void)
{
    int fails = 0;
    for (int r = 0; r < 100; r++) {
        sweep_case s;
        make_affine(&s, rng_int(3, 12), KIND_TRANSLATE);
        for (int k = 0; k < 10; k++) {
            double x[2], i0, i1, lo, hi;
            pick_point(&s, k, x);
            sweep_coverage(x, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
            translation_interval(&s, x, &lo, &hi);
            double e0 = 0.0, e1 = 0.0;
            if (hi > lo) e1 = (hi * hi - lo * lo) / 2.0, e0 = (hi - lo) - e1;
            if (fabs(i0 - e0) > 1e-12 || fabs(i1 - e1) > 1e-12) fails++;
        }
    }
    CHECK(fails == 0);
}

/* P_a = P_b: T is [0, 1] or empty, exactly; a scaling about a point inside P_a keeps that
 * point inside every P(t); points beyond the bounding box are never covered. */
static void test_exact_cases(void)
{
    int fails = 0;
    for (int r = 0; r < 60; r++) {
        sweep_case s;
        make_affine(&s, rng_int(3, 12), KIND_STILL);
        if (r % 2) add_repeats(&s, 2);
        for (int k = 0; k < 10; k++) {
            double x[2], i0, i1;
            pick_point(&s, 0, x);
            sweep_coverage(x, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
            double want = sweep_point_in_polygon(x, CONST2(s.a), s.n) ? 0.5 : 0.0;
            if (fabs(i0 - want) > 1e-15 || fabs(i1 - want) > 1e-15) fails++;
        }
        /* scaling of the same polygon about its vertex mean, which is inside */
        double c[2] = {0, 0}, lo[2], hi[2], i0, i1;
        for (int i = 0; i < s.n; i++) c[0] += s.a[i][0] / s.n, c[1] += s.a[i][1] / s.n;
        double k = rng_uniform(0.05, 4.0);
        for (int i = 0; i < s.n; i++)
            for (int j = 0; j < 2; j++) s.b[i][j] = c[j] + k * (s.a[i][j] - c[j]);
        sweep_coverage(c, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
        if (fabs(i0 - 0.5) > 1e-15 || fabs(i1 - 0.5) > 1e-15) fails++;
        bbox(&s, lo, hi);
        double out[2] = {hi[0] + 1e-3, c[1]};
        sweep_coverage(out, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
        if (i0 != 0.0 || i1 != 0.0) fails++;
    }
    CHECK(fails == 0);
}

/* Trapezoid-rule area (a different formula from the shoelace of the code under test). */
static double trapezoid_area(const double (*p)[2], int n)
{
    double a = 0.0;
    for (int i = 0; i < n; i++) {
        const double *u = p[i], *v = p[(i + 1) % n];
        a -= (v[0] - u[0]) * (v[1] + u[1]);
    }
    return 0.5 * a;
}

static void test_area_quadratic(void)
{
    int fails = 0;
    for (int r = 0; r < 300; r++) {
        sweep_case s;
        if (r % 3 == 2) { /* any vertices at all: the area formula needs no convexity */
            s.n = rng_int(1, SWEEP_MAX_VERTICES);
            for (int i = 0; i < s.n; i++)
                for (int c = 0; c < 2; c++) {
                    s.a[i][c] = rng_uniform(-3, 3);
                    s.b[i][c] = rng_uniform(-3, 3);
                }
        } else {
            make_case(&s, (sweep_kind)(r % KIND_COUNT));
        }
        double coef[3], p[SWEEP_MAX_VERTICES][2];
        sweep_area_quadratic(CONST2(s.a), CONST2(s.b), s.n, coef);
        for (int k = 0; k < 5; k++) {
            double t = k == 0 ? 0.0 : k == 1 ? 1.0 : rng_uniform(0, 1);
            blend(&s, t, p);
            double want = trapezoid_area(CONST2(p), s.n), got = coef[0] + t * (coef[1] + t * coef[2]);
            if (fabs(got - want) > 1e-12 * s.n * 9.0) fails++;
        }
    }
    CHECK(fails == 0);
    double none[3];
    sweep_area_quadratic(NULL, NULL, 0, none);
    CHECK(none[0] == 0.0 && none[1] == 0.0 && none[2] == 0.0);
}

/* sweep_orientation against the area of P(t) itself (trapezoid_area, not the quadratic) at
 * 2049 values of t: ±1 only where every area has that sign (to rounding), 0 only where the
 * area comes near zero inside (0, 1). Flips through a line focus give 0; translations keep
 * their orientation, either way round. */
static void test_orientation(void)
{
    int wrong = 0, flips = 0, kept[2] = {0, 0}, translations = 0;
    for (int r = 0; r < 900; r++) {
        sweep_kind kind = (sweep_kind)(r % KIND_COUNT);
        sweep_case s;
        make_case(&s, kind);
        double coef[3], p[SWEEP_MAX_VERTICES][2], lo = INFINITY, hi = -INFINITY, least = INFINITY;
        sweep_area_quadratic(CONST2(s.a), CONST2(s.b), s.n, coef);
        int o = sweep_orientation(coef);
        for (int k = 0; k <= 2048; k++) {
            double t = k / 2048.0;
            blend(&s, t, p);
            double a = trapezoid_area(CONST2(p), s.n);
            lo = fmin(lo, a), hi = fmax(hi, a);
            if (k > 0 && k < 2048)
                least = fmin(least, fabs(a));
        }
        double size = fmax(fabs(lo), fabs(hi)), tol = 1e-9 * size;
        if ((o == 1 && lo < -tol) || (o == -1 && hi > tol) || (o == 0 && least > 1e-3 * size))
            wrong++;
        flips += kind == KIND_FLIP && o == 0;
        if (o != 0)
            kept[o > 0]++;
        translations += kind == KIND_TRANSLATE && o == 0;
    }
    printf("orientation: %d flips of 100 flip cases, %d kept CCW, %d kept CW, %d wrong\n", flips,
           kept[1], kept[0], wrong);
    CHECK(wrong == 0);
    CHECK(flips > 50);
    CHECK(kept[0] > 0 && kept[1] > 0);
    CHECK(translations == 0);
    CHECK(sweep_orientation((const double[3]){0.0, 0.0, 0.0}) == 0);
    CHECK(sweep_orientation((const double[3]){NAN, 1.0, 0.0}) == 0);
    CHECK(sweep_orientation((const double[3]){INFINITY, 1.0, 0.0}) == 0);
    CHECK(sweep_orientation((const double[3]){1.0, -4.0, 4.0}) == 0); /* touches 0 at t = 1/2 */
    CHECK(sweep_orientation((const double[3]){-2.0, 1.0, 0.0}) == -1); /* reaches 0 at t = 1 */
}

/* Simpson's rule for ∫ w(t) |area(P(t))| dt with w = 1 − t or t. |A| has kinks at its roots,
 * so the error is O(h²) there: 1e-8 relative with 2e4 intervals. */
static void simpson_moments(const sweep_case *s, double m[2])
{
    const int steps = 20000;
    double p[SWEEP_MAX_VERTICES][2];
    m[0] = m[1] = 0.0;
    for (int k = 0; k <= steps; k++) {
        double t = (double)k / steps, w = (k == 0 || k == steps) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        blend(s, t, p);
        double a = fabs(trapezoid_area(CONST2(p), s->n));
        m[0] += w * (1.0 - t) * a;
        m[1] += w * t * a;
    }
    m[0] /= 3.0 * steps;
    m[1] /= 3.0 * steps;
}

static void test_weights(void)
{
    int fails = 0;
    for (int r = 0; r < 90; r++) {
        sweep_case s;
        make_case(&s, (sweep_kind)(r % KIND_COUNT));
        double coef[3], wa, wb, m[2], phi_a = rng_uniform(0.1, 3), phi_b = rng_uniform(0.1, 3);
        sweep_area_quadratic(CONST2(s.a), CONST2(s.b), s.n, coef);
        double ext = sweep_extent(CONST2(s.a), CONST2(s.b), s.n);
        int singular = sweep_weights_scaled(phi_a, phi_b, coef, ext, &wa, &wb);
        simpson_moments(&s, m);
        if (singular != 0 || fabs(wa * m[0] - phi_a / 2) > 1e-6 * phi_a ||
            fabs(wb * m[1] - phi_b / 2) > 1e-6 * phi_b) {
            fails++;
            fprintf(stderr, "weights %s: singular %d, %g vs %g, %g vs %g\n", kind_names[r % KIND_COUNT],
                    singular, wa * m[0], phi_a / 2, wb * m[1], phi_b / 2);
        }
    }
    CHECK(fails == 0);
}

/* Energy on the plane: ∫∫ (ω_a i0 + ω_b i1) dx over a midpoint grid = Φ_a/2 + Φ_b/2. */
static double grid_energy(const sweep_case *s, double wa, double wb, int g)
{
    double lo[2], hi[2], sum = 0.0;
    bbox(s, lo, hi);
    double hx = (hi[0] - lo[0]) / g, hy = (hi[1] - lo[1]) / g;
    for (int iy = 0; iy < g; iy++)
        for (int ix = 0; ix < g; ix++) {
            double x[2] = {lo[0] + (ix + 0.5) * hx, lo[1] + (iy + 0.5) * hy}, i0, i1;
            sweep_coverage(x, CONST2(s->a), CONST2(s->b), s->n, &i0, &i1);
            sum += wa * i0 + wb * i1;
        }
    return sum * hx * hy;
}

static void test_energy(void)
{
    static const sweep_kind kinds[] = {KIND_TRANSLATE, KIND_ROTATE, KIND_SCALE, KIND_POINT,
                                       KIND_FLIP, KIND_AFFINE, KIND_MINKOWSKI, KIND_MINKOWSKI};
    for (size_t r = 0; r < sizeof kinds / sizeof kinds[0]; r++) {
        sweep_case s;
        make_case(&s, kinds[r]);
        double coef[3], wa, wb, phi_a = r == 7 ? 0.0 : 1.3, phi_b = 0.7; /* r = 7: black end */
        sweep_area_quadratic(CONST2(s.a), CONST2(s.b), s.n, coef);
        CHECK(sweep_weights(phi_a, phi_b, coef, &wa, &wb) == 0);
        double e = grid_energy(&s, wa, wb, 500);
        printf("energy %-9s n=%2d: grid %.6f, exact %.6f\n", kind_names[kinds[r]], s.n, e,
               (phi_a + phi_b) / 2);
        CHECK_REL(e, (phi_a + phi_b) / 2, 1e-3);
    }
}

/* The black end of a matched pair (sweep_black_end) deposits its sample's half flux exactly:
 * over random pairs, and over a pair from the brilliant in rutile (--material rutile), whose
 * edges turn so much between the two samples that the vertex-by-vertex extrapolation crosses
 * itself and its sweep deposits a tenth of what it should. */
static double black_end_energy(const double (*black)[2], const double (*near)[2], int n, int g)
{
    sweep_case e = {.n = n};
    memcpy(e.a, black, sizeof(double) * 2 * (size_t)n);
    memcpy(e.b, near, sizeof(double) * 2 * (size_t)n);
    double coef[3], wa, wb;
    sweep_area_quadratic(CONST2(e.a), CONST2(e.b), n, coef);
    if (sweep_weights(0.0, 1.0, coef, &wa, &wb) != 0) return NAN;
    return grid_energy(&e, wa, wb, g);
}

static void test_black_end(void)
{
    int kept = 0, moved = 0, fails = 0;
    static const sweep_kind kinds[] = {KIND_TRANSLATE, KIND_ROTATE, KIND_SCALE, KIND_AFFINE,
                                       KIND_MINKOWSKI};
    for (int r = 0; r < 20; r++) {
        sweep_case s;
        make_case(&s, kinds[r % 5]);
        double out[SWEEP_MAX_VERTICES][2];
        int vertexwise = sweep_black_end(CONST2(s.b), CONST2(s.a), s.n, out);
        if (vertexwise)
            for (int i = 0; i < s.n; i++)
                CHECK(out[i][0] == 2.0 * s.b[i][0] - s.a[i][0] &&
                      out[i][1] == 2.0 * s.b[i][1] - s.a[i][1]);
        kept += vertexwise, moved += !vertexwise;
        double e = black_end_energy(CONST2(out), CONST2(s.b), s.n, 400);
        if (isnan(e)) continue;
        if (fabs(e - 0.5) > 1e-3) {
            fails++;
            fprintf(stderr, "black end %s: energy %.6f of 0.5\n", kind_names[kinds[r % 5]], e);
        }
    }
    static const double near[6][2] = {
        {0.053797655227796212, 0.01574828904858451}, {0.052834477903204502, 0.015450652340343971},
        {0.052362672536168553, 0.015245597839944581}, {0.05318052022347447, 0.015394411302546714},
        {0.05318052022347447, 0.015394411302546714}, {0.053797655227796212, 0.01574828904858451}};
    static const double far[6][2] = {
        {0.031608274684279139, 0.0081861379181832981}, {0.031247365290147031, 0.008080985222320515},
        {0.030483041105253402, 0.0077077943382437928}, {0.030483041105253402, 0.0077077943382437928},
        {0.031057856949055086, 0.0077995120082751841}, {0.031608274684279139, 0.0081861379181832981}};
    double naive[6][2], out[6][2];
    for (int i = 0; i < 6; i++)
        for (int c = 0; c < 2; c++) naive[i][c] = 2.0 * near[i][c] - far[i][c];
    CHECK(sweep_extrapolation_convex(near, far, 6) == 0);
    CHECK(sweep_black_end(near, far, 6, out) == 0);
    /* a long, thin sweep: a fine grid */
    double e_naive = black_end_energy(CONST2(naive), near, 6, 2000);
    double e = black_end_energy(CONST2(out), near, 6, 2000);
    printf("black ends: %d extrapolated, %d moved; rutile pair: %.4f of 0.5 extrapolated, %.6f "
           "moved\n", kept, moved, e_naive, e);
    CHECK(fails == 0);
    CHECK(kept > 0);
    CHECK(e_naive < 0.4);
    CHECK_NEAR(e, 0.5, 1e-3);
}

/* Discrete mode: a flat polygon of irradiance Φ / A deposits Φ. */
static void test_discrete_flat(void)
{
    sweep_case s;
    make_affine(&s, 7, KIND_STILL);
    double area = fabs(sweep_polygon_area(CONST2(s.a), s.n)), lo[2], hi[2], sum = 0.0;
    const int g = 1000;
    CHECK_REL(area, fabs(trapezoid_area(CONST2(s.a), s.n)), 1e-12);
    bbox(&s, lo, hi);
    double hx = (hi[0] - lo[0]) / g, hy = (hi[1] - lo[1]) / g;
    for (int iy = 0; iy < g; iy++)
        for (int ix = 0; ix < g; ix++) {
            double x[2] = {lo[0] + (ix + 0.5) * hx, lo[1] + (iy + 0.5) * hy};
            sum += sweep_point_in_polygon(x, CONST2(s.a), s.n) * 2.5 / area;
        }
    CHECK_REL(sum * hx * hy, 2.5, 1e-3);
}

static void test_hull(void)
{
    int fails = 0;
    for (int r = 0; r < 200; r++) {
        sweep_case s;
        make_case(&s, (sweep_kind)(r % KIND_COUNT));
        double h[2 * SWEEP_MAX_VERTICES][2], p[SWEEP_MAX_VERTICES][2];
        int m = sweep_hull(CONST2(s.a), CONST2(s.b), s.n, h);
        double tol = 1e-12 * (1.0 + sweep_extent(CONST2(s.a), CONST2(s.b), s.n));
        if (m < 3 || m > 2 * s.n) { fails++; continue; }
        /* Convex and CCW: no turn to the right beyond rounding (repeated vertices moved by
         * an ulp can leave three hull points that are collinear in float). */
        for (int i = 0; i < m; i++) {
            const double *u = h[i], *v = h[(i + 1) % m], *w = h[(i + 2) % m];
            double turn = (v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0]);
            if (turn < -1e-12 * hypot(v[0] - u[0], v[1] - u[1]) * hypot(w[0] - u[0], w[1] - u[1]))
                fails++;
        }
        for (int k = 0; k <= 64; k++) { /* every P(t) lies inside */
            blend(&s, k / 64.0, p);
            for (int v = 0; v < s.n; v++)
                for (int i = 0; i < m; i++) {
                    const double *u = h[i], *w = h[(i + 1) % m];
                    double len = hypot(w[0] - u[0], w[1] - u[1]);
                    double e = (w[0] - u[0]) * (p[v][1] - u[1]) - (w[1] - u[1]) * (p[v][0] - u[0]);
                    if (e < -tol * len) fails++;
                }
        }
        double ha = sweep_polygon_area(CONST2(h), m);
        if (ha < fabs(sweep_polygon_area(CONST2(s.a), s.n)) - 1e-12 ||
            ha < fabs(sweep_polygon_area(CONST2(s.b), s.n)) - 1e-12)
            fails++;
    }
    CHECK(fails == 0);
    double one[3][2] = {{1.5, 1.5}, {1.5, 1.5}, {1.5, 1.5}}, h[6][2];
    double line[3][2] = {{0, 0}, {1, 1}, {2, 2}};
    CHECK(sweep_hull(CONST2(one), CONST2(one), 3, h) == 1);
    CHECK(sweep_hull(CONST2(line), CONST2(one), 3, h) == 2);
    CHECK(sweep_hull(CONST2(line), CONST2(line), 0, h) == 0);
}

/* Area of the rectangle along direction angle a that holds polygon h (the brute-force
 * reference for sweep_hull_rectangle). */
static double rectangle_area_at(const double (*h)[2], int m, double a)
{
    double c = cos(a), s = sin(a), lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int k = 0; k < m; k++) {
        double u = h[k][0] * c + h[k][1] * s, w = h[k][1] * c - h[k][0] * s;
        lo[0] = fmin(lo[0], u), hi[0] = fmax(hi[0], u);
        lo[1] = fmin(lo[1], w), hi[1] = fmax(hi[1], w);
    }
    return (hi[0] - lo[0]) * (hi[1] - lo[1]);
}

/* The rectangle holds the hull, is a rectangle (CCW, right angles), is no larger than twice the
 * hull nor than the best of 3600 sampled directions, and no smaller than the hull. */
static void test_hull_rectangle(void)
{
    int fails = 0, tried = 0;
    for (int r = 0; r < 300; r++) {
        sweep_case s;
        make_case(&s, (sweep_kind)(r % KIND_COUNT));
        double h[2 * SWEEP_MAX_VERTICES][2], q[4][2];
        int m = sweep_hull(CONST2(s.a), CONST2(s.b), s.n, h);
        if (m < 3) continue;
        tried++;
        if (sweep_hull_rectangle(CONST2(h), m, q) != 4) { fails++; continue; }
        double ext = sweep_extent(CONST2(s.a), CONST2(s.b), s.n), tol = 1e-12 * (1.0 + ext);
        for (int c = 0; c < 4; c++) {
            const double *u = q[c], *v = q[(c + 1) % 4], *w = q[(c + 2) % 4];
            double ex = v[0] - u[0], ey = v[1] - u[1], fx = w[0] - v[0], fy = w[1] - v[1];
            double len = hypot(ex, ey);
            if (fabs(ex * fx + ey * fy) > tol * (len + hypot(fx, fy)) || ex * fy - ey * fx < 0.0)
                fails++; /* a right angle, turning left */
            for (int k = 0; k < m; k++)
                if (ex * (h[k][1] - u[1]) - ey * (h[k][0] - u[0]) < -tol * len) fails++;
        }
        double area = sweep_polygon_area(CONST2(q), 4), hull = sweep_polygon_area(CONST2(h), m);
        double sampled = INFINITY;
        for (int k = 0; k < 3600; k++)
            sampled = fmin(sampled, rectangle_area_at(CONST2(h), m, PI * k / 7200.0));
        double slack = 1e-9 * (area + ext * ext);
        if (area < hull - slack || area > 2.0 * hull + slack || area > sampled + slack) fails++;
    }
    CHECK(tried > 200);
    CHECK(fails == 0);
    /* a square's rectangle is itself; a thin diagonal strip's is 1.005 times the strip (its
     * axis-aligned box is 101 times) */
    double sq[4][2] = {{0, 0}, {2, 0}, {2, 2}, {0, 2}}, q[4][2];
    CHECK(sweep_hull_rectangle(CONST2(sq), 4, q) == 4);
    CHECK_NEAR(sweep_polygon_area(CONST2(q), 4), 4.0, 1e-12);
    double strip[4][2] = {{0, 0}, {0.1, 0}, {10.1, 10}, {10, 10}};
    CHECK(sweep_hull_rectangle(CONST2(strip), 4, q) == 4);
    CHECK_NEAR(sweep_polygon_area(CONST2(q), 4), 1.0 + 0.1 * 0.1 / 2.0, 1e-12);
    /* nothing to align with, or not finite: not written */
    double pt[3][2] = {{1, 1}, {1, 1}, {1, 1}}, bad[3][2] = {{0, 0}, {1, 0}, {NAN, 1}};
    CHECK(sweep_hull_rectangle(CONST2(pt), 3, q) == 0);
    CHECK(sweep_hull_rectangle(CONST2(bad), 3, q) == 0);
    CHECK(sweep_hull_rectangle(CONST2(sq), 0, q) == 0);
}

/* Area → 0 everywhere: flagged, ω = 0, never NaN; zero flux is never flagged. The segment's
 * points are not dyadic, so its area coefficients are rounding noise, not exact zeros. */
static void test_singular(void)
{
    static const double along[4] = {0.0, 1.3, 2.7, 1.1};
    double seg_a[4][2], seg_b[4][2], coef[3], wa, wb, i0, i1;
    for (int i = 0; i < 4; i++) {
        seg_a[i][0] = 0.37 + 0.1 * along[i], seg_a[i][1] = -0.21 + 0.3 * along[i];
        seg_b[i][0] = seg_a[i][0] - 0.3, seg_b[i][1] = seg_a[i][1] + 0.9;
    }
    sweep_area_quadratic(CONST2(seg_a), CONST2(seg_b), 4, coef);
    double ext = sweep_extent(CONST2(seg_a), CONST2(seg_b), 4);
    CHECK(fabs(coef[0]) + fabs(coef[1]) + fabs(coef[2]) < 1e-15);
    CHECK(sweep_weights_scaled(1, 1, coef, ext, &wa, &wb) == (SWEEP_SINGULAR_A | SWEEP_SINGULAR_B));
    CHECK(wa == 0.0 && wb == 0.0);
    CHECK(sweep_weights_scaled(0, 0, coef, ext, &wa, &wb) == 0);
    double zero[3] = {0, 0, 0}, nan3[3] = {NAN, 0, 0}, noise[3] = {1e-30, 0, 0};
    CHECK(sweep_weights(1, 0, zero, &wa, &wb) == SWEEP_SINGULAR_A && wa == 0.0);
    CHECK(sweep_weights(1, 1, nan3, &wa, &wb) == (SWEEP_SINGULAR_A | SWEEP_SINGULAR_B));
    CHECK(sweep_weights_scaled(1, 1, noise, 1.0, &wa, &wb) == (SWEEP_SINGULAR_A | SWEEP_SINGULAR_B));
    CHECK(sweep_weights(1, 1, noise, &wa, &wb) == 0); /* unscaled: only <= 0 is singular */
    /* a segment swept sideways covers each point at one instant only */
    double x[2] = {0.2, 0.5}, h[8][2];
    sweep_coverage(x, CONST2(seg_a), CONST2(seg_b), 4, &i0, &i1);
    CHECK(i0 <= 1e-12 && i1 <= 1e-12); /* rounding may leave an ulp-wide piece of T */
    int m = sweep_hull(CONST2(seg_a), CONST2(seg_b), 4, h);
    /* the fallback region: the parallelogram of (0.27, 0.81) and (−0.3, 0.9) */
    CHECK_NEAR(sweep_polygon_area(CONST2(h), m), 0.27 * 0.9 + 0.81 * 0.3, 1e-12);
    /* polygons of every vertex in one point, and too few vertices */
    double pt[5][2] = {{1, 1}, {1, 1}, {1, 1}, {1, 1}, {1, 1}}, xp[2] = {1, 1};
    sweep_coverage(xp, CONST2(pt), CONST2(pt), 5, &i0, &i1);
    CHECK(i0 == 0.0 && i1 == 0.0);
    sweep_coverage(xp, CONST2(seg_a), CONST2(seg_b), 2, &i0, &i1);
    CHECK(i0 == 0.0 && i1 == 0.0);
}

/* Results do not depend on where the sweep lies or on its size; bad numbers stay finite. */
static void test_robust(void)
{
    int fails = 0;
    for (int r = 0; r < 60; r++) {
        sweep_case s, f;
        make_case(&s, (sweep_kind)(r % KIND_COUNT));
        double off[2] = {rng_uniform(-1e4, 1e4), rng_uniform(-1e4, 1e4)}, scale = r % 2 ? 1e-4 : 1e4;
        f.n = s.n;
        for (int i = 0; i < s.n; i++)
            for (int c = 0; c < 2; c++) {
                f.a[i][c] = off[c] + scale * s.a[i][c];
                f.b[i][c] = off[c] + scale * s.b[i][c];
            }
        for (int k = 0; k < 5; k++) {
            double x[2], fx[2], i0, i1, j0, j1;
            pick_point(&s, k, x);
            fx[0] = off[0] + scale * x[0], fx[1] = off[1] + scale * x[1];
            sweep_coverage(x, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
            sweep_coverage(fx, CONST2(f.a), CONST2(f.b), f.n, &j0, &j1);
            /* the input itself carries |off| · 1e-16 / scale of relative position error */
            if (fabs(i0 - j0) > 1e-6 || fabs(i1 - j1) > 1e-6) fails++;
        }
    }
    CHECK(fails == 0);
    sweep_case s;
    make_affine(&s, 6, KIND_ROTATE);
    double x[2] = {0.1, 0.1}, nx[2] = {NAN, 0.0}, i0, i1;
    sweep_coverage(nx, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
    CHECK(i0 == 0.0 && i1 == 0.0);
    s.b[2][0] = NAN;
    sweep_coverage(x, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
    CHECK(isfinite(i0) && isfinite(i1));
    s.b[2][0] = INFINITY;
    sweep_coverage(x, CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
    CHECK(i0 == 0.0 && i1 == 0.0);
}

/* e_i(t) = cross(V_{i+1}(t) − V_i(t), x − V_i(t)), straight from the vertices. */
static double edge_at(const sweep_case *s, int i, const double x[2], double t)
{
    int j = (i + 1) % s->n;
    double vi[2], vj[2];
    for (int c = 0; c < 2; c++) {
        vi[c] = (1 - t) * s->a[i][c] + t * s->b[i][c];
        vj[c] = (1 - t) * s->a[j][c] + t * s->b[j][c];
    }
    return (vj[0] - vi[0]) * (x[1] - vi[1]) - (vj[1] - vi[1]) * (x[0] - vi[0]);
}

/* The most edges that are, for one sign, of that sign at t = 0 and t = 1 but not somewhere
 * between: each is a hole in the t-interval that orientation allows. */
static int count_holes(const sweep_case *s, const double x[2])
{
    int most = 0;
    for (int sign = -1; sign <= 1; sign += 2) {
        int holes = 0;
        for (int i = 0; i < s->n; i++) {
            if (!(sign * edge_at(s, i, x, 0.0) > 0 && sign * edge_at(s, i, x, 1.0) > 0)) continue;
            for (int k = 1; k < 1000; k++)
                if (sign * edge_at(s, i, x, k / 1000.0) < 0) {
                    holes++;
                    break;
                }
        }
        most = holes > most ? holes : most;
    }
    return most;
}

/* The one-pass coverage against the general walk over all roots (they differ only where an
 * edge function is exactly 0), on every random case; and both against the brute force on a
 * square whose vertices each move to the next corner, so that P(t) turns by 90° through a
 * smaller diamond: near its corners x is left behind by two edges at once — two holes, the
 * case the one-pass form hands to the walk. */
static void test_one_pass(void)
{
    double worst = 0.0;
    for (int kind = 0; kind < KIND_COUNT; kind++)
        for (int r = 0; r < 24; r++) {
            sweep_case s;
            make_case(&s, (sweep_kind)kind);
            sweep_edge edges[SWEEP_MAX_VERTICES];
            sweep_edges_build(CONST2(s.a), CONST2(s.b), s.n,
                              sweep_tolerance(CONST2(s.a), CONST2(s.b), s.n), edges);
            for (int k = 0; k < 20; k++) {
                double x[2], e0, e1, p0, p1;
                pick_point(&s, k, x);
                sweep_coverage_edges(x, edges, s.n, &e0, &e1);
                sweep_coverage_pieces(x, edges, s.n, &p0, &p1);
                worst = fmax(worst, fmax(fabs(e0 - p0), fabs(e1 - p1)));
            }
        }
    printf("one pass vs walk over all roots: worst |Δ| %.2e\n", worst);
    CHECK(worst <= 1e-12);

    sweep_case sq = {.n = 4};
    const double corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int i = 0; i < 4; i++)
        for (int c = 0; c < 2; c++) {
            sq.a[i][c] = corner[i][c];
            sq.b[i][c] = corner[(i + 1) % 4][c];
        }
    int two_holes = 0, fails = 0;
    for (int gy = 0; gy < 25; gy++)
        for (int gx = 0; gx < 25; gx++) {
            double x[2] = {-0.99 + 1.98 * gx / 24.0 + 1e-3, -0.99 + 1.98 * gy / 24.0 + 2e-3};
            double i0, i1, b0, b1;
            two_holes += count_holes(&sq, x) >= 2;
            sweep_coverage(x, CONST2(sq.a), CONST2(sq.b), sq.n, &i0, &i1);
            sweep_coverage_brute(x, CONST2(sq.a), CONST2(sq.b), sq.n, BRUTE_STEPS, &b0, &b1);
            if (!near_cover(i0, b0) || !near_cover(i1, b1)) fails++;
        }
    printf("turning square: %d of 625 points with two holes\n", two_holes);
    CHECK(two_holes > 20);
    CHECK(fails == 0);
}

/* The GLSL twin must use the same vertex bound. */
static void test_glsl_constants(const char *shader_dir)
{
    char path[1024], line[256];
    int found = 0;
    snprintf(path, sizeof path, "%s/sweep.glsl", shader_dir);
    FILE *f = fopen(path, "r");
    CHECK(f != NULL);
    if (!f) return;
    while (fgets(line, sizeof line, f)) {
        int v;
        if (sscanf(line, "#define SWEEP_MAX_VERTICES %d", &v) == 1) {
            found |= 1;
            CHECK(v == SWEEP_MAX_VERTICES);
        }
    }
    fclose(f);
    CHECK(found == 1);
}

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e9 + ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median over 31 rounds of the mean time of 2000 calls, for a scaling and shifting sweep (the
 * usual step between neighbouring wavelengths), points spread over its bounding box. */
static void bench(void)
{
    static const int ns[] = {4, 8, 16};
    for (size_t q = 0; q < 3; q++) {
        sweep_case s;
        double times[31], sink = 0.0, pts[2000][2], lo[2], hi[2];
        make_affine(&s, ns[q], KIND_SCALE);
        bbox(&s, lo, hi);
        for (int k = 0; k < 2000; k++)
            for (int c = 0; c < 2; c++) pts[k][c] = rng_uniform(lo[c], hi[c]);
        for (int round = 0; round < 31; round++) {
            double t0 = now_ns();
            for (int k = 0; k < 2000; k++) {
                double i0, i1;
                sweep_coverage(pts[k], CONST2(s.a), CONST2(s.b), s.n, &i0, &i1);
                sink += i0 + i1;
            }
            times[round] = (now_ns() - t0) / 2000.0;
        }
        qsort(times, 31, sizeof times[0], cmp_double);
        printf("sweep_coverage n=%2d: %.0f ns per call (median) [%g]\n", ns[q], times[15], sink);
    }
}

/* Exact pixel coverage: the box areas of a polygon over a grid of pixels that covers it sum to
 * its area (to rounding), whatever its size against the pixels; a single box matches a
 * brute-force count of grid points inside both; either orientation gives the same. */
static void test_box_area(void)
{
    for (int k = 0; k < 200; k++) {
        double p[16][2], q[16][2];
        int m = rng_int(3, 16);
        make_convex(p, m, rng_uniform(-2, 2), rng_uniform(-2, 2), rng_uniform(0.01, 3.0));
        for (int i = 0; i < m; i++)
            q[i][0] = p[m - 1 - i][0], q[i][1] = p[m - 1 - i][1];
        double cell = rng_uniform(0.05, 1.0), sum = 0.0;
        for (int i = -80; i < 80; i++)
            for (int j = -80; j < 80; j++) {
                double lo[2] = {i * cell, j * cell}, hi[2] = {lo[0] + cell, lo[1] + cell};
                sum += sweep_polygon_box_area(CONST2(p), m, lo, hi);
            }
        double area = fabs(sweep_polygon_area(CONST2(p), m));
        /* The shares of an upper and a lower edge over one box cancel to the box's part, so
         * the sum of thousands of them keeps ~1e-12 of the area, not ~1e-16. */
        if (80 * cell > 5.5)
            CHECK_REL(sum, area, 1e-11);
        double lo[2] = {rng_uniform(-3, 1), rng_uniform(-3, 1)};
        double hi[2] = {lo[0] + rng_uniform(0.1, 3), lo[1] + rng_uniform(0.1, 3)};
        double exact = sweep_polygon_box_area(CONST2(p), m, lo, hi);
        CHECK_NEAR(sweep_polygon_box_area(CONST2(q), m, lo, hi), exact, 1e-13);
        long inside = 0, steps = 400;
        for (long a = 0; a < steps; a++)
            for (long b = 0; b < steps; b++) {
                double x[2] = {lo[0] + (a + 0.5) * (hi[0] - lo[0]) / steps,
                               lo[1] + (b + 0.5) * (hi[1] - lo[1]) / steps};
                inside += sweep_point_in_polygon(x, CONST2(p), m);
            }
        double box = (hi[0] - lo[0]) * (hi[1] - lo[1]);
        /* grid counting errs by about one cell row along the polygon's boundary */
        CHECK_NEAR(exact, box * inside / (double)(steps * steps), 2e-2 * box);
    }
}

int main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "--bench") == 0) {
        bench();
        return 0;
    }
    test_area_quadratic();
    test_orientation();
    test_coverage_brute();
    test_one_pass();
    test_split_brute();
    test_merged_records();
    test_noisy_repeats();
    test_translation_exact();
    test_exact_cases();
    test_weights();
    test_energy();
    test_black_end();
    test_discrete_flat();
    test_hull();
    test_hull_rectangle();
    test_singular();
    test_robust();
    test_box_area();
    test_glsl_constants(argc > 1 ? argv[1] : "shaders");
    return check_finish();
}
