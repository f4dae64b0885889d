/* Plane geometry of parallel beams: convex clipping with edge labels, areas, and the exact
 * integral of Beer–Lambert attenuation over a polygon. */
#include <math.h>

#include "trace/trace_internal.h"

static double side_of(double ax, double ay, double dx, double dy, const trace_pt2 *p)
{
    return dx * (p->y - ay) - dy * (p->x - ax);
}

static trace_pt2 lerp_pt(const trace_pt2 *p, const trace_pt2 *q, double t, int32_t label)
{
    return (trace_pt2){p->x + (q->x - p->x) * t, p->y + (q->y - p->y) * t, label};
}

/* Sutherland–Hodgman against one line. Each output vertex keeps the label of the edge that
 * leaves it: an original edge keeps its label, the new edge along the line gets `label`.
 * Points within tol of the line count as inside, so a line through an existing edge (faces
 * whose pulled-back constraints coincide, like the parallel faces of a box) leaves that edge
 * and its label alone instead of letting rounding pick one; the pieces may then overlap by
 * that much, which the caller's flux normalisation absorbs. Returns the vertex count of the
 * result, or -1 when every vertex is inside: out is not written then, the input is the result. */
int trace_clip_halfplane(const trace_pt2 *in, int n, double ax, double ay, double bx, double by,
                         int32_t label, double tol, trace_pt2 *out)
{
    double dx = bx - ax, dy = by - ay, eps = 0.0;
    int m = 0, inside = 0;
    /* eps ≤ 0 is needed only once a vertex lies on the outer side: the scan of a polygon
     * wholly inside, the common case, does not wait for the square root. */
    for (; inside < n; inside++) {
        double s = side_of(ax, ay, dx, dy, &in[inside]);
        if (s >= 0.0)
            continue;
        eps = -tol * sqrt(dx * dx + dy * dy);
        if (!(s >= eps)) /* as before: a side that is not a number ends the scan */
            break;
    }
    if (inside == n)
        return -1; /* most lines of a face miss the beam: no copy then */
    double s_a = side_of(ax, ay, dx, dy, &in[0]);
    for (int i = 0; i < n; i++) {
        const trace_pt2 *p = &in[i], *q = &in[i + 1 < n ? i + 1 : 0];
        double s_b = side_of(ax, ay, dx, dy, q);
        bool p_in = s_a >= eps, q_in = s_b >= eps;
        if (p_in)
            out[m++] = *p;
        if (p_in != q_in) {
            double t = s_a / (s_a - s_b);
            /* Leaving: the edge from the crossing runs along the line. Entering: the rest of
             * the original edge p → q. */
            out[m++] = lerp_pt(p, q, t, p_in ? label : p->label);
        }
        s_a = s_b;
    }
    return m;
}

static bool close_pts(const trace_pt2 *a, const trace_pt2 *b, double tol)
{
    return fabs(a->x - b->x) <= tol && fabs(a->y - b->y) <= tol;
}

/* A vertex whose outgoing edge has (almost) zero length is dropped; the next vertex, which
 * starts the following edge, takes its place, so the labels of real edges survive. */
int trace_polygon_clean(const trace_pt2 *in, int n, double tol, trace_pt2 *out)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (m > 0 && close_pts(&out[m - 1], &in[i], tol))
            out[m - 1] = in[i];
        else
            out[m++] = in[i];
    }
    while (m >= 2 && close_pts(&out[m - 1], &out[0], tol))
        m--;
    return m;
}

double trace_polygon_area(const trace_pt2 *p, int n)
{
    double a = 0.0;
    for (int i = 1; i + 1 < n; i++)
        a += (p[i].x - p[0].x) * (p[i + 1].y - p[0].y) - (p[i + 1].x - p[0].x) * (p[i].y - p[0].y);
    return 0.5 * a;
}

/* (e^x − e^y) / (x − y), the first divided difference of exp; expm1 keeps it exact when
 * x ≈ y. */
static double exp_dd1(double x, double y)
{
    double h = x - y;
    return h == 0.0 ? exp(y) : exp(y) * (expm1(h) / h);
}

/* Second divided difference of exp at close points, by its Taylor series about the mean c:
 * exp[x0, x1, x2] = e^c Σ_k h_k(δ0, δ1, δ2) / (k + 2)!, with h_k the complete homogeneous
 * symmetric polynomials of the offsets δ_i = x_i − c (|δ_i| ≤ 0.1: 13 terms reach 1e-20). */
static double exp_dd2_series(double x0, double x1, double x2)
{
    double c = (x0 + x1 + x2) / 3.0;
    double a = x0 - c, b = x1 - c, g = x2 - c;
    double p = 1.0, q = 1.0, r = 1.0; /* h_k(a), h_k(a, b), h_k(a, b, g) */
    double fact = 2.0, sum = 0.5;     /* 1 / (k + 2)! and the partial sum at k = 0 */
    for (int k = 1; k <= 12; k++) {
        p *= a;
        q = b * q + p;
        r = g * r + q;
        fact *= (double)(k + 2);
        sum += r / fact;
    }
    return exp(c) * sum;
}

double trace_exp_mean_triangle(double f0, double f1, double f2)
{
    /* Sort descending so the difference below subtracts the smaller of two positive numbers. */
    double t;
    if (f0 < f1) {
        t = f0;
        f0 = f1;
        f1 = t;
    }
    if (f1 < f2) {
        t = f1;
        f1 = f2;
        f2 = t;
    }
    if (f0 < f1) {
        t = f0;
        f0 = f1;
        f1 = t;
    }
    double spread = f0 - f2;
    double dd2 =
        spread < 0.1 ? exp_dd2_series(f0, f1, f2) : (exp_dd1(f0, f1) - exp_dd1(f1, f2)) / spread;
    /* ∫_T e^f dA = 2 area(T) · exp[f0, f1, f2] for f affine (the triangle's barycentric
     * integral of e^f is a divided difference). */
    return 2.0 * dd2;
}

/* Fan triangulation; a convex polygon's fan triangles all have the same orientation. */
double trace_polygon_transmitted(const trace_pt2 *p, int n, double kappa, trace_affine path,
                                 double *mean_path)
{
    double total = 0.0, area = 0.0, moment = 0.0;
    double l0 = n > 0 ? trace_affine_at(path, p[0].x, p[0].y) : 0.0;
    double l1 = n > 1 ? trace_affine_at(path, p[1].x, p[1].y) : 0.0;
    for (int i = 1; i + 1 < n; i++) {
        double l2 = trace_affine_at(path, p[i + 1].x, p[i + 1].y);
        double a = 0.5 * fabs((p[i].x - p[0].x) * (p[i + 1].y - p[0].y) -
                              (p[i + 1].x - p[0].x) * (p[i].y - p[0].y));
        area += a;
        moment += a * (l0 + l1 + l2); /* three times the moment */
        total += kappa > 0.0 ? a * trace_exp_mean_triangle(-kappa * l0, -kappa * l1, -kappa * l2)
                             : a;
        l1 = l2;
    }
    if (mean_path)
        *mean_path = area > 0.0 ? moment / (3.0 * area) : l0;
    return total;
}
