/* Internals of the beam tracer shared by its source files (not part of the public API).
 *
 * trace.c      the run: checks, materials, per caster and sample, energy totals
 * trace_beam.c entry, cutting beams into pieces, Fresnel splits, exit beams
 * trace_geom.c 2-D convex clipping with edge labels, areas, the exponential integral
 * trace_batch.c grouping of exit beams into batches and the vertex matching
 * trace_store.c growable arrays, the result's storage, path strings */
#ifndef CAUSTICS_TRACE_INTERNAL_H
#define CAUSTICS_TRACE_INTERNAL_H

#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

#include "trace/trace.h"

/* An edge label names the constraint that made a polygon edge: edge j of the face met at
 * event e of the path (event 0 = the entry face). Labels are unique within one path, so they
 * identify "the same" edge in the beams of different wavelengths. */
#define TRACE_LABEL(event, edge) ((int32_t)(((uint32_t)(event) << 16) | (uint32_t)(edge)))
#define TRACE_MAX_FACE_EDGES 65535
/* Slots of the seed cache (trace_scratch.seed_keys): 2^TRACE_SEED_BITS. */
#define TRACE_SEED_BITS 16
#define TRACE_SEED_SLOTS (1 << TRACE_SEED_BITS)

/* A vertex of a beam polygon in cross-section coordinates, with the label of the edge that
 * starts at this vertex. */
typedef struct trace_pt2 {
    double x, y;
    int32_t label;
} trace_pt2;

/* An affine function of the cross-section coordinates, c + gx x + gy y: the geometric path
 * length travelled inside is one across a parallel beam, so a beam carries it as three
 * numbers instead of a value per vertex. */
typedef struct trace_affine {
    double c, gx, gy;
} trace_affine;

static inline double trace_affine_at(trace_affine a, double x, double y)
{
    return a.c + a.gx * x + a.gy * y;
}

/* A vertex of a beam polygon in space (caster-local coordinates). */
typedef struct trace_vtx {
    vec3 p;
    int32_t label;
} trace_vtx;

/* Neumaier's compensated sum: the energy balance closes to rounding of the final sum, not
 * to the rounding of millions of additions. */
typedef struct trace_sum {
    double sum, comp;
} trace_sum;

static inline void trace_sum_add(trace_sum *s, double v)
{
    double t = s->sum + v;
    if (fabs(s->sum) >= fabs(v))
        s->comp += (s->sum - t) + v;
    else
        s->comp += (v - t) + s->sum;
    s->sum = t;
}
static inline double trace_sum_value(const trace_sum *s)
{
    return s->sum + s->comp;
}

/* The memory a result's exit beams keep once batched, which the budget counts: each beam
 * with its batch and its sort keys; each polygon vertex with its label and its copy in the
 * batch; each path event. */
static inline long trace_kept_bytes(const trace_result *r)
{
    long keys = (long)(sizeof(int32_t) + 3 * sizeof(uint64_t)); /* order, hash, two radix keys */
    return (long)r->beam_count * ((long)sizeof(trace_beam) + (long)sizeof(trace_batch) + keys) +
           (long)r->vertex_count * (2 * (long)sizeof(vec3) + (long)sizeof(int32_t)) +
           (long)r->event_count * (long)sizeof(trace_event);
}

/* One step of the FNV-1a hash: h extended by the 32-bit value v. */
static inline uint64_t trace_fnv1a(uint64_t h, uint32_t v)
{
    return (h ^ v) * 1099511628211ull;
}

/* Grows *p (elements of `size` bytes, capacity *cap) to hold at least `need`; false when out
 * of memory or the count would overflow an int. The check is inline: the hot loop calls it
 * for every beam, and it almost never has to grow. */
bool trace_grow_slow(void **p, int *cap, long need, size_t size);
static inline bool trace_grow(void **p, int *cap, long need, size_t size)
{
    return need <= *cap || trace_grow_slow(p, cap, need, size);
}

