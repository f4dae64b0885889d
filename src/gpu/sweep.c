/* The sweep integral in double precision: the C twin of shaders/sweep.glsl. Keep the two
 * line-for-line parallel (same helpers, same order); the GLSL differs only in types, in the
 * vertex loads (SWEEP_VERTEX_A/B) and in its float tolerances. */
#include "gpu/sweep.h"

#include "common/blend_convex.h"

#include <math.h>

static double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }
/* GLSL's max/min; unlike fmax/fmin a NaN operand on the right comes through, and they inline. */
static double max2(double a, double b) { return a > b ? a : b; }
static double min2(double a, double b) { return a < b ? a : b; }
static double absmax2(double x, double y) { return max2(fabs(x), fabs(y)); }

void sweep_area_quadratic(const double (*pa)[2], const double (*pb)[2], int n, double coef[3])
{
    /* A(t) is translation invariant, so take the moving vertex V_0(t) as origin: vertex i is
     * p_i + t g_i with p_i = a_i − a_0 and g_i = (b_i − b_0) − p_i. Shoelace of a linear blend:
     * cross(p_i + t g_i, p_j + t g_j) = cross(p_i, p_j) + t (cross(p_i, g_j) + cross(g_i, p_j))
     * + t² cross(g_i, g_j). Small numbers only, so float on the GPU keeps its digits. */
    coef[0] = coef[1] = coef[2] = 0.0;
    if (n < 1 || n > SWEEP_MAX_VERTICES) return;
    for (int i = 0; i < n; i++) {
        int j = i + 1 < n ? i + 1 : 0;
        double pix = pa[i][0] - pa[0][0], piy = pa[i][1] - pa[0][1];
        double pjx = pa[j][0] - pa[0][0], pjy = pa[j][1] - pa[0][1];
        double gix = (pb[i][0] - pb[0][0]) - pix, giy = (pb[i][1] - pb[0][1]) - piy;
        double gjx = (pb[j][0] - pb[0][0]) - pjx, gjy = (pb[j][1] - pb[0][1]) - pjy;
        coef[0] += cross2(pix, piy, pjx, pjy);
        coef[1] += cross2(pix, piy, gjx, gjy) + cross2(gix, giy, pjx, pjy);
        coef[2] += cross2(gix, giy, gjx, gjy);
    }
    coef[0] *= 0.5;
    coef[1] *= 0.5;
    coef[2] *= 0.5;
}

double sweep_extent(const double (*pa)[2], const double (*pb)[2], int n)
{
    double e = 0.0;
    if (n < 1 || n > SWEEP_MAX_VERTICES) return 0.0;
    for (int i = 1; i < n; i++) {
        e = max2(e, absmax2(pa[i][0] - pa[0][0], pa[i][1] - pa[0][1]));
        e = max2(e, absmax2(pb[i][0] - pb[0][0], pb[i][1] - pb[0][1]));
    }
    return e;
}

/* The roots of c0 + c1 t + c2 t² that can lie in (0, 1), in r[0..1]; 2 marks none.
 * Stable form (Numerical Recipes §5.6): q = −(c1 + sign(c1) √disc) / 2, roots q / c2 and
 * c0 / q. A root is formed only when its magnitude is below 1 (|q| < |c2|, |c0| < |q|), so
 * there is never a division by zero or an overflow, and the linear (c2 = 0) and constant
 * cases fall out of the same two lines: a tiny c2 just sends q / c2 out of range. */
static void sweep_roots(const double c[3], double r[2])
{
    r[0] = r[1] = 2.0;
    double disc = c[1] * c[1] - 4.0 * c[2] * c[0];
    if (disc < 0.0) return;
    double sgn = c[1] >= 0.0 ? 1.0 : -1.0;
    double q = -0.5 * (c[1] + sgn * sqrt(disc));
    if (fabs(q) < fabs(c[2])) r[0] = q / c[2];
    if (fabs(c[0]) < fabs(q)) r[1] = c[0] / q;
}

