/* The analytic spectral sweep integral (DESIGN §6, paper §5 and §6.1), in double precision.
 *
 * This is the C twin of shaders/sweep.glsl: the same functions, the same names, the same
 * structure, so the shader's maths can be tested on the CPU. No Vulkan here.
 *
 * A sweep joins two polygons P_a and P_b in the plane's 2-D coordinates that have the same
 * vertex count n and matched vertices (degenerate, repeated vertices allowed). The vertices
 * move linearly, V_i(t) = (1 − t) V_i^a + t V_i^b for t in [0, 1]; P(t) is the polygon of
 * those vertices and must be convex for every t (either orientation: CCW, CW, or flipping
 * through a segment at a line focus — the integrals below use |area|). For a plane point x,
 * T(x) = { t in [0, 1] : x in P(t) }, and the sweep deposits
 *
 *     C(x) = c_a ω_a i0(x) + c_b ω_b i1(x),   i0 = ∫_T (1 − t) dt,   i1 = ∫_T t dt.
 *
 *     double coef[3], wa, wb, i0, i1;
 *     sweep_area_quadratic(pa, pb, n, coef);               // A(t) = coef[0] + coef[1] t + coef[2] t²
 *     int singular = sweep_weights_scaled(phi_a, phi_b, coef, sweep_extent(pa, pb, n), &wa, &wb);
 *     sweep_coverage(x, pa, pb, n, &i0, &i1);              // per pixel, on the GPU
 *     deposit = c_a * wa * i0 + c_b * wb * i1;             // ∫∫ over the plane = Φ_a/2 + Φ_b/2
 *
 * Precision: sweep_area_quadratic works relative to the moving vertex V_0(t), so the weights
 * do not depend on where the sweep lies. sweep_coverage's edge functions are affine in x
 * (sweep_edge_affine), which costs ~|x| · ε of position to cancellation: give the inputs in a
 * frame whose origin is near the sweep, as the GPU does (each record has its own origin; float
 * coordinates 1e4 m from their origin would keep only ~1 mm of resolution).
 *
 * Polygons are `const double (*)[2]`; C needs an explicit cast from `double (*)[2]`. */
#ifndef CAUSTICS_SWEEP_H
#define CAUSTICS_SWEEP_H

#include <stdint.h>

/* Largest vertex count a sweep polygon may have; the GLSL twin bounds its loops with it.
 * Functions given n outside [1, SWEEP_MAX_VERTICES] (or [3, …] where stated) return zeros. Must equal SWEEP_MAX_VERTICES in shaders/sweep.glsl (a test checks). */
#define SWEEP_MAX_VERTICES 64
/* Two consecutive vertices no farther apart (∞-norm) than SWEEP_COINCIDENT_REL · sweep_extent() in both P_a and
 * P_b form a degenerate edge: its edge function is rounding noise and must not exclude points,
 * so sweep_coverage skips it. ~1e4 machine epsilons (double here; the float twin uses 1e-6). */
#define SWEEP_COINCIDENT_REL 1e-12

/* A side whose weighted area ∫ (1 − t)|A(t)| dt (or ∫ t |A(t)| dt) is at most
 * SWEEP_SINGULAR_REL · extent² is singular (see sweep_weights_scaled). The float twin uses
 * 1e-5, since float area coefficients carry errors of ~1e-7 · n · extent². */
#define SWEEP_SINGULAR_REL 1e-12

/* Bits returned by sweep_weights / sweep_weights_scaled. */
#define SWEEP_SINGULAR_A 1
#define SWEEP_SINGULAR_B 2

/* Coefficients of the signed (shoelace, CCW positive) area of P(t):
 * A(t) = coef[0] + coef[1] t + coef[2] t², exact for every t. coef[0] = area(P_a),
 * coef[0] + coef[1] + coef[2] = area(P_b). n < 1 or n > SWEEP_MAX_VERTICES gives zeros. */
void sweep_area_quadratic(const double (*pa)[2], const double (*pb)[2], int n, double coef[3]);

/* The orientation P(t) keeps over [0, 1], from coef of sweep_area_quadratic: +1 where A(t) has
 * no root in (0, 1) and is positive (counter-clockwise throughout), −1 where it is negative, 0
 * where A has a root inside (the polygon flips through a line focus) or vanishes, or coef is
 * not finite. A convex polygon of one orientation holds x only where its edge functions all
 * have that sign, so a coverage pass told the orientation tests that one alone (the GLSL
 * sweep_coverage_edges4). */
int sweep_orientation(const double coef[3]);

/* The size of the sweep's polygons (not of its travel): the largest |V_i − V_0|∞ over all
 * vertices of P_a and of P_b. The length scale for the singular and coincidence tests. */
