// The analytic spectral sweep integral (DESIGN §6), GLSL 4.50, float: an include file.
// Its C twin is src/gpu/sweep.c (double), line-for-line parallel: same helpers, same names,
// same order; read src/gpu/sweep.h for the full contract of every function.
//
// Before including, define how to load vertex i (a uint, 0 <= i < n) of P_a and P_b as vec2,
// typically from a storage buffer, with the sweep's own offset folded in:
//
//     #define SWEEP_VERTEX_A(i) verts[sweep_first + (i)]
//     #define SWEEP_VERTEX_B(i) verts[sweep_first + n + (i)]
//     #include "sweep.glsl"
//
// Then, per fragment: vec2 it = sweep_coverage(x, n);   // (i0, i1) = (∫_T (1 − t), ∫_T t)
//     colour += c_a * omega.x * it.x + c_b * omega.y * it.y;
// and in the compute pass: vec3 coef = sweep_area_quadratic(n);
//     vec2 omega = sweep_weights_scaled(phi_a, phi_b, coef, sweep_extent(n));
// where a singular side comes back as ω = 0 with phi != 0 (see sweep.h for the fallback).
// A caller that forms the edges once per sweep (sweep_edge_affine, in the compute pass) also
// defines SWEEP_EDGE(i) to load edge i as a sweep_edge, and calls sweep_coverage_edges.
//
// Plane coordinates should be relative to an origin near the sweep: float keeps ~7 digits of
// |x|, and the edge functions are affine in x (sweep_edge_affine), so they lose that much of
// |x| and |V_i| to cancellation.
#ifndef SWEEP_GLSL
#define SWEEP_GLSL

#if !defined(SWEEP_VERTEX_A) || !defined(SWEEP_VERTEX_B)
#error "define SWEEP_VERTEX_A(i) and SWEEP_VERTEX_B(i) (vec2 loads) before including sweep.glsl"
#endif

// Must equal SWEEP_MAX_VERTICES in src/gpu/sweep.h (a test checks).
#define SWEEP_MAX_VERTICES 64
// Float tolerances (the double twin uses 1e-12 for both): a coordinate carries ~1.2e-7
// relative error, so coincidence is judged at ~8 ulp and area at ~1e2 ulp · n.
#define SWEEP_COINCIDENT_REL 1e-6
#define SWEEP_SINGULAR_REL 1e-5
// The parts of a draw record (sweep.h, sweep_record_weights).
#define SWEEP_PART_WHOLE 0u
#define SWEEP_PART_START 1u
#define SWEEP_PART_END 2u

float sweep_cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// A(t) = coef.x + coef.y t + coef.z t², signed shoelace area of P(t), about the moving V_0(t).
vec3 sweep_area_quadratic(uint n)
{
    vec3 coef = vec3(0.0);
    if (n < 1u || n > uint(SWEEP_MAX_VERTICES)) return coef;
    vec2 a0 = SWEEP_VERTEX_A(0u), b0 = SWEEP_VERTEX_B(0u);
    for (uint i = 0u; i < n; i++) {
        uint j = i + 1u < n ? i + 1u : 0u;
        vec2 pi = SWEEP_VERTEX_A(i) - a0, pj = SWEEP_VERTEX_A(j) - a0;
        vec2 gi = (SWEEP_VERTEX_B(i) - b0) - pi, gj = (SWEEP_VERTEX_B(j) - b0) - pj;
        coef.x += sweep_cross2(pi, pj);
        coef.y += sweep_cross2(pi, gj) + sweep_cross2(gi, pj);
        coef.z += sweep_cross2(gi, gj);
    }
    return 0.5 * coef;
}

// Largest |V_i − V_0|∞ over P_a and P_b: the polygons' size (not the sweep's travel).
float sweep_extent(uint n)
{
    float e = 0.0;
    if (n < 1u || n > uint(SWEEP_MAX_VERTICES)) return 0.0;
    vec2 a0 = SWEEP_VERTEX_A(0u), b0 = SWEEP_VERTEX_B(0u);
    for (uint i = 1u; i < n; i++) {
        vec2 da = abs(SWEEP_VERTEX_A(i) - a0), db = abs(SWEEP_VERTEX_B(i) - b0);
        e = max(e, max(da.x, da.y));
        e = max(e, max(db.x, db.y));
    }
    return e;
}