/* The smallest of the roots r in (after, 1), or 1 if there is none; after >= 0. */
static double sweep_root_after(const double r[2], double after)
{
    double next = 1.0;
    if (r[0] > after && r[0] < next) next = r[0];
    if (r[1] > after && r[1] < next) next = r[1];
    return next;
}

/* The smallest root of c0 + c1 t + c2 t² in (after, 1), or 1 if there is none. */
static double sweep_next_root(const double c[3], double after)
{
    double r[2];
    sweep_roots(c, r);
    return sweep_root_after(r, after);
}

double sweep_reach(const double (*pa)[2], const double (*pb)[2], int n)
{
    double e = 0.0;
    if (n < 1 || n > SWEEP_MAX_VERTICES) return 0.0;
    for (int i = 0; i < n; i++) {
        e = max2(e, absmax2(pa[i][0], pa[i][1]));
        e = max2(e, absmax2(pb[i][0], pb[i][1]));
    }
    return e;
}

/* Edge i's function at x is c0 + c1 t + c2 t². With E(t) = ea + t ed (the edge vector) and
 * W(t) = x − ai − t d (x − V_i(t)): cross(E, W) = cross(ea, x − ai) + t (cross(ed, x − ai)
 * − cross(ea, d)) − t² cross(ed, d), affine in x: c = k + x_x gx + x_y gy with
 * k = (−cross(ea, ai), −cross(ed, ai) − cross(ea, d), −cross(ed, d)), gx = (−ea_y, −ed_y, 0),
 * gy = (ea_x, ed_x, 0). All are divided by their largest term at the reach (only the sign and
 * roots matter; the scale keeps float from under- or overflowing). A degenerate edge (its
 * endpoints coincide in both P_a and P_b) is all zeros with live = 0: it constrains nothing. */
void sweep_edge_affine(const double (*pa)[2], const double (*pb)[2], int n, int i, double tol,
                       double reach, sweep_edge *e)
{
    *e = (sweep_edge){{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}, 0};
    int j = i + 1 < n ? i + 1 : 0;
    double eax = pa[j][0] - pa[i][0], eay = pa[j][1] - pa[i][1];
    double ebx = pb[j][0] - pb[i][0], eby = pb[j][1] - pb[i][1];
    if (max2(absmax2(eax, eay), absmax2(ebx, eby)) <= tol) return;
    double edx = ebx - eax, edy = eby - eay;
    double dx = pb[i][0] - pa[i][0], dy = pb[i][1] - pa[i][1];
    double k[3] = {-cross2(eax, eay, pa[i][0], pa[i][1]),
                   -cross2(edx, edy, pa[i][0], pa[i][1]) - cross2(eax, eay, dx, dy),
                   -cross2(edx, edy, dx, dy)};
    double g[4] = {-eay, -edy, eax, edx}; /* gx = (g0, g1), gy = (g2, g3) */
    double s = max2(fabs(k[0]), absmax2(k[1], k[2]));
    s = max2(s, reach * max2(absmax2(g[0], g[1]), absmax2(g[2], g[3])));
    double inv = s > 0.0 ? 1.0 / s : 1.0;
    for (int m = 0; m < 3; m++) e->k[m] = k[m] * inv;
    for (int m = 0; m < 4; m++) e->g[m] = g[m] * inv;
    e->live = 1;
}

void sweep_edge_at(const sweep_edge *e, const double x[2], double c[3])
{
    c[0] = e->k[0] + e->g[0] * x[0] + e->g[2] * x[1];
    c[1] = e->k[1] + e->g[1] * x[0] + e->g[3] * x[1];
    c[2] = e->k[2];
}

double sweep_tolerance(const double (*pa)[2], const double (*pb)[2], int n)
{
    return SWEEP_COINCIDENT_REL * sweep_extent(pa, pb, n);
}

/* One edge in one pass of sweep_coverage_pieces: its sign at mid, and its next root after t1. */
static void sweep_test_edge(const double c[3], const double r[2], double mid, double t1, int *pos,
                            int *neg, double *next)
{
    double e = (c[2] * mid + c[1]) * mid + c[0];
    *pos |= e > 0.0;
    *neg |= e < 0.0;
    *next = min2(*next, sweep_root_after(r, t1));
}

