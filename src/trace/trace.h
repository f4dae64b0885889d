/* The exact CPU beam tracer (DESIGN §4): a scene and a set of wavelength samples in,
 * exit beams grouped into batches out.
 *
 *     trace_result r = {0};
 *     trace_desc desc = { .scene = &s, .samples = &samples };   // zero = defaults
 *     if (trace_run(&desc, &r, &d) != CX_OK) ...
 *     ... use r.beams, r.batches, r.batch_vertices ...
 *     trace_result_free(&r);
 *
 * trace_run may be called again on the same result to reuse its storage (the viewer does,
 * every time the light moves). Fluxes are luminous: the light's spectrum weighted by ȳ,
 * in the light's units × m² (lux · m² = lumen for a directional light).
 *
 * What is exact and what is not: for a directional light and convex casters the beams are
 * parallel and their footprints, Fresnel splits (with Stokes polarisation) and Beer–Lambert
 * integrals across each beam are exact, and incident = exit + absorbed + cut off to rounding.
 * The per-wavelength attenuation is derived from the RGB attenuationColor (an approximation,
 * see trace.c). The surrounding medium has n = 1; casters do not shadow each other.
 * depth = the number of interactions inside a path (the entry refraction not counted); the
 * external reflection at entry is an exit beam with the path "R<face>". */
#ifndef CAUSTICS_TRACE_H
#define CAUSTICS_TRACE_H

#include <stdbool.h>
#include <stdint.h>

#include "common/diag.h"
#include "common/vec3.h"
#include "optics/optics.h"
#include "scene/scene.h"

#define TRACE_DEFAULT_DEPTH 8
/* Of each sample's own incident flux: what 1e-6 of the whole cuts from the mean sample at N = 3. */
#define TRACE_DEFAULT_MIN_FLUX 3e-6
/* A face that lets in little of its sample's flux has its beams cut at min_flux times this
 * many times its own flux instead: at the default, a beam under 0.9 % of what its face let in.
 * The faces of a finely tessellated caster each let in a sliver, under the sample-wide cut-off
 * from the start; with this they keep their light, as the few faces of a gem do. */
#define TRACE_FACE_WEIGHT 3000.0
/* min_flux_auto: the most of the incident flux the flux cut-off may take, and the lowest
 * cut-off it tries. */
#define TRACE_AUTO_DIM_SHARE 1e-3
#define TRACE_AUTO_MIN_FLUX 1e-12
/* The default cut-off whose pass spends the beam budget is raised by this factor (√10), at
 * most TRACE_FIT_RAISES times, until the beams fit (trace_run). */
#define TRACE_FIT_FACTOR 3.1622776601683795
#define TRACE_FIT_RAISES 4
#define TRACE_DEFAULT_MAX_BEAMS 1000000L /* with TRACE_BYTES_PER_BEAM: 1 GB of results at most */
/* The memory a budget of one beam allows the kept results (trace_desc.max_beams): beams with
 * long paths or many-sided polygons take more of it than others. */
#define TRACE_BYTES_PER_BEAM 1024L
#define TRACE_MAX_DEPTH 1000
/* The pass trace_desc.progress is called with while the beams are batched. */
#define TRACE_PROGRESS_BATCHING (-1)
#define TRACE_MAX_THREADS 64