// The roots of c.x + c.y t + c.z t² that can lie in (0, 1), by the stable q form: a root is
// formed only when its magnitude is < 1, so no division by zero or overflow; 2 marks none.
vec2 sweep_roots(vec3 c)
{
    vec2 r = vec2(2.0);
    float disc = c.y * c.y - 4.0 * c.z * c.x;
    if (disc < 0.0) return r;
    float sgn = c.y >= 0.0 ? 1.0 : -1.0;
    float q = -0.5 * (c.y + sgn * sqrt(disc));
    if (abs(q) < abs(c.z)) r.x = q / c.z;
    if (abs(c.x) < abs(q)) r.y = c.x / q;
    return r;
}

// The smallest of the roots r in (after, 1), else 1.
float sweep_root_after(vec2 r, float after)
{
    float next = 1.0;
    if (r.x > after && r.x < next) next = r.x;
    if (r.y > after && r.y < next) next = r.y;
    return next;
}

// Smallest root of c.x + c.y t + c.z t² in (after, 1), else 1.
float sweep_next_root(vec3 c, float after)
{
    return sweep_root_after(sweep_roots(c), after);
}

// The orientation P(t) keeps over [0, 1], from sweep_area_quadratic's coef: 1 (counter-
// clockwise throughout), -1 (clockwise), or 0 where A(t) has a root in (0, 1) (a flip through
// a line focus), vanishes, or is not finite.
float sweep_orientation(vec3 coef)
{
    float s = max(abs(coef.x), max(abs(coef.y), abs(coef.z)));
    if (!(s > 0.0) || !(s < 3.0e38)) return 0.0;
    vec3 c = coef / s;
    vec2 r = sweep_roots(c);
    if ((r.x > 0.0 && r.x < 1.0) || (r.y > 0.0 && r.y < 1.0)) return 0.0;
    float mid = (c.z * 0.5 + c.y) * 0.5 + c.x;
    return mid > 0.0 ? 1.0 : mid < 0.0 ? -1.0 : 0.0;
}

// Largest |V|∞ over P_a and P_b: how far the sweep reaches from its frame's origin.
float sweep_reach(uint n)
{
    float e = 0.0;
    if (n < 1u || n > uint(SWEEP_MAX_VERTICES)) return 0.0;
    for (uint i = 0u; i < n; i++) {
        vec2 a = abs(SWEEP_VERTEX_A(i)), b = abs(SWEEP_VERTEX_B(i));
        e = max(e, max(a.x, a.y));
        e = max(e, max(b.x, b.y));
    }
    return e;
}

// Edge i as an affine function of x: its quadratic in t at x is
// k.xyz + x.x (g.x, g.y, 0) + x.y (g.z, g.w, 0), scaled by its largest term at the reach;
// k.w = 1, or everything 0 for a degenerate edge, which constrains nothing (the twin's live).
struct sweep_edge {
    vec4 k;
    vec4 g;
};

sweep_edge sweep_edge_affine(uint n, uint i, float tol, float reach)
{
    sweep_edge e = sweep_edge(vec4(0.0), vec4(0.0));
    uint j = i + 1u < n ? i + 1u : 0u;
    vec2 ai = SWEEP_VERTEX_A(i), bi = SWEEP_VERTEX_B(i);
    vec2 ea = SWEEP_VERTEX_A(j) - ai, eb = SWEEP_VERTEX_B(j) - bi;
    vec2 ma = abs(ea), mb = abs(eb);
    if (max(max(ma.x, ma.y), max(mb.x, mb.y)) <= tol) return e;
    vec2 ed = eb - ea;
    vec2 d = bi - ai;
    vec3 k = vec3(-sweep_cross2(ea, ai), -sweep_cross2(ed, ai) - sweep_cross2(ea, d),
                  -sweep_cross2(ed, d));
    vec4 g = vec4(-ea.y, -ed.y, ea.x, ed.x);
    vec4 mg = abs(g);
    float s = max(abs(k.x), max(abs(k.y), abs(k.z)));
    s = max(s, reach * max(max(mg.x, mg.y), max(mg.z, mg.w)));
    float inv = s > 0.0 ? 1.0 / s : 1.0;
    e.k = vec4(k * inv, 1.0);
    e.g = g * inv;
    return e;
}