/* Adds ∫ dt and ∫ t dt over [u, v] to m[0] and m[1], and over [u, v] ∩ [½, 1] to m[2] and
 * m[3]: nothing where the interval is empty (or a bound is not a number), with no test. */
static void sweep_interval_split(double u, double v, double m[4])
{
    double len = max2(v - u, 0.0), w = max2(u, 0.5), late = max2(v - w, 0.0);
    m[0] += len;
    m[1] += 0.5 * len * (u + v);
    m[2] += late;
    m[3] += 0.5 * late * (w + v);
}

/* The split moments (m0, m1, m2, m3) folded into (i0, i1) = (m0 − m1, m1). */
static void sweep_fold(const double m[4], double *i0, double *i1)
{
    *i0 = m[0] - m[1];
    *i1 = m[1];
}

void sweep_coverage_pieces_split(const double x[2], const sweep_edge *edges, int n, double m[4])
{
    m[0] = m[1] = m[2] = m[3] = 0.0;
    if (n < 3 || n > SWEEP_MAX_VERTICES) return;
    /* Walk [0, 1] piece by piece: one pass over the edges tests the piece [t0, t1] at its
     * midpoint and finds the next breakpoint after t1 (the smallest edge root beyond it).
     * Breakpoints strictly increase, and there are at most 2n, so 2n + 2 passes suffice. */
    double t0 = 0.0, t1 = 0.0;
    for (int pass = 0; pass < 2 * n + 2; pass++) {
        double mid = 0.5 * (t0 + t1), next = 1.0;
        int pos = 0, neg = 0;
        for (int i = 0; i < n; i++) {
            if (!edges[i].live) continue;
            double c[3], r[2];
            sweep_edge_at(&edges[i], x, c);
            sweep_roots(c, r);
            sweep_test_edge(c, r, mid, t1, &pos, &neg, &next);
        }
        if (pos != neg && t1 > t0) sweep_interval_split(t0, t1, m);
        if (t1 >= 1.0) break;
        t0 = t1;
        t1 = next;
    }
}

void sweep_coverage_pieces(const double x[2], const sweep_edge *edges, int n, double *i0,
                           double *i1)
{
    double m[4];
    sweep_coverage_pieces_split(x, edges, n, m);
    sweep_fold(m, i0, i1);
}

/* The part of [0, 1] one edge allows for one orientation, given which of its pieces [0, r1],
 * [r1, r2], [r2, 1] have the wanted sign (a0, a1, a2): neighbouring allowed pieces join, so it
 * is one interval, narrowing [lo, hi], except when the two outer pieces are allowed and the
 * middle one is not: then [0, 1] with the hole (r1, r2), counted in *holes (the last kept). */
static void sweep_allow(int a0, int a1, int a2, double r1, double r2, double *lo, double *hi,
                        double hole[2], int *holes)
{
    if (a0 && !a1 && a2) {
        hole[0] = r1;
        hole[1] = r2;
        (*holes)++;
        return;
    }
    double l = a0 ? 0.0 : a1 ? r1 : a2 ? r2 : 1.0;
    double h = a2 ? 1.0 : a1 ? r2 : a0 ? r1 : 0.0;
    *lo = max2(*lo, l);
    *hi = min2(*hi, h);
}

/* sweep_interval_split of [lo, hi] less the hole (h0, h1): without one, hole is (2, 2), which
 * leaves [lo, hi] whole and the second piece empty. */
static void sweep_span_split(double lo, double hi, const double hole[2], double m[4])
{
    sweep_interval_split(lo, min2(hi, hole[0]), m);
    sweep_interval_split(max2(lo, hole[1]), hi, m);
}

/* Whether the edge's quadratic is > 0 on each of its three pieces: the sign just after 0 is
 * that of the first nonzero coefficient, and each root in (0, 1) changes it (a double root
 * twice). No evaluation at the pieces' midpoints: the roots already say where it changes. */
