// Sweep building (DESIGN §6): one invocation per draw record. Record j of a batch with S
// samples is, in analytic and blend modes, the sweep between plane slots j and j + 1 (slot 0
// and slot S + 1 are the virtual black ends, zero flux), or with S = 1 the flat polygon; in
// discrete mode (and for polygons too big for the sweep maths) sample j's flat polygon. Each
// invocation writes its record, its hull and its VkDrawIndirectCommand: no CPU loop.
//
// A sample whose two sweeps are both small is deposited whole by the first of them (shares).
//
// Energy: a sweep's weights make it deposit exactly half of each sample's flux (sweep.glsl);
// a flat polygon deposits Φ / A over its area A; a side whose area vanishes (a focus) is
// spread over the hull or, when the hull vanishes too, splatted into the pixel holding the
// mean of the vertices, divided by the pixel's area (the rule of src/gpu/sweep.h). Records
// smaller than a pixel both ways are splatted the same way.
#version 460
#extension GL_GOOGLE_include_directive : require

#define BINDINGS_WRITE
#include "bindings.glsl"

layout(local_size_x = GPU_WORKGROUP_SIZE) in;

uint g_pa, g_pb;
vec2 g_origin;
#define SWEEP_VERTEX_A(i) (plane_vertex(g_pa + (i)) - g_origin)
#define SWEEP_VERTEX_B(i) (plane_vertex(g_pb + (i)) - g_origin)
#include "sweep.glsl"

// The batch whose records include r (batches are in record order).
uint find_batch(uint r)
{
    uint lo = 0u, hi = pc.batch_count - 1u;
    while (lo < hi) {
        uint mid = (lo + hi + 1u) / 2u;
        if (batch_sweep_first(mid) <= r) lo = mid; else hi = mid - 1u;
    }
    return lo;
}

uint first_instance(uint r) { return pc.mode == GPU_MODE_BLEND ? r * pc.blend_k : r; }

// Point m of P_a ∪ P_b (m < 2n), relative to g_origin: one load, from a chosen index (a CPU
// device would load both sides of a choice between two loads).
vec2 sweep_point(uint m, uint n)
{
    return plane_vertex(m < n ? g_pa + m : g_pb + (m - n)) - g_origin;
}

// Signed area and size of polygon buffer[first ..], relative to its vertex 0.
vec2 polygon_area_extent(uint first, uint n, bool hull)
{
    vec2 p0 = hull ? hulls[first] : plane_vertex(first);
    float area = 0.0, ext = 0.0;
    for (uint i = 1u; i + 1u < n; i++) {
        vec2 a = (hull ? hulls[first + i] : plane_vertex(first + i)) - p0;
        vec2 b = (hull ? hulls[first + i + 1u] : plane_vertex(first + i + 1u)) - p0;
        area += sweep_cross2(a, b);
        ext = max(ext, max(max(abs(a.x), abs(a.y)), max(abs(b.x), abs(b.y))));
    }
    return vec2(0.5 * area, ext);
}

// Gift-wrapping convex hull of P_a ∪ P_b, counter-clockwise, written to hulls[out ..]; its
// vertices are input points, so it contains every P(t). Returns its size, or the bounding
// rectangle's 4 corners should rounding keep it from closing.
uint build_hull(uint n, uint out_first)
{
    uint m = 2u * n, start = 0u;
    vec2 ps = sweep_point(0u, n);
    for (uint k = 1u; k < m; k++) {
        vec2 q = sweep_point(k, n);
        if (q.x < ps.x || (q.x == ps.x && q.y < ps.y)) { start = k; ps = q; }
    }
    uint p = start;
    vec2 pp = ps;
    for (uint h = 0u; h < m; h++) {
        hulls[out_first + h] = pp + g_origin;
        uint q = p + 1u < m ? p + 1u : 0u;
        vec2 pq = sweep_point(q, n);
        for (uint k = 0u; k < m; k++) {
            vec2 pk = sweep_point(k, n);
            float c = sweep_cross2(pq - pp, pk - pp);
            if (c < 0.0 || (c == 0.0 && dot(pk - pp, pk - pp) > dot(pq - pp, pq - pp))) {
                q = k;
                pq = pk;
            }
        }
        if (pq == ps) return h + 1u;
        p = q;
        pp = pq;
    }
    vec2 lo = ps, hi = ps;
    for (uint k = 0u; k < m; k++) {
        vec2 q = sweep_point(k, n);
        lo = min(lo, q);
        hi = max(hi, q);
    }
    hulls[out_first + 0u] = g_origin + lo;
    hulls[out_first + 1u] = g_origin + vec2(hi.x, lo.y);
    hulls[out_first + 2u] = g_origin + hi;
    hulls[out_first + 3u] = g_origin + vec2(lo.x, hi.y);
    return 4u;
}