// The edge with its sign turned by the sweep's orientation (sweep_orientation; 0 keeps it), so
// that the points of a sweep of either orientation are where every edge is positive. Negation
// keeps the roots (to rounding, where the linear coefficient is exactly zero) and flips the
// signs between them, so either orientation's intervals become the other's.
sweep_edge sweep_edge_oriented(sweep_edge e, float orientation)
{
    if (orientation < 0.0) {
        e.k.xyz = -e.k.xyz;
        e.g = -e.g;
    }
    return e;
}

vec3 sweep_edge_at(sweep_edge e, vec2 x)
{
    return vec3(e.k.x + e.g.x * x.x + e.g.z * x.y, e.k.y + e.g.y * x.x + e.g.w * x.y, e.k.z);
}

// Where the includer keeps no edges of its own (SWEEP_EDGE(i) giving a sweep_edge, made by
// sweep_edge_affine), they are formed from the vertices as they are needed.
#ifndef SWEEP_EDGE
#define SWEEP_EDGE(i) sweep_edge_affine(n, (i), tol, reach)
#endif

// One edge in one pass of sweep_coverage_pieces: its sign at mid, and its next root after t1.
void sweep_test_edge(vec3 c, vec2 r, float mid, float t1, inout bool pos, inout bool neg,
                     inout float next)
{
    float e = (c.z * mid + c.y) * mid + c.x;
    pos = pos || e > 0.0;
    neg = neg || e < 0.0;
    next = min(next, sweep_root_after(r, t1));
}

// The edges of the sweep shorter than this are skipped.
float sweep_tolerance(uint n) { return SWEEP_COINCIDENT_REL * sweep_extent(n); }

// (∫ dt, ∫ t dt) over [u, v] (xy) and over [u, v] ∩ [1/2, 1] (zw): zeros where it is empty,
// with no test.
vec4 sweep_interval_split(float u, float v)
{
    float len = max(v - u, 0.0), w = max(u, 0.5), late = max(v - w, 0.0);
    return vec4(len, 0.5 * len * (u + v), late, 0.5 * late * (w + v));
}

// The general walk: [0, 1] cut at every edge root, each piece tested at its midpoint (tol and
// reach only serve SWEEP_EDGE when it forms the edges here); the split moments (sweep.h).
vec4 sweep_coverage_pieces_split(vec2 x, uint n, float tol, float reach)
{
    vec4 s = vec4(0.0);
    if (n < 3u || n > uint(SWEEP_MAX_VERTICES)) return s;
    float t0 = 0.0, t1 = 0.0;
    for (uint pass = 0u; pass < 2u * n + 2u; pass++) {
        float mid = 0.5 * (t0 + t1), next = 1.0;
        bool pos = false, neg = false;
        for (uint i = 0u; i < n; i++) {
            sweep_edge e = SWEEP_EDGE(i);
            if (e.k.w == 0.0) continue;
            vec3 c = sweep_edge_at(e, x);
            sweep_test_edge(c, sweep_roots(c), mid, t1, pos, neg, next);
        }
        if (pos != neg && t1 > t0) s += sweep_interval_split(t0, t1);
        if (t1 >= 1.0) break;
        t0 = t1;
        t1 = next;
    }
    return s;
}

// The split moments (m0, m1, m2, m3) folded into (i0, i1) = (m0 - m1, m1).
vec2 sweep_fold(vec4 m) { return vec2(m.x - m.y, m.y); }

vec2 sweep_coverage_pieces(vec2 x, uint n, float tol, float reach)
{
    return sweep_fold(sweep_coverage_pieces_split(x, n, tol, reach));
}