static void sweep_piece_signs(const double c[3], int in_u, int in_v, int pos[3])
{
    pos[0] = (c[0] != 0.0 ? c[0] : c[1] != 0.0 ? c[1] : c[2]) > 0.0;
    pos[1] = (in_u || in_v) != pos[0];
    pos[2] = in_u && in_v ? pos[0] : pos[1];
}

void sweep_coverage_edges_split(const double x[2], const sweep_edge *edges, int n, double m[4])
{
    m[0] = m[1] = m[2] = m[3] = 0.0;
    if (n < 3 || n > SWEEP_MAX_VERTICES || !isfinite(x[0]) || !isfinite(x[1])) return;
    /* T = T+ ∪ T−: the t where every live edge function is > 0 (CCW), or every one <= 0
     * (CW; the two meet only at roots). Each edge allows an interval of t per orientation, or
     * [0, 1] less one hole, so T± is an interval less its holes. */
    double lo_p = 0.0, hi_p = 1.0, lo_n = 0.0, hi_n = 1.0, hole_p[2] = {2.0, 2.0},
           hole_n[2] = {2.0, 2.0};
    int holes_p = 0, holes_n = 0, live = 0;
    /* No exit from the loop, as in the shader: a dead edge (all zeros) allows every t in both
     * orientations, and emptiness is tested after it. */
    for (int i = 0; i < n; i++) {
        int dead = !edges[i].live;
        live = live || !dead;
        double c[3], r[2];
        sweep_edge_at(&edges[i], x, c);
        sweep_roots(c, r);
        /* Its roots in (0, 1), in order; a missing one is 1, making its pieces empty. */
        int in_u = r[0] > 0.0 && r[0] < 1.0, in_v = r[1] > 0.0 && r[1] < 1.0;
        double u = in_u ? r[0] : 1.0, v = in_v ? r[1] : 1.0;
        double r1 = min2(u, v), r2 = max2(u, v);
        int pos[3];
        sweep_piece_signs(c, in_u, in_v, pos);
        sweep_allow(pos[0] || dead, pos[1] || dead, pos[2] || dead, r1, r2, &lo_p, &hi_p, hole_p,
                    &holes_p);
        sweep_allow(!pos[0] || dead, !pos[1] || dead, !pos[2] || dead, r1, r2, &lo_n, &hi_n,
                    hole_n, &holes_n);
    }
    if (!live || (!(hi_p > lo_p) && !(hi_n > lo_n))) return; /* x is in no P(t) */
    /* More than one hole in T+ or T− (rare: x near several edges of a turning polygon):
     * the general walk over all roots. */
    if (holes_p > 1 || holes_n > 1) {
        sweep_coverage_pieces_split(x, edges, n, m);
        return;
    }
    sweep_span_split(lo_p, hi_p, hole_p, m);
    sweep_span_split(lo_n, hi_n, hole_n, m);
}

void sweep_coverage_edges(const double x[2], const sweep_edge *edges, int n, double *i0,
                          double *i1)
{
    double m[4];
    sweep_coverage_edges_split(x, edges, n, m);
    sweep_fold(m, i0, i1);
}

void sweep_edges_build(const double (*pa)[2], const double (*pb)[2], int n, double tol,
                       sweep_edge *edges)
{
    if (n < 1 || n > SWEEP_MAX_VERTICES) return;
    double reach = sweep_reach(pa, pb, n);
    for (int i = 0; i < n; i++) sweep_edge_affine(pa, pb, n, i, tol, reach, &edges[i]);
}

void sweep_coverage_split_tol(const double x[2], const double (*pa)[2], const double (*pb)[2],
                              int n, double tol, double m[4])
{
    m[0] = m[1] = m[2] = m[3] = 0.0;
    if (n < 3 || n > SWEEP_MAX_VERTICES) return;
    if (!isfinite(tol)) return;
    sweep_edge edges[SWEEP_MAX_VERTICES];
    sweep_edges_build(pa, pb, n, tol, edges);
    sweep_coverage_edges_split(x, edges, n, m);
}

void sweep_coverage_tol(const double x[2], const double (*pa)[2], const double (*pb)[2], int n,
                        double tol, double *i0, double *i1)
{
    double m[4];
    sweep_coverage_split_tol(x, pa, pb, n, tol, m);
    sweep_fold(m, i0, i1);
}