double sweep_extent(const double (*pa)[2], const double (*pb)[2], int n);

/* Energy-exact weights: ω_a ∫_0^1 (1 − t)|A(t)| dt = Φ_a / 2 and ω_b ∫_0^1 t |A(t)| dt = Φ_b / 2,
 * with A(t) from coef. (|A|, split at the roots of A in (0, 1), because sweep_coverage counts
 * P(t) of either orientation; for a consistently CCW sweep this is the signed area.) Then
 * ∫∫ (ω_a i0 + ω_b i1) dx = Φ_a/2 + Φ_b/2 exactly.
 *
 * Singular case: a side whose weighted area is not finite or is <= SWEEP_SINGULAR_REL · extent²
 * (every P(t) is a point or a segment, or nearly) gets ω = 0 and its bit (SWEEP_SINGULAR_A,
 * SWEEP_SINGULAR_B) in the return value. A side with Φ = 0 (a virtual black end) gets ω = 0
 * and never a bit. For a flagged side the caller owns its flux Φ/2, must deposit it so that
 * energy is kept, and counts it as singular flux in the stats:
 *   - if H = sweep_hull(P_a ∪ P_b) has |sweep_polygon_area(H)| > SWEEP_SINGULAR_REL · D², D the
 *     larger side of H's bounding box, deposit Φ/2 flat over H, irradiance (Φ/2) / area(H)
 *     (e.g. a segment swept sideways: each P(t) has no area, the sweep has);
 *   - otherwise (all 2n points nearly collinear or coincident) add Φ/2 to the one pixel
 *     holding the mean of the 2n vertices, as irradiance (Φ/2) / (that pixel's area).
 * On a consistently oriented sweep the two sides are singular together, up to the threshold's
 * edge: for A >= 0 on [0, 1] the two weighted areas are within a factor 3 of each other.
 * Returns the bitmask (0: both weights regular). */
int sweep_weights_scaled(double phi_a, double phi_b, const double coef[3], double extent,
                         double *omega_a, double *omega_b);

/* sweep_weights_scaled with extent = 0: only a weighted area ≤ 0 or not finite is singular.
 * Prefer the scaled form, which also catches areas that are rounding noise. */
int sweep_weights(double phi_a, double phi_b, const double coef[3], double *omega_a,
                  double *omega_b);

/* Exact i0 = ∫_T (1 − t) dt and i1 = ∫_T t dt for T = { t in [0, 1] : x in P(t) }; both lie in
 * [0, 1/2], i0 + i1 = |T|. Each edge function e_i(t) = cross(V_{i+1}(t) − V_i(t), x − V_i(t))
 * is a quadratic in t; x in P(t) iff the e_i(t) all have one sign: this holds for convex P(t)
 * of either orientation, because Σ_i e_i(t) = 2 A(t) for every x. Degenerate edges
 * (SWEEP_COINCIDENT_REL) are skipped. sweep_coverage_edges does the work, from the edges of
 * sweep_edges_build; see there.
 * n < 3 or n > SWEEP_MAX_VERTICES, an infinite vertex, or a NaN x gives (0, 0); a NaN vertex
 * gives some finite value; no NaN or Inf comes out for any input.
 * The float twin agrees with this to |Δ| ~1e-6 (99% of points) and ~1e-5 (worst, near an
 * edge's tangency to x), measured by tests/gpu/test_sweep_gpu.c on float-rounded inputs. */
void sweep_coverage(const double x[2], const double (*pa)[2], const double (*pb)[2], int n,
                    double *i0, double *i1);
/* The split moments of a sweep at x: m[0] = ∫_T dt, m[1] = ∫_T t dt, and m[2], m[3] the same
 * over T ∩ [½, 1], so that i0 = m[0] − m[1] and i1 = m[1] (sweep_coverage). A record that joins two sweeps end to end (a virtual black end and the
 * sweep it extends, sweep_record_weights) deposits through them. */
void sweep_coverage_split(const double x[2], const double (*pa)[2], const double (*pb)[2], int n,
                          double m[4]);
/* The length below which an edge counts as degenerate: SWEEP_COINCIDENT_REL · sweep_extent. */
double sweep_tolerance(const double (*pa)[2], const double (*pb)[2], int n);
/* sweep_coverage with tol = sweep_tolerance(pa, pb, n) made by the caller, once per sweep. */
void sweep_coverage_split_tol(const double x[2], const double (*pa)[2], const double (*pb)[2],
                              int n, double tol, double m[4]);
void sweep_coverage_tol(const double x[2], const double (*pa)[2], const double (*pb)[2], int n,
                        double tol, double *i0, double *i1);