typedef struct trace_desc {
    const scene *scene;
    const optics_samples *samples; /* wavelength samples, with their colour weights */
    const optics_ior_model *ior;   /* [caster_count] overrides; NULL = from the materials */
    int depth;                     /* 0 → TRACE_DEFAULT_DEPTH: interactions inside per path */
    double min_flux;               /* 0 → default; < 0 → no cut-off. Relative to the
                                      incident flux of the beam's own wavelength sample, so
                                      each sample is cut alike whatever N is, or to
                                      TRACE_FACE_WEIGHT times the flux its entry face let in
                                      where that is less; applies to every beam, inside or
                                      exiting */
    bool min_flux_auto;            /* true: min_flux (or the default) is where the cut-off
                                      starts; the run is traced again with it ten times lower
                                      until it takes at most TRACE_AUTO_DIM_SHARE of the
                                      incident flux (dim_flux), down to TRACE_AUTO_MIN_FLUX;
                                      a pass that spends the budget ends it, and the one
                                      before it is the result */
    bool polarization_off;         /* true: unpolarised averages at every interface */
    long max_beams;                /* 0 → default: the most exit beams kept, and the most
                                      memory they may take, TRACE_BYTES_PER_BEAM per beam
                                      (deep paths take more than a shallow one's share);
                                      what would come after is cut off (the tracer is
                                      depth first, so a spent budget cuts later faces and
                                      samples; at the default min_flux the cut-off is
                                      raised instead, see TRACE_FIT_FACTOR). The default
                                      is TRACE_DEFAULT_MAX_BEAMS, lowered to what a quarter
                                      of the physical memory holds */
    bool plane_only;               /* true: exit beams that miss the plane are counted (in
                                      exit_flux and missed_plane) but not kept, nor batched:
                                      all a render needs */
    int threads;                   /* 0 or 1: trace on the calling thread; more: the
                                      (caster, sample, face) pairs go to that many threads,
                                      each taking the next one when it is free. The beams
                                      and batches are the same; the energy totals agree to
                                      rounding */
    /* Called now and then on the calling thread while the beams are traced, with the pass
     * (0, or more with min_flux_auto), its cut-off, and the share of the casters' faces
     * taken in it; then while the kept beams are grouped into batches, with the pass
     * TRACE_PROGRESS_BATCHING, the run's cut-off and the share of the beams batched; NULL →
     * not called. */
    void (*progress)(void *user, int pass, double min_flux, double done);
    void *progress_user;
} trace_desc;

/* One event of a path: the face and what happened there. */
typedef struct trace_event {
    int32_t face;
    int32_t kind; /* 'T' refraction through, 'R' reflection at */
} trace_event;

/* An exit beam: a convex polygon on its exit face, counter-clockwise seen from outside the
 * object, leaving along dir. optical_path is the geometric path length inside, averaged over
 * the beam's cross-section (0 for an external reflection). */
typedef struct trace_beam {
    int32_t sample; /* wavelength sample index */
    int32_t caster;
    int32_t batch;        /* index into trace_result.batches */
    int32_t vertex_first; /* into trace_result.vertices */
    int32_t vertex_count;
    int32_t event_first; /* into trace_result.events: the path signature */
    int32_t event_count;
    bool reaches_plane;
    vec3 dir;            /* unit, world space */
    double flux;         /* luminous flux carried */
    double stokes[4];    /* S0 = flux */
    double optical_path; /* length travelled inside, world units */
} trace_beam;

/* A batch: exit beams with one path signature in consecutive samples sample_first ..
 * sample_first + sample_count − 1 (DESIGN §4.4). Their polygons have matched vertices:
 * batch_vertices[vertex_first + s * vertex_count + i] is vertex i of the beam of sample
 * sample_first + s (degenerate, repeated vertices where one neighbour lacks a label). The
 * samples just outside the run are the virtual black ends; the GPU extrapolates them. */
typedef struct trace_batch {
    int32_t sample_first;
    int32_t sample_count;
    int32_t vertex_count; /* per sample, after matching */
    int32_t vertex_first; /* into trace_result.batch_vertices */
    int32_t beam_first;   /* beams of the batch are beams[beam_first + s], s < sample_count */
} trace_batch;