// The part of [0, 1] one edge allows for one orientation (a: which of its pieces [0, r1],
// [r1, r2], [r2, 1] have the wanted sign): one interval narrowing [lo, hi], or, when only
// the middle piece is not allowed, the hole (r1, r2), counted in holes (the last kept).
void sweep_allow(bvec3 a, float r1, float r2, inout float lo, inout float hi, inout vec2 hole,
                 inout uint holes)
{
    if (a.x && !a.y && a.z) {
        hole = vec2(r1, r2);
        holes++;
        return;
    }
    float l = a.x ? 0.0 : a.y ? r1 : a.z ? r2 : 1.0;
    float h = a.z ? 1.0 : a.y ? r2 : a.x ? r1 : 0.0;
    lo = max(lo, l);
    hi = min(hi, h);
}

// sweep_interval_split of [lo, hi] less the hole: without one, hole is (2, 2), which leaves
// [lo, hi] whole and the second piece empty.
vec4 sweep_span_split(float lo, float hi, vec2 hole)
{
    return sweep_interval_split(lo, min(hi, hole.x)) + sweep_interval_split(max(lo, hole.y), hi);
}

// Whether c.x + c.y t + c.z t² is > 0 on each of the pieces [0, r1], [r1, r2], [r2, 1] that
// its roots in (0, 1) cut (in_u, in_v: which of sweep_roots' two lie there; a missing one is
// 1, so its pieces are empty and take the sign before them). Just after 0 the sign is that of
// the first nonzero coefficient, and each root in (0, 1) changes it: a double root counts
// twice. A dead edge (all zeros) is > 0 nowhere, as its value at any t would say.
bvec3 sweep_piece_signs(vec3 c, bool in_u, bool in_v)
{
    bool first = (c.x != 0.0 ? c.x : c.y != 0.0 ? c.y : c.z) > 0.0;
    bool second = (in_u || in_v) != first;
    return bvec3(first, second, in_u && in_v ? first : second);
}

// The pieces a allows, or all of them for an edge that is dead.
bvec3 sweep_or_dead(bvec3 a, bool dead) { return bvec3(a.x || dead, a.y || dead, a.z || dead); }

// The split moments at x in one pass over the edges: per orientation, the intersection of
// the intervals each edge allows, less their holes; more than one hole falls back to the walk.
// The loop has no exit: a dead edge (all zeros) allows every t in both orientations, and
// emptiness is tested after it (a CPU device runs a loop that some pixels leave early under
// masks, 7-10 % slower on llvmpipe).
vec4 sweep_coverage_edges_split(vec2 x, uint n, float tol, float reach)
{
    if (n < 3u || n > uint(SWEEP_MAX_VERTICES) || any(isnan(x)) || any(isinf(x))) return vec4(0.0);
    float lo_p = 0.0, hi_p = 1.0, lo_n = 0.0, hi_n = 1.0;
    vec2 hole_p = vec2(2.0), hole_n = vec2(2.0);
    uint holes_p = 0u, holes_n = 0u;
    bool live = false;
    for (uint i = 0u; i < n; i++) {
        sweep_edge e = SWEEP_EDGE(i);
        bool dead = e.k.w == 0.0;
        live = live || !dead;
        vec3 c = sweep_edge_at(e, x);
        vec2 r = sweep_roots(c);
        bool in_u = r.x > 0.0 && r.x < 1.0, in_v = r.y > 0.0 && r.y < 1.0;
        float u = in_u ? r.x : 1.0, v = in_v ? r.y : 1.0;
        float r1 = min(u, v), r2 = max(u, v);
        bvec3 pos = sweep_piece_signs(c, in_u, in_v);
        sweep_allow(sweep_or_dead(pos, dead), r1, r2, lo_p, hi_p, hole_p, holes_p);
        sweep_allow(sweep_or_dead(not(pos), dead), r1, r2, lo_n, hi_n, hole_n, holes_n);
    }
    if (!live || (!(hi_p > lo_p) && !(hi_n > lo_n))) return vec4(0.0); // x is in no P(t)
    if (holes_p > 1u || holes_n > 1u) return sweep_coverage_pieces_split(x, n, tol, reach);
    return sweep_span_split(lo_p, hi_p, hole_p) + sweep_span_split(lo_n, hi_n, hole_n);
}

vec2 sweep_coverage_edges(vec2 x, uint n, float tol, float reach)
{
    return sweep_fold(sweep_coverage_edges_split(x, n, tol, reach));
}