/* Edge i of a sweep as an affine function of the plane point x, formed once per sweep (the
 * GPU's compute pass stores them; each fragment evaluates them): its edge function at x is
 * c0 + c1 t + c2 t² with c = k + x_x (g[0], g[1], 0) + x_y (g[2], g[3], 0), divided by a
 * per-edge scale (only its sign and roots matter). live = 0 marks a degenerate edge, which
 * constrains nothing.
 * Coordinates are relative to the sweep's frame: the affine form loses ~|V| · 1e-16 (1e-7 in
 * float) of position to cancellation, so that frame's origin should be near the sweep. */
typedef struct {
    double k[3];
    double g[4];
    int live;
} sweep_edge;

/* The largest |V|∞ over the vertices of P_a and P_b: the reach of the sweep from its frame's
 * origin, which scales the affine edges. */
double sweep_reach(const double (*pa)[2], const double (*pb)[2], int n);
/* Edge i (edges shorter than tol in both polygons are degenerate), scaled with reach. */
void sweep_edge_affine(const double (*pa)[2], const double (*pb)[2], int n, int i, double tol,
                       double reach, sweep_edge *e);
/* Edge e's quadratic in t at x: c[0] + c[1] t + c[2] t². */
void sweep_edge_at(const sweep_edge *e, const double x[2], double c[3]);
/* All n edges of a sweep, with reach = sweep_reach: edges[0 .. n − 1]. */
void sweep_edges_build(const double (*pa)[2], const double (*pb)[2], int n, double tol,
                       sweep_edge *edges);

/* (i0, i1) at x from a sweep's edges, in one pass over them: per orientation (all e_i > 0,
 * or all <= 0), each edge allows the pieces of [0, 1] between its own roots (stable quadratic
 * roots) where it has that sign: the sign of its first nonzero coefficient just after 0,
 * changed at each root in (0, 1), so no piece is evaluated. That is an interval, or
 * [0, 1] with one hole when the edge is negative only between its roots; T± is the
 * intersection: an interval less the holes. With more than one hole in T+ or T− (x near
 * several edges of a turning polygon; rare) it calls sweep_coverage_pieces. Bounded work,
 * no arrays, no recursion — the GPU form. A NaN or infinite x gives (0, 0). */
void sweep_coverage_edges(const double x[2], const sweep_edge *edges, int n, double *i0,
                          double *i1);
/* sweep_coverage_edges giving the split moments (sweep_coverage_split). */
void sweep_coverage_edges_split(const double x[2], const sweep_edge *edges, int n, double m[4]);
/* The general form of sweep_coverage_edges: [0, 1] cut at the roots in (0, 1) of all edge
 * functions, each piece tested at its midpoint (inside iff the edges that are not zero there
 * all have one sign). At most 2n + 2 passes over the n edges (R + 2 for R edge roots in
 * (0, 1)). Equal to sweep_coverage_edges but at points where an edge function is exactly 0. */
void sweep_coverage_pieces(const double x[2], const sweep_edge *edges, int n, double *i0,
                           double *i1);
void sweep_coverage_pieces_split(const double x[2], const sweep_edge *edges, int n, double m[4]);

/* The reference for tests: the midpoint rule over t with `steps` samples, each a
 * point-in-polygon test (sweep_point_in_polygon) of x against P(t). Error ≤ (number of
 * boundaries of T) / steps, plus none for x inside or outside P(t) at every t. */
void sweep_coverage_brute(const double x[2], const double (*pa)[2], const double (*pb)[2], int n,
                          long steps, double *i0, double *i1);

/* sweep_coverage_brute giving the split moments (steps even, so that no step straddles ½). */
void sweep_coverage_brute_split(const double x[2], const double (*pa)[2], const double (*pb)[2],
                                int n, long steps, double m[4]);

/* Convex hull of the 2n vertices of P_a ∪ P_b (Andrew's monotone chain), CCW from the lowest-x
 * (then lowest-y) point, collinear and repeated points removed. `out` must hold 2n points.
 * Returns the hull's point count (1 for all points equal, 2 for collinear ones), 0 for n
 * outside [1, SWEEP_MAX_VERTICES]. Every point of every P(t) lies inside: this is the region
 * the graphics pass rasterises. */
int sweep_hull(const double (*pa)[2], const double (*pb)[2], int n, double (*out)[2]);

/* The smallest rectangle that holds a convex, counter-clockwise polygon of h points (a hull from
 * sweep_hull), written CCW to out[0 .. 3]: one of its sides lies along an edge of the polygon
 * (Freeman and Shapira, CACM 18(7), 1975), so each edge's direction is tried. Its area is at
 * most twice the polygon's. Returns 4, or 0 when no edge has a length or a value is not finite
 * (out is not written then). The fragment pass draws jittered sweeps over this rectangle, grown
 * by a pixel's half-width along its axes, two triangles instead of the hull's fan of h − 2 thin
 * ones (sweeps.comp, enclose_hull). */