void sweep_coverage_split(const double x[2], const double (*pa)[2], const double (*pb)[2], int n,
                          double m[4])
{
    sweep_coverage_split_tol(x, pa, pb, n, sweep_tolerance(pa, pb, n), m);
}

void sweep_coverage(const double x[2], const double (*pa)[2], const double (*pb)[2], int n,
                    double *i0, double *i1)
{
    sweep_coverage_tol(x, pa, pb, n, sweep_tolerance(pa, pb, n), i0, i1);
}

/* ∫_u^v (1 − t) A(t) dt and ∫_u^v t A(t) dt, from the antiderivatives of A and t A. */
static void sweep_moments(const double coef[3], double u, double v, double m[2])
{
    double fa_v = v * (coef[0] + v * (coef[1] / 2.0 + v * coef[2] / 3.0));
    double fa_u = u * (coef[0] + u * (coef[1] / 2.0 + u * coef[2] / 3.0));
    double ft_v = v * v * (coef[0] / 2.0 + v * (coef[1] / 3.0 + v * coef[2] / 4.0));
    double ft_u = u * u * (coef[0] / 2.0 + u * (coef[1] / 3.0 + u * coef[2] / 4.0));
    m[1] = ft_v - ft_u;
    m[0] = (fa_v - fa_u) - m[1];
}

/* ∫_0^1 (1 − t)|A(t)| dt and ∫_0^1 t |A(t)| dt: A is split at its roots in (0, 1) (at most two,
 * found with the same stable root as the edges) and each piece taken with its sign. */
static void sweep_abs_moments(const double coef[3], double m[2])
{
    double s = max2(fabs(coef[0]), absmax2(coef[1], coef[2]));
    double c[3] = {coef[0], coef[1], coef[2]};
    if (s > 0.0) c[0] /= s, c[1] /= s, c[2] /= s;
    m[0] = m[1] = 0.0;
    double u = 0.0;
    for (int piece = 0; piece < 3; piece++) {
        double v = sweep_next_root(c, u), mid = 0.5 * (u + v), p[2];
        double sgn = (c[2] * mid + c[1]) * mid + c[0] < 0.0 ? -1.0 : 1.0;
        sweep_moments(coef, u, v, p);
        m[0] += sgn * p[0];
        m[1] += sgn * p[1];
        if (v >= 1.0) break;
        u = v;
    }
}

int sweep_orientation(const double coef[3])
{
    double s = max2(fabs(coef[0]), absmax2(coef[1], coef[2])), c[3], r[2];
    if (!(s > 0.0) || !(s < INFINITY))
        return 0;
    for (int m = 0; m < 3; m++) c[m] = coef[m] / s;
    sweep_roots(c, r);
    if ((r[0] > 0.0 && r[0] < 1.0) || (r[1] > 0.0 && r[1] < 1.0))
        return 0;
    double mid = (c[2] * 0.5 + c[1]) * 0.5 + c[0];
    return mid > 0.0 ? 1 : mid < 0.0 ? -1 : 0;
}

int sweep_weights_scaled(double phi_a, double phi_b, const double coef[3], double extent,
                         double *omega_a, double *omega_b)
{
    double m[2], floor_area = SWEEP_SINGULAR_REL * extent * extent;
    int singular = 0;
    sweep_abs_moments(coef, m);
    *omega_a = *omega_b = 0.0;
    if (phi_a != 0.0) {
        if (isfinite(m[0]) && m[0] > floor_area) *omega_a = 0.5 * phi_a / m[0];
        else singular |= SWEEP_SINGULAR_A;
    }
    if (phi_b != 0.0) {
        if (isfinite(m[1]) && m[1] > floor_area) *omega_b = 0.5 * phi_b / m[1];
        else singular |= SWEEP_SINGULAR_B;
    }
    return singular;
}

int sweep_weights(double phi_a, double phi_b, const double coef[3], double *omega_a,
                  double *omega_b)
{
    return sweep_weights_scaled(phi_a, phi_b, coef, 0.0, omega_a, omega_b);
}