/* ---- geometry (trace_geom.c) ---------------------------------------------------------- */

/* Keeps the part of the convex polygon in[0..n) (counter-clockwise) left of the directed line
 * a → b, points within distance tol of it included; the edge made along the line gets
 * `label`. out must hold n + 1 vertices. Returns the result's vertex count, or -1 when the
 * whole polygon is inside (out is not written: in is the result). */
int trace_clip_halfplane(const trace_pt2 *in, int n, double ax, double ay, double bx, double by,
                         int32_t label, double tol, trace_pt2 *out);
/* Copies in[0..n) to out less the vertices whose outgoing edge is shorter than tol; returns
 * the new count. out may be in (in place). */
int trace_polygon_clean(const trace_pt2 *in, int n, double tol, trace_pt2 *out);
/* Signed area (counter-clockwise positive). */
double trace_polygon_area(const trace_pt2 *p, int n);
/* ∫ exp(−kappa · path) dA over the polygon, path being the affine function `path` (kappa ≥ 0);
 * kappa = 0 gives the area. Also the area-weighted mean of path in *mean_path when not NULL. */
double trace_polygon_transmitted(const trace_pt2 *p, int n, double kappa, trace_affine path,
                                 double *mean_path);
/* ∫_T exp(f) dA / area(T) for f affine on a triangle with vertex values f0, f1, f2: twice the
 * second divided difference of exp, with a series where the values are close. */
double trace_exp_mean_triangle(double f0, double f1, double f2);

/* optics_stokes_rotate by the angle φ given as cos φ = c, sin φ = s (the new s axis is
 * c·s_old + s·p_old), without atan2 and sincos: (S1, S2) turn by −2φ. (c, s) need not be
 * normalised. */
optics_stokes trace_stokes_turn(optics_stokes in, double c, double s);

/* ---- batches (trace_batch.c) ---------------------------------------------------------- */

/* Sorts the exit beams into batches and writes the matched vertices. `labels` runs parallel
 * to r->vertices. Reports its progress to desc->progress (TRACE_PROGRESS_BATCHING, with the
 * run's cut-off, r->stats.min_flux). */
cx_status trace_build_batches(trace_result *r, const int32_t *labels, const trace_desc *desc,
                              cx_diag *d);

/* A piece of a beam cut out by one target face (a "virtual facet"). */
typedef struct trace_piece {
    int face;
    int first, count; /* in trace_scratch.pts */
    double pre;       /* ∫ attenuation at the start of the segment over the cross-section */
    double post;      /* the same at its end, on the target face */
    double area;      /* of its cross-section */
    trace_affine path; /* path length at the end, on the target face */
    double mean_path; /* area-weighted mean path length at the end; NAN until needed */
    double lift[3];   /* distance along the beam to the face's plane: [0] + x [1] + y [2] */
    bool sliver;      /* too thin to carry on: its flux is counted as cut off */
} trace_piece;

/* A polyhedron edge by its vertex pair, for finding the face across it. */
typedef struct trace_edge {
    int32_t lo, hi, slot, face;
} trace_edge;

/* A worker's result (trace_parallel.c) on cache lines of its own: the workers update their
 * counts at every beam, and results sharing a line make the cores pass it back and forth.
 * 128 bytes: a line and the neighbour that x86 prefetchers fetch with it. */
#define TRACE_CACHE_LINE 128
typedef struct trace_worker_result {
    _Alignas(TRACE_CACHE_LINE) trace_result r;
} trace_worker_result;