int sweep_hull_rectangle(const double (*hull)[2], int h, double (*out)[2]);

/* The virtual black end beside an end sample's polygon `near`, away from its neighbour `far`
 * (paper §5.2, Eq. 1 and 2), written to out: extrapolated vertex by vertex, 2 near − far, where
 * the sweep between near and that keeps every polygon convex and of one orientation
 * (sweep_extrapolation_convex); else near moved on by its mean's step from far, a translation,
 * whose sweep always does. Matched polygons whose edges turn from one sample to the next
 * extrapolate to polygons that cross themselves; their edges no longer bound them, so the
 * coverage would miss what the weights count. Returns 1 for the first kind (a record may then
 * join the black end to the sweep it extends), 0 for a translation. The projection pass
 * (shaders/project.comp, black_end) is its float twin. */
int sweep_black_end(const double (*near)[2], const double (*far)[2], int n, double (*out)[2]);
/* Whether the sweep from near to 2 near − far keeps its polygons convex and of one
 * orientation: both ends have one orientation, and each vertex's turn, a quadratic in t, stays
 * ≥ 0 on [0, 1] (to 1e-9 of the squared size; the float twin allows 1e-5). */
int sweep_extrapolation_convex(const double (*near)[2], const double (*far)[2], int n);

/* The parts a draw record is made of (sweep_record_weights). */
#define SWEEP_PART_WHOLE 0 /* one sweep, P_a to P_b */
#define SWEEP_PART_START 1 /* the virtual black start P_0 = 2P_1 − P_2 and the sweep P_1 to P_2 */
#define SWEEP_PART_END 2   /* the sweep P_{S−1} to P_S and the virtual black end 2P_S − P_{S−1} */

/* The weights wa, wb by which a record's split moments m at x (sweep_coverage_split) give its
 * deposit c_a (wa · m) + c_b (wb · m).
 *   WHOLE: c_a ω_a i0 + c_b ω_b i1, the sweep of ω_a, ω_b (omega_end unused).
 *   START: the record sweeps from P_0 to P_2, which passes P_1 at t = ½, since the black end
 *          is P_1 − P_2 beyond it; its first half is the black end (P_0 to P_1, weight
 *          omega_end on P_1's side, whose colour is c_a), its second the sweep P_1 to P_2
 *          (ω_a on c_a, ω_b on c_b), each in its own parameter.
 *   END:   the record sweeps from P_{S−1} to the black end; its first half is the sweep
 *          (ω_a on c_a = P_{S−1}'s colour, ω_b on c_b = P_S's), its second the black end
 *          (omega_end on P_S's side, colour c_b).
 * So one record deposits exactly what the two sweeps would, with one pass over its edges. */
void sweep_record_weights(int part, double omega_a, double omega_b, double omega_end,
                          double wa[4], double wb[4]);

/* Crossing-number point-in-polygon test (any simple polygon, either orientation; boundary
 * points follow the half-open rule). 1 inside, 0 outside. For discrete (flat) mode: the
 * polygon deposits Φ / |sweep_polygon_area| at the points inside. */
int sweep_point_in_polygon(const double x[2], const double (*p)[2], int n);

/* Signed shoelace area of a polygon (CCW positive). */
double sweep_polygon_area(const double (*p)[2], int n);

/* Point of sample `sample` in pixel (px, py), as offsets in [0, 1)²: one cell of a 2 × 2
 * stratification (the whole pixel when samples is 1) at a position hashed from the pixel and
 * the sample — where the fragment shader evaluates the larger sweeps (their hulls are drawn
 * grown so every pixel with a point in the sweep is shaded, gpu_render.c). */
void sweep_jitter(uint32_t px, uint32_t py, uint32_t sample, uint32_t samples, double out[2]);

/* Area of polygon p (closed and simple, either orientation, repeated vertices allowed, n ≤
 * SWEEP_MAX_VERTICES) inside the box [lo, hi], with no clipping: by Green's theorem, the sum
 * over its edges of ∫ (clamp(y, lo_y, hi_y) − lo_y) dx over each edge's x-range within
 * [lo_x, hi_x], each in closed form. Summed over the pixels of an image that covers p it is p's
 * area, so a flat polygon deposited with this coverage keeps its energy exactly, however small
 * or thin it is against the pixels. A non-finite result is 0. */
double sweep_polygon_box_area(const double (*p)[2], int n, const double lo[2], const double hi[2]);

#endif