// Replaces the record's hull with the square of the pixel holding the vertices' mean and
// turns flux (flux_a, flux_b) into irradiance over it. Returns the hull size (0: off-image).
uint splat_pixel(inout gpu_sweep rec, uint n, vec2 flux)
{
    vec2 mean = vec2(0.0);
    for (uint k = 0u; k < 2u * n; k++) mean += sweep_point(k, n);
    mean = g_origin + mean / float(2u * n);
    vec2 pixel = (pc.extent.zw - pc.extent.xy) / vec2(float(pc.width), float(pc.height));
    vec2 cell = floor((mean - pc.extent.xy) / pixel);
    rec.kind = GPU_SWEEP_HULL;
    rec.colour_a.w = 0.0;
    rec.colour_b.w = 0.0;
    rec.spread = flux / (pixel.x * pixel.y);
    if (!(cell.x >= 0.0 && cell.y >= 0.0 && cell.x < float(pc.width) &&
          cell.y < float(pc.height)))
        return 0u;
    vec2 lo = pc.extent.xy + cell * pixel, hi = lo + pixel;
    hulls[rec.hull_first + 0u] = lo;
    hulls[rec.hull_first + 1u] = vec2(hi.x, lo.y);
    hulls[rec.hull_first + 2u] = hi;
    hulls[rec.hull_first + 3u] = vec2(lo.x, hi.y);
    return 4u;
}

// True when every point of P_a ∪ P_b fits in less than a pixel both ways: point sampling would
// hit it in one pixel centre or none, so it is splatted instead (energy kept, position to a
// pixel).
bool sub_pixel(uint n)
{
    vec2 lo = sweep_point(0u, n), hi = lo;
    for (uint k = 1u; k < 2u * n; k++) {
        vec2 q = sweep_point(k, n);
        lo = min(lo, q);
        hi = max(hi, q);
    }
    vec2 pixel = (pc.extent.zw - pc.extent.xy) / vec2(float(pc.width), float(pc.height));
    return all(lessThan(hi - lo, abs(pixel)));
}

uint fan_vertices(uint n) { return n >= 3u ? n : 0u; }

// True when the polygons at plane[pa ..] and plane[pb ..] fit together in a box of at most
// GPU_EXACT_MAX_PIXELS pixels.
bool small_pair(uint pa, uint pb, uint n)
{
    vec2 origin = plane_vertex(pa), lo = vec2(0.0), hi = vec2(0.0);
    for (uint i = 0u; i < n; i++) {
        vec2 qa = plane_vertex(pa + i) - origin, qb = plane_vertex(pb + i) - origin;
        lo = min(lo, min(qa, qb));
        hi = max(hi, max(qa, qb));
    }
    vec2 size = (hi - lo) / abs(pixel_size());
    return size.x * size.y <= GPU_EXACT_MAX_PIXELS;
}

// True when the record's P_a ∪ P_b is small (small_pair).
bool small_record(uint n) { return small_pair(g_pa, g_pb, n); }

// True when P_a = P_b (to float rounding of their size): the sweep deposits (Φ_a + Φ_b) / 2A
// evenly over P, which is the flat polygon's deposit — so no dispersion at N samples renders
// exactly as one sample does.
bool still_record(uint n)
{
    float tol = 1e-6 * sweep_extent(n);
    for (uint i = 0u; i < n; i++)
        if (any(greaterThan(abs(SWEEP_VERTEX_A(i) - SWEEP_VERTEX_B(i)), vec2(tol)))) return false;
    return true;
}