void sweep_record_weights(int part, double omega_a, double omega_b, double omega_end,
                          double wa[4], double wb[4])
{
    /* In the moments of each part's own parameter: the first half's t' = 2t, dt' = 2 dt,
     * gives ∫ t' dt' = 4 (m1 − m3) and ∫ (1 − t') dt' = 2 (m0 − m2) − 4 (m1 − m3); the second
     * half's t' = 2t − 1 gives ∫ t' dt' = 4 m3 − 2 m2 and ∫ (1 − t') dt' = 4 (m2 − m3). */
    for (int k = 0; k < 4; k++) wa[k] = wb[k] = 0.0;
    if (part == SWEEP_PART_START) {
        /* the black end (its sample, c_a, on its side b) then the sweep */
        wa[1] = 4.0 * omega_end;
        wa[2] = 4.0 * omega_a;
        wa[3] = -4.0 * (omega_end + omega_a);
        wb[2] = -2.0 * omega_b;
        wb[3] = 4.0 * omega_b;
    } else if (part == SWEEP_PART_END) {
        /* the sweep then the black end (its sample, c_b, on its side a) */
        wa[0] = 2.0 * omega_a;
        wa[1] = -4.0 * omega_a;
        wa[2] = -2.0 * omega_a;
        wa[3] = 4.0 * omega_a;
        wb[1] = 4.0 * omega_b;
        wb[2] = 4.0 * omega_end;
        wb[3] = -4.0 * (omega_b + omega_end);
    } else {
        wa[0] = omega_a; /* ω_a ∫ (1 − t) = ω_a (m0 − m1) */
        wa[1] = -omega_a;
        wb[1] = omega_b;
    }
}

int sweep_extrapolation_convex(const double (*near)[2], const double (*far)[2], int n)
{
    if (n < 3 || n > SWEEP_MAX_VERTICES) return 0;
    double e[SWEEP_MAX_VERTICES][2];
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 2; c++) e[i][c] = 2.0 * near[i][c] - far[i][c];
    return blend_convex(&e[0][0], &near[0][0], n);
}

int sweep_black_end(const double (*near)[2], const double (*far)[2], int n, double (*out)[2])
{
    if (n < 1 || n > SWEEP_MAX_VERTICES) return 0;
    if (sweep_extrapolation_convex(near, far, n)) {
        for (int i = 0; i < n; i++)
            for (int c = 0; c < 2; c++) out[i][c] = 2.0 * near[i][c] - far[i][c];
        return 1;
    }
    double step[2] = {0.0, 0.0};
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 2; c++) step[c] += near[i][c] - far[i][c];
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 2; c++) out[i][c] = near[i][c] + step[c] / n;
    return 0;
}

int sweep_point_in_polygon(const double x[2], const double (*p)[2], int n)
{
    /* Crossing number: count edges that straddle the horizontal line through x (half-open in
     * y, so a vertex on the line counts once) and cross it to the right of x. */
    int inside = 0;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        if ((p[i][1] > x[1]) == (p[j][1] > x[1])) continue;
        double xc = p[j][0] + (x[1] - p[j][1]) * (p[i][0] - p[j][0]) / (p[i][1] - p[j][1]);
        if (x[0] < xc) inside = !inside;
    }
    return inside;
}

double sweep_polygon_area(const double (*p)[2], int n)
{
    double a = 0.0;
    for (int i = 0; i < n; i++) {
        int j = i + 1 < n ? i + 1 : 0;
        a += cross2(p[i][0] - p[0][0], p[i][1] - p[0][1], p[j][0] - p[0][0], p[j][1] - p[0][1]);
    }
    return 0.5 * a;
}