/* Scratch kept in trace_result between runs. */
typedef struct trace_scratch {
    trace_piece *pieces; /* used as a stack */
    int piece_count, piece_capacity;
    double *plane_d; /* the caster's face planes relative to its centre */
    int plane_capacity;
    int32_t *neighbour; /* per face-vertex slot: the face across the edge starting there */
    int neighbour_capacity;
    vec3 *edge_out; /* per face-vertex slot: unit vector in the face's plane, out of that edge */
    int edge_out_capacity;
    double *edge_offset; /* per slot: edge_out · the edge's first vertex */
    int edge_offset_capacity;
    trace_edge *edges; /* for building neighbour */
    int edge_capacity;
    int32_t *edge_start; /* per vertex + 1: where its edges begin in edges (by lower vertex) */
    int edge_start_capacity;
    int32_t *stamp, *queue; /* per face: flood-fill marks and queue */
    int32_t stamp_now;
    int stamp_capacity;
    int32_t *vstamp; /* per vertex: projected for the beam with this stamp */
    int vstamp_capacity;
    /* Where the walks start (trace_beam.c): per cell of a cube map of directions u
     * (radial_side² cells on each of its 6 sides), the face where the ray from radial_centre
     * (the mean of the vertices, inside) along u leaves; radial_radius is the distance from
     * there to the farthest vertex. */
    int32_t *radial;
    int radial_capacity, radial_side;
    vec3 radial_centre;
    double radial_radius;
    /* The caster the set-up above is for (trace.c, setup_caster): a hash of its geometry, and
     * what the tracer takes from it; valid once a set-up has finished. */
    uint64_t setup_key;
    vec3 setup_origin;
    double setup_scale;
    int setup_max_face_vertices;
    bool setup_valid;
    /* The seed face of the last beam traced along each path, direct mapped by a hash of the
     * path (TRACE_SEED_SLOTS, 0 = empty): the beams of the other wavelength samples take the
     * same paths, and their floods start at that face. Every caster's run starts the hashes
     * from its own root, so older entries do not match and nothing has to be cleared. */
    uint64_t *seed_keys;
    int32_t *seed_faces;
    uint64_t seed_root, seed_runs;
    vec3 *face_centre;   /* relative to the caster's centre */
    double *face_radius; /* every vertex of the face lies within it of face_centre */
    int face_capacity;
    trace_pt2 *pts; /* cross-section polygons, used as a stack */
    int pt_count, pt_capacity;
    trace_vtx *vtx; /* beam polygons in space, used as a stack */
    int vtx_count, vtx_capacity;
    trace_pt2 *clip_a, *clip_b; /* ping-pong clip buffers */
    int clip_capacity;
    double *proj; /* caster vertices projected onto the current cross-section (x, y pairs) */
    int proj_capacity;
    double *face_xy; /* one face's projected polygon, its first vertex repeated at the end */
    int face_xy_capacity;
    vec3 *local; /* caster vertices relative to the caster's centre */
    int local_capacity;
    trace_event *path; /* the path of the beam being traced */
    int path_capacity;
    int32_t *labels; /* parallel to trace_result.vertices */
    int label_capacity;
    /* batch building */
    int32_t *order;
    uint64_t *hash, *keys, *keys_tmp; /* keys: the radix sort's (trace_batch.c) */
    int order_capacity;
    int32_t *merged; /* three label cycles: the batch's, a merge target, one beam's */
    double *merged_angle;
    int merged_capacity;
    int32_t *match;
    int match_capacity;
    /* the parallel run (trace_parallel.c): a result per worker thread after the first (which
     * traces into the run's own), kept between runs */
    trace_worker_result *workers;
    int worker_count;
} trace_scratch;

/* ---- the run (trace.c) and the beams (trace_beam.c) ----------------------------------- */

/* The budget of a parallel run (trace_parallel.c), shared by its workers: the beams and the
 * trace_kept_bytes that each has published of what it keeps, every TRACE_PUBLISH_BEAMS beams.
 * A worker counts its own and the others' published against the whole budget, which never
 * overestimates the run's total: so where the run keeps fewer beams than the budget, no
 * worker cuts any. */
#define TRACE_PUBLISH_BEAMS 1024
typedef struct trace_shared_budget {
    _Alignas(TRACE_CACHE_LINE) atomic_long beams;
    atomic_long bytes;
} trace_shared_budget;