// Makes the record EXACT: each side with flux deposits flux.x (a) and flux.y (b) as a flat
// polygon by exact pixel coverage, over the box of P_a ∪ P_b grown by GPU_BOX_GROWTH pixels.
// False (record untouched) when a side with flux has no area: a focus, for the splat to take.
bool build_exact(inout gpu_sweep rec, uint n, vec2 flux)
{
    vec2 ae_a = polygon_area_extent(g_pa, n, false), ae_b = polygon_area_extent(g_pb, n, false);
    bool singular_a = flux.x != 0.0 && !(abs(ae_a.x) > GPU_SINGULAR_REL * ae_a.y * ae_a.y);
    bool singular_b = flux.y != 0.0 && !(abs(ae_b.x) > GPU_SINGULAR_REL * ae_b.y * ae_b.y);
    if (singular_a || singular_b)
        return false;
    rec.kind = GPU_SWEEP_EXACT;
    rec.colour_a.w = flux.x != 0.0 ? flux.x / abs(ae_a.x) : 0.0;
    rec.colour_b.w = flux.y != 0.0 ? flux.y / abs(ae_b.x) : 0.0;
    rec.spread = vec2(0.0);
    // The box of the sides that deposit (both when neither does).
    uint from = flux.x != 0.0 || flux.y == 0.0 ? 0u : n;
    uint to = flux.y != 0.0 || flux.x == 0.0 ? 2u * n : n;
    vec2 lo = sweep_point(from, n), hi = lo;
    for (uint k = from + 1u; k < to; k++) {
        vec2 q = sweep_point(k, n);
        lo = min(lo, q);
        hi = max(hi, q);
    }
    vec2 pixel = abs(pixel_size());
    lo = g_origin + lo - GPU_BOX_GROWTH * pixel;
    hi = g_origin + hi + GPU_BOX_GROWTH * pixel;
    hulls[rec.hull_first + 0u] = lo;
    hulls[rec.hull_first + 1u] = vec2(hi.x, lo.y);
    hulls[rec.hull_first + 2u] = hi;
    hulls[rec.hull_first + 3u] = vec2(lo.x, hi.y);
    return true;
}

void build_flat(uint r, gpu_batch b, uint s, inout gpu_sweep rec)
{
    vec4 colour = beam_colour(b.beam_first + s); // rgb per unit flux; a: the flux
    uint v = b.vertex_count;
    g_pa = g_pb = rec.poly_a = rec.poly_b = b.plane_first + (s + 1u) * v;
    g_origin = rec.origin = plane_vertex(g_pa);
    rec.colour_a = vec4(colour.rgb, 0.0);
    vec2 ae = polygon_area_extent(g_pa, v, false);
    float area = abs(ae.x);
    // Flat polygons are always deposited by exact pixel coverage (their colour is constant, so
    // that is their box-filtered image), unless too many-sided for the clipper or singular.
    if (v <= GPU_SWEEP_MAX_VERTICES && build_exact(rec, v, vec2(colour.a, 0.0))) {
        draws[r] = uvec4(4u, 1u, 0u, first_instance(r));
    } else if (area > GPU_SINGULAR_REL * ae.y * ae.y && area < 3.0e38 && !sub_pixel(v)) {
        rec.kind = GPU_SWEEP_POLY;
        rec.colour_a.w = colour.a / area;
        draws[r] = uvec4(fan_vertices(v), 1u, 0u, first_instance(r));
    } else {
        uint h = splat_pixel(rec, v, vec2(colour.a, 0.0));
        draws[r] = uvec4(fan_vertices(h), 1u, 0u, first_instance(r));
    }
}