void sweep_jitter(uint32_t px, uint32_t py, uint32_t sample, uint32_t samples, double out[2])
{
    uint32_t x = px * 1664525u + sample * 2654435761u, y = py * 1013904223u + sample * 2654435761u;
    uint32_t x1 = x ^ (y >> 16), y1 = y ^ (x >> 16);
    x1 *= 0x7feb352du;
    y1 *= 0x846ca68bu;
    uint32_t x2 = x1 ^ (y1 >> 15), y2 = y1 ^ (x1 >> 15);
    double u = (double)(x2 & 0xffffu) / 65536.0, v = (double)(y2 & 0xffffu) / 65536.0;
    if (samples <= 1u) {
        out[0] = u, out[1] = v;
        return;
    }
    out[0] = ((double)(sample & 1u) + u) * 0.5;
    out[1] = ((double)((sample >> 1) & 1u) + v) * 0.5;
}

/* ∫_0^1 (clamp(y(s), lo, hi) − lo) ds for y(s) linear from ya to yb: the parts of [ya, yb]
 * below lo, within [lo, hi] and above hi, each integrated exactly, as fractions of its length
 * (so a nearly level edge loses no digits). */
static double sweep_clamped_mean(double ya, double yb, double lo, double hi)
{
    double u = min2(ya, yb), v = max2(ya, yb);
    if (v <= lo) return 0.0;
    if (u >= hi) return hi - lo;
    if (!(v > u)) return u - lo;
    double p = max2(u, lo), q = min2(v, hi), inv = 1.0 / (v - u);
    return (q - p) * inv * (0.5 * (p + q) - lo) + (v - q) * inv * (hi - lo);
}

/* Edge a → b's share of the area of polygon ∩ box: the integral over its x-range within
 * [lo.x, hi.x] of clamp(y, lo.y, hi.y) − lo.y, signed by the edge's direction. Over a
 * closed polygon the shares sum to −(signed area of polygon ∩ box) (Green's theorem: each
 * column of the box meets the polygon's lower chain going one way and its upper chain the
 * other), whatever the polygon's shape. */
static double sweep_edge_box_share(const double a[2], const double b[2], const double lo[2],
                                   const double hi[2])
{
    double xa = min2(max2(a[0], lo[0]), hi[0]), xb = min2(max2(b[0], lo[0]), hi[0]);
    if (!(xa != xb)) return 0.0;
    double inv = 1.0 / (b[0] - a[0]), dy = b[1] - a[1];
    double ya = a[1] + dy * ((xa - a[0]) * inv), yb = a[1] + dy * ((xb - a[0]) * inv);
    return (xb - xa) * sweep_clamped_mean(ya, yb, lo[1], hi[1]);
}

double sweep_polygon_box_area(const double (*p)[2], int n, const double lo[2], const double hi[2])
{
    if (n < 3 || n > SWEEP_MAX_VERTICES)
        return 0.0;
    double sum = 0.0;
    for (int i = 0; i < n; i++)
        sum += sweep_edge_box_share(p[i], p[i + 1 < n ? i + 1 : 0], lo, hi);
    double area = fabs(sum);
    return area < INFINITY ? area : 0.0;
}

void sweep_coverage_brute_split(const double x[2], const double (*pa)[2], const double (*pb)[2],
                                int n, long steps, double m[4])
{
    double p[SWEEP_MAX_VERTICES][2];
    m[0] = m[1] = m[2] = m[3] = 0.0;
    if (n < 1 || n > SWEEP_MAX_VERTICES || steps < 1) return;
    for (long k = 0; k < steps; k++) {
        double t = (k + 0.5) / (double)steps;
        for (int i = 0; i < n; i++) {
            p[i][0] = (1.0 - t) * pa[i][0] + t * pb[i][0];
            p[i][1] = (1.0 - t) * pa[i][1] + t * pb[i][1];
        }
        if (!sweep_point_in_polygon(x, (const double (*)[2])p, n)) continue;
        m[0] += 1.0;
        m[1] += t;
        if (2 * k >= steps) {
            m[2] += 1.0;
            m[3] += t;
        }
    }
    for (int k = 0; k < 4; k++) m[k] /= (double)steps;
}

void sweep_coverage_brute(const double x[2], const double (*pa)[2], const double (*pb)[2], int n,
                          long steps, double *i0, double *i1)
{
    double m[4];
    sweep_coverage_brute_split(x, pa, pb, n, steps, m);
    sweep_fold(m, i0, i1);
}