// Component-wise logic on bvec4 (GLSL has && and || for bool only).
bvec4 sweep_and4(bvec4 a, bvec4 b)
{
    return bvec4(a.x && b.x, a.y && b.y, a.z && b.z, a.w && b.w);
}
bvec4 sweep_or4(bvec4 a, bvec4 b)
{
    return bvec4(a.x || b.x, a.y || b.y, a.z || b.z, a.w || b.w);
}

// sweep_allow for four points at once, given sweep_piece_signs' first sign (first: the edge is
// > 0 just after 0) and the roots r1 <= r2 in (0, 1) (1 where missing). The signs that
// sweep_piece_signs derives from it leave three cases, decided here directly: first with two
// roots allows [0, 1] less the hole (r1, r2); first with fewer, [0, r1] ([0, 1] with none);
// not first, [r1, r2] (empty with no root, [r1, 1] with one). The same choices of the same
// values as sweep_allow, so the same results: the hole's [0, 1] needs no guard, since lo >= 0
// and hi <= 1.
void sweep_allow4(bvec4 first, vec4 r1, vec4 r2, inout vec4 lo, inout vec4 hi,
                  inout vec4 hole_lo, inout vec4 hole_hi, inout vec4 holes)
{
    bvec4 two = lessThan(r2, vec4(1.0));
    bvec4 hole = sweep_and4(first, two);
    lo = max(lo, mix(r1, vec4(0.0), first));
    hi = min(hi, mix(r2, mix(r1, vec4(1.0), two), first));
    hole_lo = mix(hole_lo, r1, hole);
    hole_hi = mix(hole_hi, r2, hole);
    holes += mix(vec4(0.0), vec4(1.0), hole);
}

// sweep_interval_split for four intervals [u, v], added to (l, s, l1, s1), with the first
// moments doubled (the caller halves their sums once).
void sweep_interval_split4(vec4 u, vec4 v, inout vec4 l, inout vec4 s, inout vec4 l1,
                           inout vec4 s1)
{
    vec4 len = max(v - u, vec4(0.0)), w = max(u, vec4(0.5)), late = max(v - w, vec4(0.0));
    l += len;
    s += len * (u + v);
    l1 += late;
    s1 += late * (w + v);
}

// sweep_span_split for four points, added to (m0, m1, m2, m3) with m1 and m3 doubled: [lo, hi]
// less the hole (hole_lo, hole_hi), which is (2, 2) where there is none (the result is not
// used where there are more).
void sweep_span_split4(vec4 lo, vec4 hi, vec4 hole_lo, vec4 hole_hi, inout vec4 m0,
                       inout vec4 m1, inout vec4 m2, inout vec4 m3)
{
    sweep_interval_split4(lo, min(hi, hole_lo), m0, m1, m2, m3);
    sweep_interval_split4(max(lo, hole_hi), hi, m0, m1, m2, m3);
}