// How far rounding may have moved the record's plane vertices: they come from float rays
// (project.comp) from the casters, near the anchor, to the plane, so their error grows with
// where they land and with the plane's distance from the anchor, whatever the polygon's size;
// the black ends' extrapolation (2 P - Q) triples it. An edge shorter than this has a random
// direction and would cut the plane through its vertex: it must be dead, like one shorter than
// the coincidence tolerance. GPU_PLANE_NOISE_ULPS of the coordinates' magnitude bounds it.
float plane_noise(float reach)
{
    vec2 o = abs(g_origin);
    return GPU_PLANE_NOISE_ULPS * 1.1920929e-7 *
           (max(o.x, o.y) + reach + abs(pc.plane_normal.w));
}

// The sweep's edges for its fragments (sweep_edge_affine), turned by its orientation
// (sweep_edge_oriented), 2 vec4 each at its hull_first; all dead when its tolerance is not
// finite, so that it covers nothing.
void write_edges(gpu_sweep rec, uint v)
{
    float reach = sweep_reach(v), tol = max(sweep_tolerance(v), plane_noise(reach));
    bool ok = tol < 3.0e38;
    for (uint i = 0u; i < v; i++) {
        sweep_edge e = sweep_edge(vec4(0.0), vec4(0.0));
        if (ok) e = sweep_edge_oriented(sweep_edge_affine(v, i, tol, reach), rec.orientation);
        edges[rec.hull_first + 2u * i] = e.k;
        edges[rec.hull_first + 2u * i + 1u] = e.g;
    }
}

// The edges and the hull of an analytic record (its g_pa, g_pb, weights and orientation set),
// and the flat share of its singular parts (flux with no weight: share, per side). One place for
// every kind of analytic record: a CPU device runs each copy of this for all the records of a
// SIMD group when any one of them takes it.
void sweep_hull_tail(uint r, vec2 share, vec2 rest, inout gpu_sweep rec)
{
    uint v = rec.vertex_count;
    write_edges(rec, v);
    uint h = build_hull(v, rec.hull_first);
    if (share != vec2(0.0)) { // each side's singular flux, spread; rest: its other flux
        vec2 ae = polygon_area_extent(rec.hull_first, h, true);
        if (h >= 3u && abs(ae.x) > GPU_SINGULAR_REL * ae.y * ae.y)
            rec.spread = share / abs(ae.x);
        else
            h = splat_pixel(rec, v, share + rest);
    }
    draws[r] = uvec4(fan_vertices(h), 1u, 0u, first_instance(r));
}

// Blend (paper §5.1): K flat polygons at t_k = (k + 1/2)/K, each depositing its share of
// each side's half flux in proportion to (1 - t_k)|A_k| or t_k |A_k|, so energy is exact.
void build_blend(uint r, vec2 phi, inout gpu_sweep rec)
{
    uint v = rec.vertex_count, k_count = pc.blend_k;
    if (small_record(v) && build_exact(rec, v, 0.5 * phi)) {
        draws[r] = uvec4(4u, 1u, 0u, first_instance(r));
        return;
    }
    vec2 moment = vec2(0.0);
    for (uint k = 0u; k < k_count; k++) {
        float t = (float(k) + 0.5) / float(k_count), area = 0.0;
        vec2 p0 = mix(SWEEP_VERTEX_A(0u), SWEEP_VERTEX_B(0u), t);
        for (uint i = 1u; i + 1u < v; i++)
            area += sweep_cross2(mix(SWEEP_VERTEX_A(i), SWEEP_VERTEX_B(i), t) - p0,
                                 mix(SWEEP_VERTEX_A(i + 1u), SWEEP_VERTEX_B(i + 1u), t) - p0);
        moment += abs(0.5 * area) * vec2(1.0 - t, t);
    }
    float ext = sweep_extent(v), floor_area = GPU_SINGULAR_REL * ext * ext;
    if (moment.x + moment.y > floor_area && moment.x + moment.y < 3.0e38 && !sub_pixel(v)) {
        rec.kind = GPU_SWEEP_POLY;
        rec.colour_a.w = moment.x > 0.0 ? 0.5 * phi.x / moment.x : 0.0;
        rec.colour_b.w = moment.y > 0.0 ? 0.5 * phi.y / moment.y : 0.0;
        rec.exact = v <= GPU_SWEEP_MAX_VERTICES ? 1u : 0u;
        draws[r] = uvec4(rec.exact == 1u ? 4u : fan_vertices(v), k_count, 0u, first_instance(r));
    } else {
        uint h = splat_pixel(rec, v, 0.5 * phi);
        draws[r] = uvec4(fan_vertices(h), 1u, 0u, first_instance(r));
    }
}