/* The state of one trace_run. */
typedef struct trace_tracer {
    const trace_desc *desc;
    trace_result *r;
    trace_scratch *s;
    const scene_polyhedron *poly;
    vec3 origin; /* caster centre: geometry is done relative to it */
    int caster, sample, depth, max_face_vertices;
    double n_in;     /* refractive index inside, at this sample */
    double kappa;    /* attenuation coefficient at this sample, per world unit */
    /* The absolute cut-off of the current sample: min_flux times that sample's incident flux,
     * which is its luminous share times the flux per unit share. */
    double flux_min, flux_min_per_luminance;
    double flux_cut; /* the cut-off of the current face's beams: flux_min, or less (trace_pair) */
    double min_flux; /* the run's cut-off (the share), and its pass, for desc->progress */
    int pass;
    /* the budget: the most beams kept, and the most trace_kept_bytes; in a parallel run, the
     * run's, shared with the other workers (NULL otherwise), and what this one published */
    long max_beams, max_bytes;
    trace_shared_budget *shared;
    long published_beams, published_bytes;
    double scale; /* the caster's bounding-box diagonal */
    vec3 e1, e2;  /* cross-section basis of the beam being cut */
    bool polarized;
    scene_plane plane;
    trace_sum incident, exit, on_plane, absorbed, cutoff;
    trace_stats *st;
    cx_status status; /* CX_RUNTIME once an allocation failed */
} trace_tracer;

static inline bool trace_out_of_memory(trace_tracer *tr)
{
    tr->status = CX_RUNTIME;
    return false;
}

/* Reports a pass's progress (desc->progress): `done` of the casters' faces taken. Only the
 * calling thread's tracer reports. */
static inline void trace_report(const trace_tracer *tr, double done)
{
    if (tr->desc->progress)
        tr->desc->progress(tr->desc->progress_user, tr->pass, tr->min_flux, done);
}

/* Lit face f of the current caster receives `flux`: its external reflection leaves, the
 * refracted beam is traced through the caster. */
void trace_enter_face(trace_tracer *tr, int f, vec3 light, double flux);
/* Builds the cube map of walk starts (trace_scratch.radial) of the current caster, once its
 * neighbours are known; false when out of memory. */
bool trace_build_radial(trace_tracer *tr);
/* Makes caster c the tracer's current one (trace.c); false when out of memory. */
bool trace_begin_caster(trace_tracer *tr, int c);
/* Traces lit face f of the current caster in sample k; e is the light's luminous irradiance.
 * A run on one thread traces the pairs caster by caster, face by face, each face's samples in
 * order: the order in which the budget's cut is defined. */
void trace_pair(trace_tracer *tr, int k, int f, vec3 light, double e);
/* Empties a result for a new run, keeping its storage (trace.c). */
void trace_reset_result(trace_result *r);

/* ---- the parallel run (trace_parallel.c) ------------------------------------------------ */

/* Traces every caster's (sample, face) pairs on `threads` workers (the calling thread the
 * first), each taking the next face not yet taken with all its samples, and gathers their
 * beams into tr's result, which the first worker traces into (before trace_build_batches puts
 * them in order), their sums and counts into tr. False when the run must be redone on one
 * thread, pair by pair in order (caster, face, sample): several workers together reached the
 * budget, whose cut depends on the order of the whole run (tr's result then holds the first
 * worker's beams, to be emptied for the redo; tr->status says whether memory ran out). But
 * with give_up, where they kept more beams than the budget holds, so that the run in order
 * would certainly cut some, it is not redone: it returns true with the result incomplete,
 * the energy sums and counts partial and cut_by_budget > 0, for a run that only needs to
 * know the budget is spent (trace_run, which then traces at another cut-off). A lone worker
 * takes the pairs in that order: its result is the run's, budget spent or not. */
bool trace_parallel(trace_tracer *tr, int threads, vec3 light, double e, bool give_up);

#endif