// sweep_coverage_edges_split at the four points (xs[k], ys[k]) of one sweep, in one pass over
// its edges: each edge is loaded once for the four. Point k's split moments are (m0[k], m1[k],
// m2[k], m3[k]), what sweep_coverage_edges_split gives that point alone. The sweep's
// orientation (sweep_orientation) must be given, and the edges turned by it
// (sweep_edge_oriented): then only the positive orientation can hold a point, and only it is
// tested; where the polygon flips (orientation 0) every point takes the general walk. An
// includer that defines SWEEP_BOTH_ORIENTATIONS gets the form that tests both, whatever the
// orientation, for sweeps that flip.
void sweep_coverage_edges4(vec4 xs, vec4 ys, uint n, float tol, float reach, float orientation,
                           out vec4 m0, out vec4 m1, out vec4 m2, out vec4 m3)
{
    m0 = m1 = m2 = m3 = vec4(0.0);
    if (n < 3u || n > uint(SWEEP_MAX_VERTICES)) return;
    vec4 lo_p = vec4(0.0), hi_p = vec4(1.0);
    vec4 hole_lo_p = vec4(2.0), hole_hi_p = vec4(2.0);
    vec4 holes_p = vec4(0.0);
#ifdef SWEEP_BOTH_ORIENTATIONS
    vec4 lo_n = vec4(0.0), hi_n = vec4(1.0);
    vec4 hole_lo_n = vec4(2.0), hole_hi_n = vec4(2.0);
    vec4 holes_n = vec4(0.0);
#endif
    bool live = false;
    for (uint i = 0u; i < n; i++) {
        sweep_edge e = SWEEP_EDGE(i);
        if (e.k.w == 0.0) continue; // dead: allows every t for every point
        live = true;
        vec4 c0 = e.k.x + e.g.x * xs + e.g.z * ys, c1 = e.k.y + e.g.y * xs + e.g.w * ys;
        float c2 = e.k.z;
        // sweep_roots; c2 is the edge's alone (not the point's), so its reciprocal serves all
        // four (where |q| < |c2|, |q / c2| < 1 and the product cannot overflow)
        vec4 disc = c1 * c1 - 4.0 * c2 * c0;
        vec4 sgn = mix(vec4(-1.0), vec4(1.0), greaterThanEqual(c1, vec4(0.0)));
        vec4 q = -0.5 * (c1 + sgn * sqrt(max(disc, vec4(0.0))));
        bvec4 real = greaterThanEqual(disc, vec4(0.0));
        bvec4 u_kept = sweep_and4(real, lessThan(abs(q), vec4(abs(c2))));
        vec4 ru = mix(vec4(2.0), q * (1.0 / c2), u_kept);
        // c0 / q is formed unguarded: division rounds correctly, so where |c0| >= |q| it is
        // >= 1 in magnitude (or not a number) and fails the test as sweep_roots' 2 does
        vec4 rv = c0 / q;
        bvec4 in_u = sweep_and4(greaterThan(ru, vec4(0.0)), lessThan(ru, vec4(1.0)));
        bvec4 in_v = sweep_and4(greaterThan(rv, vec4(0.0)), lessThan(rv, vec4(1.0)));
        in_v = sweep_and4(real, in_v);
        vec4 u = mix(vec4(1.0), ru, in_u), v = mix(vec4(1.0), rv, in_v);
        vec4 r1 = min(u, v), r2 = max(u, v);
        // sweep_piece_signs' first sign (the rest follow from it, sweep_allow4)
        vec4 lead = mix(mix(vec4(c2), c1, notEqual(c1, vec4(0.0))), c0, notEqual(c0, vec4(0.0)));
        bvec4 first = greaterThan(lead, vec4(0.0));
        sweep_allow4(first, r1, r2, lo_p, hi_p, hole_lo_p, hole_hi_p, holes_p);
#ifdef SWEEP_BOTH_ORIENTATIONS
        sweep_allow4(not(first), r1, r2, lo_n, hi_n, hole_lo_n, hole_hi_n, holes_n);
#endif
    }
    if (!live) return;
    sweep_span_split4(lo_p, hi_p, hole_lo_p, hole_hi_p, m0, m1, m2, m3);
    bvec4 bad = sweep_or4(sweep_or4(isnan(xs), isinf(xs)), sweep_or4(isnan(ys), isinf(ys)));
    // More than one hole in an orientation that holds the point: the general walk, rare.
    bvec4 walk = sweep_and4(greaterThan(hi_p, lo_p), greaterThan(holes_p, vec4(1.0)));
#ifdef SWEEP_BOTH_ORIENTATIONS
    sweep_span_split4(lo_n, hi_n, hole_lo_n, hole_hi_n, m0, m1, m2, m3);
    walk = sweep_or4(walk, sweep_and4(greaterThan(hi_n, lo_n), greaterThan(holes_n, vec4(1.0))));
#else
    if (orientation == 0.0) walk = bvec4(true);
#endif
    m1 *= 0.5;
    m3 *= 0.5;
    // One loop takes the points that need the walk in turn: a CPU device runs a loop's body at
    // least once even when no pixel enters it, so four guarded walks, one per point, would cost
    // every pixel four passes of the walk.
    uint todo = 0u;
    for (int k = 0; k < 4; k++)
        if (walk[k] && !bad[k]) todo |= 1u << uint(k);
    while (todo != 0u) {
        int k = findLSB(todo);
        todo &= todo - 1u;
        vec4 s = sweep_coverage_pieces_split(vec2(xs[k], ys[k]), n, tol, reach);
        m0[k] = s.x;
        m1[k] = s.y;
        m2[k] = s.z;
        m3[k] = s.w;
    }
    m0 = mix(m0, vec4(0.0), bad);
    m1 = mix(m1, vec4(0.0), bad);
    m2 = mix(m2, vec4(0.0), bad);
    m3 = mix(m3, vec4(0.0), bad);
}