typedef struct trace_stats {
    double incident_flux; /* intercepted by the casters' silhouettes, before any reflection */
    double exit_flux;     /* Σ exit beam flux (external reflections included) */
    double plane_flux;    /* the part of exit_flux whose beams reach the plane */
    double absorbed_flux; /* Beer–Lambert inside */
    double cutoff_flux;   /* depth, min-flux, beam-budget and sliver cut-offs */
    long beams, batches;  /* exit beams kept (with plane_only, those reaching the plane) */
    long cut_by_depth, cut_by_flux, cut_by_budget;
    int traced_samples; /* 1 when the material has no dispersion, whatever N was asked */
    double trace_ms;
    long cut_by_sliver;    /* pieces too thin to trace (area ≤ 1e-15 of their parent's) */
    long missed_plane;     /* exit beams that do not reach the plane */
    long batch_splits;     /* runs split because neighbours' edge orders could not be matched */
    double energy_error;   /* |incident − exit − absorbed − cutoff| / incident */
    long flood_fallbacks;  /* beams whose pieces needed a clip by every face (see trace_beam.c) */
    double uncovered_flux; /* part of cutoff_flux: beam parts no face receives (cracks between
                              faces planar only to float precision; rounding of the coverage) */
    double budget_flux;    /* part of cutoff_flux: what the beam budget (max_beams) cut */
    /* The other parts of cutoff_flux, by cause (with uncovered_flux and budget_flux they sum
     * to it, to rounding): the beams cut by depth, by the flux cut-off (min_flux), and the
     * pieces too thin to trace */
    double depth_flux, dim_flux, sliver_flux;
    double min_flux;     /* the cut-off the result was traced with (0: none) */
    int min_flux_passes; /* the passes that took (more than 1 with min_flux_auto) */
    bool min_flux_raised; /* the default cut-off spent the budget and was raised to min_flux */
    long max_beams;        /* the budget the run had (the default is derived from memory) */
    long max_bytes;        /* the memory that budget allows (max_beams × TRACE_BYTES_PER_BEAM) */
} trace_stats;

typedef struct trace_result {
    int beam_count, beam_capacity;
    trace_beam *beams; /* grouped by batch, in sample order inside a batch */
    int vertex_count, vertex_capacity;
    vec3 *vertices; /* beams' own polygons, world space, each at its beam's vertex_first */
    int event_count, event_capacity;
    trace_event *events; /* beams' paths, each at its beam's event_first */
    int batch_count, batch_capacity;
    trace_batch *batches;
    int batch_vertex_count, batch_vertex_capacity;
    vec3 *batch_vertices;
    trace_stats stats;
    struct trace_scratch *scratch; /* reused between runs */
} trace_result;

/* The processors online, within [1, TRACE_MAX_THREADS]: a trace_desc.threads for callers
 * that want the whole machine. */
int trace_cpu_count(void);
/* Traces every caster (convex, closed) under the scene's light (directional only: point and
 * spot lights fail with CX_INPUT). Casters are traced independently of each other. */
cx_status trace_run(const trace_desc *desc, trace_result *r, cx_diag *d);
/* The checks trace_run starts with, alone: CX_INPUT with trace_run's message when it would
 * refuse the scene (a caster that is not closed and convex, a point or spot light...). */
cx_status trace_check(const trace_desc *desc, cx_diag *d);
/* True when some caster's result depends on the wavelength: n(λ) not constant (iors: the
 * [caster_count] models, NULL = from the materials), or a coloured volume attenuation.
 * When false, one wavelength sample carrying the whole spectrum is exact. */
bool trace_needs_dispersion(const scene *s, const optics_ior_model *iors);
void trace_result_free(trace_result *r);
/* The pairs of neighbouring samples in r's batches whose blends (1 − t) P_a + t P_b,
 * t ∈ [0, 1], are not all convex: checked on the plane where every beam of the batch reaches
 * it (that is where the GPU blends them), else on the first beam's exit face. A diagnostic,
 * formed on demand: a non-convex blend is still drawn whole (the GPU rasterises the hull of
 * P_a ∪ P_b), only its sweep's edge test is approximate near the dent. -1 when out of memory. */
long trace_nonconvex_blends(const trace_result *r, const scene_plane *plane);
/* Writes a path signature such as "T3 R5 T2" into buf; returns buf. */
const char *trace_path_string(const trace_result *r, const trace_beam *b, char *buf, int size);

#endif