// True when both sweeps of sample s of batch b (records s and s + 1) are small. They would
// each deposit half of its polygon flat by exact pixel coverage (build_sweep); instead
// record s deposits all of it and record s + 1 none, so the polygon is covered once, over a
// box of its own. Both records decide it alike.
bool shares(gpu_batch b, uint s)
{
    uint v = b.vertex_count, slot = b.plane_first + s * v; // sweep s: slots s and s + 1
    return small_pair(slot, slot + v, v) && small_pair(slot + v, slot + 2u * v, v);
}

// ---- a virtual black end joined to the sweep it extends ----------------------------------
// The black start P_0 = 2 P_1 - P_2 lies as far before P_1 as P_2 lies after it, so the sweep
// from P_0 to P_2 passes P_1 at t = 1/2 and is records 0 and 1 end to end: record 0 deposits
// both through the split moments (sweep_record_weights, SWEEP_PART_START), over the hull of
// P_0 and P_2, with one pass over its edges per pixel where two overlapping hulls took one
// each; record 1 draws nothing. The same at the far end (records S - 1 and S, record S drawing,
// SWEEP_PART_END), for S >= 3 (with 2 samples record 1 takes part in the start). Only where
// both records are plain analytic sweeps and the black end was extrapolated (ends.comp
// translates some), so every other case is built as it is alone.

// What an analytic record is, found once per record with the tests that decide how it is
// built (build_sweep), so that no test is made twice.
struct sweep_plan {
    vec2 phi;    // each side's share of its sample's flux, doubled: half, all or none (shares)
    bool small;  // small_record or still_record: exact pixel coverage, where it has no focus
    bool sub;    // sub_pixel: splatted
};

// The plan of record j of batch b; sets g_pa, g_pb and g_origin to the record's. Only a small
// record shares a sample (shares), so the others' phi is their samples' flux.
sweep_plan plan_sweep(gpu_batch b, uint j)
{
    sweep_plan p;
    uint v = b.vertex_count, last = b.sample_count;
    g_pa = b.plane_first + j * v;
    g_pb = g_pa + v;
    g_origin = plane_vertex(j > 0u ? g_pa : g_pb);
    vec2 flux = vec2(j > 0u ? beam_colour(b.beam_first + j - 1u).a : 0.0,
                     j < last ? beam_colour(b.beam_first + j).a : 0.0);
    bool small = small_record(v);
    vec2 w = vec2(0.5);
    if (small)
        w = vec2(j > 0u && shares(b, j - 1u) ? 0.0 : 0.5, j < last && shares(b, j) ? 1.0 : 0.5);
    p.phi = 2.0 * w * flux;
    p.small = small || still_record(v);
    p.sub = sub_pixel(v);
    return p;
}

// Whether a record with plan p would be drawn over its hull with edges, and so may join: a
// joined record's parts all are.
bool joinable(sweep_plan p) { return p.phi != vec2(0.0) && !p.small && !p.sub; }

// Whether the batch's virtual black end at its start (or its far end) was extrapolated vertex
// by vertex (project.comp; ends.comp translates it where that would not stay convex), so that
// its sweep extends the one beside it. 2 P - Q
// rounds once however it is compiled (2 P is exact), so the test is exact.
bool vertexwise_end(gpu_batch b, bool start)
{
    uint v = b.vertex_count, last = b.sample_count;
    uint end = b.plane_first + (start ? 0u : (last + 1u) * v);
    uint near = b.plane_first + (start ? 1u : last) * v;
    uint far = b.plane_first + (start ? 2u : last - 1u) * v;
    for (uint i = 0u; i < v; i++)
        if (plane_vertex(end + i) != 2.0 * plane_vertex(near + i) - plane_vertex(far + i))
            return false;
    return true;
}