// sweep_coverage_split with its tolerance, sweep_tolerance(n), made once per sweep by the caller.
vec4 sweep_coverage_split_tol(vec2 x, uint n, float tol)
{
    if (n < 3u || n > uint(SWEEP_MAX_VERTICES)) return vec4(0.0);
    if (!(tol < 3.0e38)) return vec4(0.0);
    return sweep_coverage_edges_split(x, n, tol, sweep_reach(n));
}

vec2 sweep_coverage_tol(vec2 x, uint n, float tol)
{
    return sweep_fold(sweep_coverage_split_tol(x, n, tol));
}

// The split moments: (∫ (1 − t), ∫ t) over T ∩ [0, 1/2] and over T ∩ [1/2, 1].
vec4 sweep_coverage_split(vec2 x, uint n)
{
    return sweep_coverage_split_tol(x, n, sweep_tolerance(n));
}

// (i0, i1) = (∫_T (1 − t) dt, ∫_T t dt), T = { t in [0, 1] : x in P(t) }.
vec2 sweep_coverage(vec2 x, uint n) { return sweep_fold(sweep_coverage_split(x, n)); }

// (∫_u^v (1 − t) A dt, ∫_u^v t A dt).
vec2 sweep_moments(vec3 coef, float u, float v)
{
    float fa_v = v * (coef.x + v * (coef.y / 2.0 + v * coef.z / 3.0));
    float fa_u = u * (coef.x + u * (coef.y / 2.0 + u * coef.z / 3.0));
    float ft_v = v * v * (coef.x / 2.0 + v * (coef.y / 3.0 + v * coef.z / 4.0));
    float ft_u = u * u * (coef.x / 2.0 + u * (coef.y / 3.0 + u * coef.z / 4.0));
    vec2 m;
    m.y = ft_v - ft_u;
    m.x = (fa_v - fa_u) - m.y;
    return m;
}

// (∫_0^1 (1 − t)|A| dt, ∫_0^1 t |A| dt), split at the roots of A in (0, 1).
vec2 sweep_abs_moments(vec3 coef)
{
    float s = max(abs(coef.x), max(abs(coef.y), abs(coef.z)));
    vec3 c = coef;
    if (s > 0.0) c *= 1.0 / s;
    vec2 m = vec2(0.0);
    float u = 0.0;
    for (int piece = 0; piece < 3; piece++) {
        float v = sweep_next_root(c, u), mid = 0.5 * (u + v);
        float sgn = (c.z * mid + c.y) * mid + c.x < 0.0 ? -1.0 : 1.0;
        m += sgn * sweep_moments(coef, u, v);
        if (v >= 1.0) break;
        u = v;
    }
    return m;
}

// (ω_a, ω_b) with ω_a ∫ (1 − t)|A| = Φ_a / 2 and ω_b ∫ t |A| = Φ_b / 2; a side whose weighted
// area is <= SWEEP_SINGULAR_REL · extent² (or not finite) is singular and gets ω = 0.
vec2 sweep_weights_scaled(float phi_a, float phi_b, vec3 coef, float extent)
{
    vec2 m = sweep_abs_moments(coef);
    float floor_area = SWEEP_SINGULAR_REL * extent * extent;
    vec2 omega = vec2(0.0);
    if (phi_a != 0.0 && m.x > floor_area && m.x < 3.0e38) omega.x = 0.5 * phi_a / m.x;
    if (phi_b != 0.0 && m.y > floor_area && m.y < 3.0e38) omega.y = 0.5 * phi_b / m.y;
    return omega;
}

vec2 sweep_weights(float phi_a, float phi_b, vec3 coef)
{
    return sweep_weights_scaled(phi_a, phi_b, coef, 0.0);
}

