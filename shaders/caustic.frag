// The colour a draw record deposits in a pixel, added into the float target (one sample per
// pixel; the shader runs once per pixel). Built three times: as is, for the records evaluated
// at points of the pixel; with CAUSTIC_FLIPPING for those among them whose polygon flips
// through a line focus (their orientation is 0: both orientations are tested);
// and with CAUSTIC_PER_PIXEL for those deposited by exact pixel coverage:
//   analytic sweep  c_a (W_a · m + f_a) + c_b (W_b · m + f_b),  m = sweep_coverage_split(x)
//                   averaged over the pixel's points x (one sweep: W_a · m = ω_a i0 and
//                   W_b · m = ω_b i1; a black end joined to its sweep: sweep_record_weights)
//   flat polygon    c_a w_a (1 - t) + c_b w_b t                (t = 0 unless blending)
#version 460
#extension GL_GOOGLE_include_directive : require

#include "bindings.glsl"

layout(location = 0) flat in uint v_record;
layout(location = 1) flat in float v_t;
layout(location = 2) flat in vec4 v_colour_a;
layout(location = 3) flat in vec4 v_colour_b;
layout(location = 4) flat in vec4 v_origin_spread;
layout(location = 5) flat in uvec4 v_fields;
layout(location = 6) flat in vec4 v_weight_a;
layout(location = 7) flat in vec4 v_weight_b;
layout(location = 0) out vec4 out_colour;

uint g_pa, g_pb, g_edges;
vec2 g_origin;
#define SWEEP_VERTEX_A(i) (plane_vertex(g_pa + (i)) - g_origin)
#define SWEEP_VERTEX_B(i) (plane_vertex(g_pb + (i)) - g_origin)
// The edges the compute pass formed for this sweep (sweeps.comp, write_edges), through their
// texel view (bindings.glsl).
#define SWEEP_EDGE(i)                                                                              \
    sweep_edge(texelFetch(edge_texels, int(g_edges + 2u * (i))),                                   \
               texelFetch(edge_texels, int(g_edges + 2u * (i) + 1u)))
#ifdef CAUSTIC_FLIPPING
#define SWEEP_BOTH_ORIENTATIONS
#endif
#include "sweep.glsl"

#ifdef CAUSTIC_PER_PIXEL
// Records deposited by exact pixel coverage: flat polygons at t (discrete, blend) and the
// two flat polygons of small or still sweeps.
void main()
{
    gpu_sweep rec = sweep_record(v_record);
    g_pa = rec.poly_a;
    g_pb = rec.poly_b;
    g_origin = rec.origin;
    vec2 pixel_lo = pixel_point(floor(gl_FragCoord.xy)) - rec.origin;
    vec2 pixel_hi = pixel_point(floor(gl_FragCoord.xy) + 1.0) - rec.origin;
    vec2 box_lo = min(pixel_lo, pixel_hi), box_hi = max(pixel_lo, pixel_hi);
    float pixel_area = (box_hi.x - box_lo.x) * (box_hi.y - box_lo.y);
    vec3 rgb;
    if (rec.kind == GPU_SWEEP_POLY) {
        float coverage = sweep_polygon_box_area(v_t, rec.vertex_count, box_lo, box_hi);
        rgb = (rec.colour_a.rgb * (rec.colour_a.w * (1.0 - v_t)) +
               rec.colour_b.rgb * (rec.colour_b.w * v_t)) * (coverage / pixel_area);
    } else {
        float a = rec.colour_a.w != 0.0 ? sweep_polygon_box_area(0.0, rec.vertex_count, box_lo, box_hi) : 0.0;
        float b = rec.colour_b.w != 0.0 ? sweep_polygon_box_area(1.0, rec.vertex_count, box_lo, box_hi) : 0.0;
        rgb = (rec.colour_a.rgb * (rec.colour_a.w * a) + rec.colour_b.rgb * (rec.colour_b.w * b)) /
              pixel_area;
    }
    out_colour = vec4(rgb, 0.0);
}
#else
// Records evaluated at points of the pixel: analytic sweeps, and flat polygons too many-sided
// for exact coverage. The integral is the mean over POINTS_PER_PIXEL points, one in each quarter of
// the pixel with 4: for jittered records (their hull grown so that every pixel with a point in
// the sweep is shaded) at positions hashed per pixel (sweep_jitter), for the others (a flat
// share spread over their hull, which is not grown) at fixed ones. With 4 the points are
// evaluated together (sweep_coverage_edges4, each edge loaded once for the four).
// The fields of the record that this shader reads, from the vertex shader.
gpu_sweep record_from_inputs()
{
    gpu_sweep rec;
    rec.colour_a = v_colour_a;
    rec.colour_b = v_colour_b;
    rec.origin = v_origin_spread.xy;
    rec.spread = v_origin_spread.zw;
    rec.poly_a = rec.poly_b = 0u;
    rec.hull_first = v_fields.x;
    rec.vertex_count = v_fields.y;
    rec.kind = v_fields.z;
    rec.hull_count = rec.exact = 0u;
    rec.orientation = uintBitsToFloat(v_fields.w);
    rec.weight_a = v_weight_a;
    rec.weight_b = v_weight_b;
    return rec;
}

layout(constant_id = GPU_SPEC_POINTS_PER_PIXEL) const uint POINTS_PER_PIXEL = 4u;

const vec2 fixed_points[4] =
    vec2[4](vec2(0.375, 0.125), vec2(0.875, 0.375), vec2(0.125, 0.625), vec2(0.625, 0.875));

// The split moments of the record at the pixel: the mean over its points.
vec4 pixel_coverage(gpu_sweep rec)
{
    bool jittered = jittered_record(rec);
    vec2 pixel = floor(gl_FragCoord.xy);
    if (POINTS_PER_PIXEL != 4u) {
        vec2 offset = jittered ? sweep_jitter(uvec2(pixel), 0u, 1u) : vec2(0.5);
        return sweep_coverage_edges_split(pixel_point(pixel + offset) - rec.origin,
                                          rec.vertex_count, 0.0, 0.0);
    }
    vec4 xs, ys, m0, m1, m2, m3;
    for (uint k = 0u; k < 4u; k++) {
        vec2 offset = jittered ? sweep_jitter(uvec2(pixel), k, 4u) : fixed_points[k];
        vec2 x = pixel_point(pixel + offset) - rec.origin;
        xs[k] = x.x;
        ys[k] = x.y;
    }
    sweep_coverage_edges4(xs, ys, rec.vertex_count, 0.0, 0.0, rec.orientation, m0, m1, m2, m3);
    vec4 mean = vec4(0.25);
    return vec4(dot(m0, mean), dot(m1, mean), dot(m2, mean), dot(m3, mean));
}

void main()
{
    gpu_sweep rec = record_from_inputs();
    vec3 rgb;
    if (rec.kind == GPU_SWEEP_POLY) {
        rgb = rec.colour_a.rgb * (rec.colour_a.w * (1.0 - v_t)) +
              rec.colour_b.rgb * (rec.colour_b.w * v_t);
    } else {
        vec4 m = vec4(0.0);
        if (rec.colour_a.w != 0.0 || rec.colour_b.w != 0.0) {
            g_edges = rec.hull_first;
            m = pixel_coverage(rec);
        }
        rgb = rec.colour_a.rgb * (dot(rec.weight_a, m) + rec.spread.x) +
              rec.colour_b.rgb * (dot(rec.weight_b, m) + rec.spread.y);
    }
    out_colour = vec4(rgb, 0.0);
}
#endif