// A sweep record (analytic or blend) from its plan p (analytic mode only): joined, deposited
// by its partner, or on its own. Every analytic one that keeps its hull takes the same code
// after its vertices are chosen: a CPU device runs each copy of a branch's code for all the
// records of a SIMD group when any one of them takes it.
void build_sweep(uint r, gpu_batch b, uint j, sweep_plan p, inout gpu_sweep rec)
{
    uint v = b.vertex_count, last = b.sample_count;
    // The pair of records a black end and its sweep would join: (0, 1) or (S - 1, S). Both
    // decide alike: each tests the other (a few passes over its vertices) and itself.
    uint pair = j <= 1u ? 0u : last - 1u, mate = j == pair ? pair + 1u : pair;
    bool ends = j <= 1u ? last >= 2u : last >= 3u && j + 1u >= last;
    bool joined = pc.mode == GPU_MODE_ANALYTIC && ends && joinable(p) &&
                  joinable(plan_sweep(b, mate)) && vertexwise_end(b, pair == 0u);
    if (joined && (pair == 0u ? j == 1u : j == pair)) {
        draws[r] = uvec4(0u, 0u, 0u, first_instance(r)); // the sweep, in its black end's record
        return;
    }
    bool start = pair == 0u;
    // The joined record runs from P_0 to P_2 (or P_{S-1} to P_{S+1}), its origin on the real
    // sample between them; its colours are the sweep's two samples.
    uint first_slot = joined ? (start ? 0u : last - 1u) : j;
    g_pa = rec.poly_a = b.plane_first + first_slot * v;
    g_pb = rec.poly_b = g_pa + (joined ? 2u : 1u) * v;
    g_origin = rec.origin = plane_vertex(joined ? g_pa + v : j > 0u ? g_pa : g_pb);
    uint beam = joined ? b.beam_first + (start ? 0u : last - 2u) : b.beam_first + j - 1u;
    vec4 a = joined || j > 0u ? beam_colour(beam) : vec4(0.0);
    vec4 c = joined || j < last ? beam_colour(beam + 1u) : vec4(0.0);
    rec.colour_a = vec4(a.rgb, 0.0);
    rec.colour_b = vec4(c.rgb, 0.0);
    if (!joined) {
        if (pc.mode == GPU_MODE_BLEND) {
            build_blend(r, vec2(a.a, c.a), rec);
            return;
        }
        // Each side deposits half of the flux phi gives it, whichever way it is drawn.
        if (p.phi == vec2(0.0)) { // both sides deposited elsewhere, or black
            draws[r] = uvec4(0u, 0u, 0u, first_instance(r));
            return;
        }
        if (p.small && build_exact(rec, v, 0.5 * p.phi)) {
            draws[r] = uvec4(4u, 1u, 0u, first_instance(r));
            return;
        }
        if (p.sub) {
            draws[r] = uvec4(fan_vertices(splat_pixel(rec, v, 0.5 * p.phi)), 1u, 0u,
                             first_instance(r));
            return;
        }
    }
    vec3 coef = sweep_area_quadratic(v);
    float ext = sweep_extent(v);
    rec.orientation = sweep_orientation(coef);
    // A joined record's parts have the areas A(t/2) (the first) and A((1 + t)/2) of its own
    // A(u), u in [0, 1]: the sweep's weights, and the black end's for its one sample.
    vec3 first = vec3(coef.x, 0.5 * coef.y, 0.25 * coef.z);
    vec3 second = vec3(coef.x + 0.5 * coef.y + 0.25 * coef.z, 0.5 * (coef.y + coef.z),
                       0.25 * coef.z);
    vec2 phi = joined ? vec2(a.a, c.a) : p.phi;
    vec2 omega = sweep_weights_scaled(phi.x, phi.y, !joined ? coef : start ? second : first, ext);
    float omega_end = 0.0, end_flux = 0.0;
    vec2 end_side = start ? vec2(1.0, 0.0) : vec2(0.0, 1.0);
    if (joined) {
        end_flux = start ? a.a : c.a;
        vec2 e = sweep_weights_scaled(end_flux * end_side.y, end_flux * end_side.x,
                                      start ? first : second, ext);
        omega_end = start ? e.y : e.x;
    }
    // The flux of the singular parts (a focus), spread over the hull, and of the others.
    vec2 share = 0.5 * (vec2(omega.x == 0.0 ? phi.x : 0.0, omega.y == 0.0 ? phi.y : 0.0) +
                        end_side * (omega_end == 0.0 ? end_flux : 0.0));
    vec2 rest = 0.5 * (phi + end_side * end_flux) - share;
    // w: whether a side has a weight at all (the fragment's test)
    rec.colour_a.w = omega.x + end_side.x * omega_end;
    rec.colour_b.w = omega.y + end_side.y * omega_end;
    sweep_record_weights(!joined ? SWEEP_PART_WHOLE : start ? SWEEP_PART_START : SWEEP_PART_END,
                         omega.x, omega.y, omega_end, rec.weight_a, rec.weight_b);
    sweep_hull_tail(r, share, rest, rec);
}