// The weights (wa, wb) by which a record's split moments m give its deposit
// c_a dot(wa, m) + c_b dot(wb, m): part SWEEP_PART_WHOLE, _START or _END (sweep.h).
void sweep_record_weights(uint part, float omega_a, float omega_b, float omega_end, out vec4 wa,
                          out vec4 wb)
{
    wa = wb = vec4(0.0);
    if (part == SWEEP_PART_START) {
        wa = vec4(0.0, 4.0 * omega_end, 4.0 * omega_a, -4.0 * (omega_end + omega_a));
        wb = vec4(0.0, 0.0, -2.0 * omega_b, 4.0 * omega_b);
    } else if (part == SWEEP_PART_END) {
        wa = vec4(2.0 * omega_a, -4.0 * omega_a, -2.0 * omega_a, 4.0 * omega_a);
        wb = vec4(0.0, 4.0 * omega_b, 4.0 * omega_end, -4.0 * (omega_b + omega_end));
    } else {
        wa = vec4(omega_a, -omega_a, 0.0, 0.0);
        wb = vec4(0.0, omega_b, 0.0, 0.0);
    }
}

// Sample sample_id's point in pixel `pixel` (offsets in [0, 1)²): one cell of a 2 × 2
// stratification (the whole pixel when samples is 1) at a position hashed from the pixel and
// the sample. Unbiased for the pixel's mean, with errors that differ from pixel to pixel
// instead of repeating along an edge; the twin of sweep_jitter in sweep.c.
vec2 sweep_jitter(uvec2 pixel, uint sample_id, uint samples)
{
    uvec2 q = pixel * uvec2(1664525u, 1013904223u) + uvec2(sample_id) * 2654435761u;
    q ^= q.yx >> 16u;
    q *= uvec2(0x7feb352du, 0x846ca68bu);
    q ^= q.yx >> 15u;
    vec2 u = vec2(q & 0xffffu) / 65536.0;
    if (samples <= 1u) return u;
    vec2 cell = vec2(float(sample_id & 1u), float((sample_id >> 1u) & 1u));
    return (cell + u) * 0.5;
}

// ∫_0^1 (clamp(y(s), lo, hi) − lo) ds for y(s) linear from ya to yb; the twin of
// sweep_clamped_mean in sweep.c.
float sweep_clamped_mean(float ya, float yb, float lo, float hi)
{
    float u = min(ya, yb), v = max(ya, yb);
    if (v <= lo) return 0.0;
    if (u >= hi) return hi - lo;
    if (!(v > u)) return u - lo;
    float p = max(u, lo), q = min(v, hi), inv = 1.0 / (v - u);
    return (q - p) * inv * (0.5 * (p + q) - lo) + (v - q) * inv * (hi - lo);
}

// Edge a → b's signed share of the area of polygon ∩ box [lo, hi] (sweep_edge_box_share).
float sweep_edge_box_share(vec2 a, vec2 b, vec2 lo, vec2 hi)
{
    float xa = clamp(a.x, lo.x, hi.x), xb = clamp(b.x, lo.x, hi.x);
    if (!(xa != xb)) return 0.0;
    float inv = 1.0 / (b.x - a.x), dy = b.y - a.y;
    float ya = a.y + dy * ((xa - a.x) * inv), yb = a.y + dy * ((xb - a.x) * inv);
    return (xb - xa) * sweep_clamped_mean(ya, yb, lo.y, hi.y);
}

// Area of the convex polygon P(t) = lerp(A, B, t) inside the box [lo, hi]: the sum of its
// edges' shares; the twin of sweep_polygon_box_area in sweep.c.
float sweep_polygon_box_area(float t, uint n, vec2 lo, vec2 hi)
{
    if (n < 3u || n > uint(SWEEP_MAX_VERTICES)) return 0.0;
    vec2 first = mix(SWEEP_VERTEX_A(0u), SWEEP_VERTEX_B(0u), t), prev = first;
    float sum = 0.0;
    for (uint i = 1u; i < n; i++) {
        vec2 q = mix(SWEEP_VERTEX_A(i), SWEEP_VERTEX_B(i), t);
        sum += sweep_edge_box_share(prev, q, lo, hi);
        prev = q;
    }
    sum += sweep_edge_box_share(prev, first, lo, hi);
    float area = abs(sum);
    return area < 3.0e38 ? area : 0.0;
}

#endif