/* Lexicographic order (x, then y) for the monotone chain. */
static int sweep_point_less(const double *a, const double *b)
{
    return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
}

/* Pops while the last two stack points and q do not turn left (drops collinear points). */
static int sweep_chain_push(double (*h)[2], int k, int floor_k, const double *q)
{
    while (k >= floor_k + 2 &&
           cross2(h[k - 1][0] - h[k - 2][0], h[k - 1][1] - h[k - 2][1], q[0] - h[k - 2][0],
                  q[1] - h[k - 2][1]) <= 0.0)
        k--;
    h[k][0] = q[0];
    h[k][1] = q[1];
    return k + 1;
}

int sweep_hull(const double (*pa)[2], const double (*pb)[2], int n, double (*out)[2])
{
    double s[2 * SWEEP_MAX_VERTICES][2], h[4 * SWEEP_MAX_VERTICES + 1][2];
    if (n < 1 || n > SWEEP_MAX_VERTICES) return 0;
    int m = 2 * n, k = 0;
    for (int i = 0; i < m; i++) { /* insertion sort: small, bounded, no library call */
        const double *q = i < n ? pa[i] : pb[i - n];
        int j = i;
        for (; j > 0 && sweep_point_less(q, s[j - 1]); j--) {
            s[j][0] = s[j - 1][0];
            s[j][1] = s[j - 1][1];
        }
        s[j][0] = q[0];
        s[j][1] = q[1];
    }
    for (int i = 0; i < m; i++) k = sweep_chain_push(h, k, 0, s[i]); /* lower chain */
    int lower = k - 1;
    for (int i = m - 2; i >= 0; i--) k = sweep_chain_push(h, k, lower, s[i]); /* upper chain */
    if (k > 1) k--; /* the last point repeats the first */
    if (k == 2 && h[0][0] == h[1][0] && h[0][1] == h[1][1]) k = 1;
    for (int i = 0; i < k; i++) out[i][0] = h[i][0], out[i][1] = h[i][1];
    return k;
}

int sweep_hull_rectangle(const double (*hull)[2], int h, double (*out)[2])
{
    double best = INFINITY, bu[2] = {1.0, 0.0}, blo[2] = {0.0, 0.0}, bhi[2] = {0.0, 0.0};
    if (h < 2 || h > 2 * SWEEP_MAX_VERTICES) return 0;
    for (int k = 0; k < h; k++)
        if (!isfinite(hull[k][0]) || !isfinite(hull[k][1])) return 0;
    const double *o = hull[0];
    for (int i = 0; i < h; i++) {
        const double *p = hull[i], *q = hull[i + 1 < h ? i + 1 : 0];
        double ex = q[0] - p[0], ey = q[1] - p[1], len = sqrt(ex * ex + ey * ey);
        if (!(len > 0.0)) continue;
        double u[2] = {ex / len, ey / len};
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (int k = 0; k < h; k++) { /* coordinates along u and along w = u turned by +90° */
            double dx = hull[k][0] - o[0], dy = hull[k][1] - o[1];
            double a = dx * u[0] + dy * u[1], b = dy * u[0] - dx * u[1];
            lo[0] = a < lo[0] ? a : lo[0], hi[0] = a > hi[0] ? a : hi[0];
            lo[1] = b < lo[1] ? b : lo[1], hi[1] = b > hi[1] ? b : hi[1];
        }
        double area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
        if (area < best) {
            best = area;
            bu[0] = u[0], bu[1] = u[1];
            blo[0] = lo[0], blo[1] = lo[1], bhi[0] = hi[0], bhi[1] = hi[1];
        }
    }
    if (!(best < INFINITY)) return 0;
    const double corner[4][2] = {
        {blo[0], blo[1]}, {bhi[0], blo[1]}, {bhi[0], bhi[1]}, {blo[0], bhi[1]}};
    for (int c = 0; c < 4; c++) {
        out[c][0] = o[0] + bu[0] * corner[c][0] - bu[1] * corner[c][1];
        out[c][1] = o[1] + bu[1] * corner[c][0] + bu[0] * corner[c][1];
    }
    return 4;
}