// Replaces a jittered record's convex, counter-clockwise hull of h points by the smallest
// rectangle that holds it, which has a side along one of its edges (sweep_hull_rectangle in
// sweep.c is its twin before the growth below). Rasterisers shade each triangle's pixel
// blocks on their own, so the hull's fan of h - 2 thin triangles shades a small hull's blocks
// many times over; the rectangle's two shade them about twice, over at most twice the hull's
// area. The rectangle is grown as dilate_hull grows a hull, but tighter: along each of its axes
// by the pixel's half-width in that direction (and a fortieth of a pixel), which is how far a
// point of a pixel can lie from the pixel's centre that way. Returns false, leaving the hull,
// where no edge has a length.
bool enclose_hull(uint first, uint h)
{
    float best = 3.4e38;
    vec2 o = hulls[first], bu = vec2(1.0, 0.0), blo = vec2(0.0), bhi = vec2(0.0);
    for (uint i = 0u; i < h; i++) {
        vec2 e = hulls[first + (i + 1u < h ? i + 1u : 0u)] - hulls[first + i];
        float len = length(e);
        if (!(len > 0.0)) continue;
        vec2 u = e / len, lo = vec2(3.4e38), hi = vec2(-3.4e38);
        for (uint k = 0u; k < h; k++) { // along u and along u turned by +90 degrees
            vec2 d = hulls[first + k] - o, ab = vec2(dot(d, u), d.y * u.x - d.x * u.y);
            lo = min(lo, ab);
            hi = max(hi, ab);
        }
        float area = (hi.x - lo.x) * (hi.y - lo.y);
        if (area < best) {
            best = area;
            bu = u;
            blo = lo;
            bhi = hi;
        }
    }
    if (!(best < 3.4e38)) return false;
    vec2 w = vec2(-bu.y, bu.x), px = abs(pixel_size());
    float margin = 0.025 * max(px.x, px.y);
    vec2 grow = vec2(0.5 * dot(abs(bu), px), 0.5 * dot(abs(w), px)) + margin;
    blo -= grow;
    bhi += grow;
    hulls[first + 0u] = o + bu * blo.x + w * blo.y;
    hulls[first + 1u] = o + bu * bhi.x + w * blo.y;
    hulls[first + 2u] = o + bu * bhi.x + w * bhi.y;
    hulls[first + 3u] = o + bu * blo.x + w * bhi.y;
    return true;
}

// Grows a jittered record's convex, counter-clockwise hull by pc.dilate pixels on every side,
// in place: each vertex moves along the mitre of its two edges' outward normals (the mitre
// polygon contains the grown hull; very sharp corners are capped at 8 times the distance, which
// the hulls of real sweeps never reach). Done here once per vertex, in parallel, rather than in
// the vertex shader.
void dilate_hull(gpu_sweep rec)
{
    uint n = rec.hull_count, first = rec.hull_first;
    vec2 px = abs(pixel_size());
    float reach = pc.dilate * max(px.x, px.y);
    vec2 start = hulls[first], prev = hulls[first + n - 1u], p = start;
    for (uint i = 0u; i < n; i++) {
        vec2 next = i + 1u < n ? hulls[first + i + 1u] : start; // not yet moved
        vec2 e0 = p - prev, e1 = next - p;
        vec2 n0 = length(e0) > 0.0 ? normalize(vec2(e0.y, -e0.x)) : vec2(0.0);
        vec2 n1 = length(e1) > 0.0 ? normalize(vec2(e1.y, -e1.x)) : vec2(0.0);
        if (n0 == vec2(0.0)) n0 = n1;
        if (n1 == vec2(0.0)) n1 = n0;
        hulls[first + i] = p + reach * (n0 + n1) / max(1.0 + dot(n0, n1), 1.0 / 32.0);
        prev = p;
        p = next;
    }
}

// Sweeps evaluated with their edges whose polygon flips through a line focus within [0, 1]
// (orientation 0, sweep_orientation): drawn from their own list by the shader variant that
// tests both orientations (caustic.frag), so the common ones test one.
bool flipping_record(gpu_sweep rec)
{
    return rec.kind == GPU_SWEEP_HULL && rec.orientation == 0.0 &&
           (rec.colour_a.w != 0.0 || rec.colour_b.w != 0.0);
}

void main()
{
    uint r = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x *
             GPU_WORKGROUP_SIZE;
    if (r >= pc.sweep_count) return;
    gpu_batch b = batch_record(find_batch(r));
    uint j = r - b.sweep_first, v = b.vertex_count;
    bool flat_polygon = pc.mode == GPU_MODE_DISCRETE || b.sample_count == 1u ||
                (pc.mode == GPU_MODE_ANALYTIC && v > GPU_SWEEP_MAX_VERTICES);
    gpu_sweep rec;
    rec.colour_a = rec.colour_b = vec4(0.0);
    rec.spread = vec2(0.0);
    rec.vertex_count = v;
    rec.kind = GPU_SWEEP_HULL;
    rec.hull_first = b.hull_first + j * max(2u * v, 4u);
    rec.exact = 0u;
    rec.orientation = 0.0;
    rec.weight_a = rec.weight_b = vec4(0.0);
    if (flat_polygon)
        build_flat(r, b, b.sample_count == 1u ? 0u : j, rec);
    else
        build_sweep(r, b, j, pc.mode == GPU_MODE_ANALYTIC ? plan_sweep(b, j)
                                                          : sweep_plan(vec2(0.0), false, false),
                    rec);
    uint fan = draws[r].x;
    rec.hull_count = rec.kind != GPU_SWEEP_POLY ? fan : 0u;
    if (jittered_record(rec) && rec.hull_count >= 3u) {
        if (rec.hull_count > 4u && enclose_hull(rec.hull_first, rec.hull_count))
            rec.hull_count = draws[r].x = 4u; // grown already
        else
            dilate_hull(rec);
    }
    sweeps[r] = rec;
    if (rec.kind == GPU_SWEEP_HULL && rec.spread != vec2(0.0))
        atomicAdd(counters[GPU_COUNTER_FOCUS], 1u);
    // Three lists over the records, each record in at most one: those deposited by exact pixel
    // coverage (drawn by the per-pixel pipeline), those whose polygon flips (drawn by the
    // variant that tests both orientations), and the rest, evaluated at points of the pixel.
    // The list goes in the command's firstVertex, for compact.comp.
    uvec4 args = draws[r];
    bool per_pixel = rec.kind == GPU_SWEEP_EXACT || (rec.kind == GPU_SWEEP_POLY && rec.exact == 1u);
    draws[r].z = args.x < 3u || args.y == 0u ? GPU_LIST_NONE
               : per_pixel                   ? GPU_LIST_PIXEL
               : flipping_record(rec)        ? GPU_LIST_FLIP
                                             : GPU_LIST_POINTS;
}
