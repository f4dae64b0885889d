/* Running the Monte Carlo reference: batches of blocks of photons on threads.
 *
 * Determinism: the photons are cut into batches and the batches into blocks of at most
 * MC_BLOCK_PHOTONS, by the photon count alone; block k draws from its own random stream
 * (seed, k). Splats are added as 64-bit fixed-point integers, whose sums do not depend on
 * the order, and the per-block fluxes are reduced in block order: the image is the same bit
 * for bit whatever the number of threads.
 *
 * Noise: each batch b, of n_b photons, on its own is an unbiased estimate x_b = y_b N / n_b
 * of the whole image; the result is their mean, and its standard error comes from their
 * scatter, sqrt(Σ (x_b − x̄)² / (B (B − 1))). */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mc/mc_internal.h"

#define MC_BLOCK_PHOTONS 4096
#define MC_PILOT_PHOTONS 16384
#define MC_PILOT_STREAM UINT64_MAX
/* One photon's largest colour component is below 2^24 fixed-point units. */
#define MC_FIXED_UNITS 16777216.0

typedef struct block_stats {
    double plane, image, absorbed, cutoff, missed; /* in units of the mean photon's flux */
    long long plane_photons;
    double bounds[4];
} block_stats;

typedef struct mc_job {
    const mc_world *w;
    uint64_t seed;
    int width, height;
    double extent[4];
    double units_per_colour;   /* fixed-point units per unit of a photon's relative colour */
    _Atomic long long *acc;    /* [3 W H] this batch's splats, fixed point */
    long long block_first;     /* global index of the batch's first block */
    long long block_count;
    long long batch_photons;
    atomic_llong next_block;
    block_stats *stats;        /* [block_count] */
    long long photons_before;  /* in the batches before this one */
    long long photons;         /* in all of them */
    void (*progress)(void *user, long long started, long long total);
    void *progress_user;
} mc_job;

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* Pixel index of plane point (u, v), or −1 outside the extent. */
static long pixel_of(const mc_job *j, double u, double v)
{
    double x = (u - j->extent[0]) / (j->extent[2] - j->extent[0]) * j->width;
    double y = (v - j->extent[1]) / (j->extent[3] - j->extent[1]) * j->height;
    if (!(x >= 0.0 && x < j->width && y >= 0.0 && y < j->height))
        return -1;
    return (long)y * j->width + (long)x;
}

static void splat(mc_job *j, block_stats *st, const mc_outcome *o)
{
    double lum = o->throughput * o->xyz[1];
    st->plane += lum;
    st->plane_photons++;
    st->bounds[0] = fmin(st->bounds[0], o->u), st->bounds[1] = fmin(st->bounds[1], o->v);
    st->bounds[2] = fmax(st->bounds[2], o->u), st->bounds[3] = fmax(st->bounds[3], o->v);
    long px = pixel_of(j, o->u, o->v);
    if (px < 0)
        return;
    st->image += lum;
    double rgb[3];
    optics_xyz_to_linear_srgb(o->xyz, rgb);
    for (int c = 0; c < 3; c++) {
        long long q = llround(rgb[c] * o->throughput * j->units_per_colour);
        atomic_fetch_add_explicit(&j->acc[3 * px + c], q, memory_order_relaxed);
    }
}

static void run_block(mc_job *j, long long k)
{
    long long first = k * MC_BLOCK_PHOTONS;
    long long count = j->batch_photons - first;
    if (count > MC_BLOCK_PHOTONS)
        count = MC_BLOCK_PHOTONS;
    block_stats st = {.bounds = {INFINITY, INFINITY, -INFINITY, -INFINITY}};
    mc_rng rng;
    mc_rng_seed(&rng, j->seed, (uint64_t)(j->block_first + k));
    for (long long i = 0; i < count; i++) {
        mc_outcome o;
        mc_photon_trace(j->w, &rng, &o);
        double lum = o.xyz[1];
        st.absorbed += o.absorbed * lum;
        st.cutoff += o.cutoff * lum;
        st.missed += o.missed * lum;
        if (o.reached_plane)
            splat(j, &st, &o);
    }
    j->stats[k] = st;
}

/* Runs blocks until none is left; the calling thread also reports progress. */
static void work(mc_job *j, bool report)
{
    for (;;) {
        long long k = atomic_fetch_add(&j->next_block, 1);
        if (k >= j->block_count)
            return;
        if (report && j->progress) {
            long long started = k * MC_BLOCK_PHOTONS;
            j->progress(j->progress_user, j->photons_before + started, j->photons);
        }
        run_block(j, k);
    }
}

static void *worker(void *arg)
{
    work(arg, false);
    return NULL;
}

static void run_threads(mc_job *j, int threads)
{
    atomic_store(&j->next_block, 0);
    pthread_t tid[MC_MAX_THREADS];
    int started = 0;
    if (threads > j->block_count)
        threads = (int)j->block_count;
    for (; started < threads - 1; started++)
        if (pthread_create(&tid[started], NULL, worker, j) != 0)
            break;
    work(j, true); /* the calling thread works too; it finishes what failed threads left */
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
}

/* ---- reduction ------------------------------------------------------------------------- */

typedef struct mc_sums {
    double *x, *x2;       /* [3 W H] Σ x_b and Σ x_b² per value */
    double flux[6][2];    /* plane, image, absorbed, cutoff, missed: Σ x_b, Σ x_b² */
    long long plane_photons;
    double bounds[4];
} mc_sums;

static void add_moment(double m[2], double x)
{
    m[0] += x;
    m[1] += x * x;
}

/* Folds batch results into the sums, blocks in order; clears the batch accumulator. */
static void fold_batch(mc_job *j, mc_sums *s, double photon_flux, double photons)
{
    double scale = photons / (double)j->batch_photons;
    double area = (j->extent[2] - j->extent[0]) / j->width * (j->extent[3] - j->extent[1]) /
                  j->height;
    double per_unit = photon_flux / j->units_per_colour / area * scale;
    long n = 3L * j->width * j->height;
    for (long i = 0; i < n; i++) {
        double x = (double)atomic_load_explicit(&j->acc[i], memory_order_relaxed) * per_unit;
        atomic_store_explicit(&j->acc[i], 0, memory_order_relaxed);
        s->x[i] += x;
        s->x2[i] += x * x;
    }
    block_stats b = {.bounds = {INFINITY, INFINITY, -INFINITY, -INFINITY}};
    for (long long k = 0; k < j->block_count; k++) {
        const block_stats *t = &j->stats[k];
        b.plane += t->plane, b.image += t->image, b.absorbed += t->absorbed;
        b.cutoff += t->cutoff, b.missed += t->missed, b.plane_photons += t->plane_photons;
        for (int q = 0; q < 2; q++) {
            b.bounds[q] = fmin(b.bounds[q], t->bounds[q]);
            b.bounds[q + 2] = fmax(b.bounds[q + 2], t->bounds[q + 2]);
        }
    }
    double f = photon_flux * scale;
    add_moment(s->flux[0], b.plane * f);
    add_moment(s->flux[1], b.image * f);
    add_moment(s->flux[2], b.absorbed * f);
    add_moment(s->flux[3], b.cutoff * f);
    add_moment(s->flux[4], b.missed * f);
    s->plane_photons += b.plane_photons;
    for (int q = 0; q < 2; q++) {
        s->bounds[q] = fmin(s->bounds[q], b.bounds[q]);
        s->bounds[q + 2] = fmax(s->bounds[q + 2], b.bounds[q + 2]);
    }
}

/* Standard error of the mean of B batch estimates from Σx and Σx². */
static double stderr_of(double sum, double sum2, int batches)
{
    double mean = sum / batches;
    double var = (sum2 - mean * sum) / (batches - 1);
    return var > 0.0 ? sqrt(var / batches) : 0.0;
}

static void finish_image(mc_image *img, const mc_sums *s, int batches)
{
    long n = 3L * img->width * img->height;
    for (long i = 0; i < n; i++) {
        img->rgb[i] = (float)(s->x[i] / batches);
        img->rgb_stderr[i] = (float)stderr_of(s->x[i], s->x2[i], batches);
    }
    img->plane_flux = s->flux[0][0] / batches;
    img->plane_flux_stderr = stderr_of(s->flux[0][0], s->flux[0][1], batches);
    img->image_flux = s->flux[1][0] / batches;
    img->absorbed_flux = s->flux[2][0] / batches;
    img->cutoff_flux = s->flux[3][0] / batches;
    img->missed_flux = s->flux[4][0] / batches;
    img->plane_photons = s->plane_photons;
    if (s->plane_photons > 0)
        memcpy(img->hit_bounds, s->bounds, sizeof img->hit_bounds);
}

/* ---- the extent of a pilot run --------------------------------------------------------- */

static int compare_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Plane coordinates of the casters' bounding boxes cast along the light: the shadow. */
static void shadow_extent(const mc_world *w, double ext[4])
{
    ext[0] = ext[1] = INFINITY;
    ext[2] = ext[3] = -INFINITY;
    double nl = vec3_dot(w->plane.normal, w->light);
    for (int c = 0; c < w->scene->caster_count; c++) {
        vec3 lo = w->scene->casters[c].poly.bounds_min, hi = w->scene->casters[c].poly.bounds_max;
        for (int k = 0; k < 8; k++) {
            vec3 p = {k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z};
            if (fabs(nl) > 1e-6)
                p = vec3_madd(p, w->light, (w->plane.d - vec3_dot(w->plane.normal, p)) / nl);
            double u = vec3_dot(w->axis_u, p), v = vec3_dot(w->axis_v, p);
            ext[0] = fmin(ext[0], u), ext[1] = fmin(ext[1], v);
            ext[2] = fmax(ext[2], u), ext[3] = fmax(ext[3], v);
        }
    }
    if (!(ext[2] >= ext[0]))
        ext[0] = ext[1] = -1.0, ext[2] = ext[3] = 1.0;
}

/* Robust bounds: hits within 50 caster sizes of the shadow (beams that leave nearly parallel
 * to the plane land arbitrarily far away), then the 1 % and 99 % quantiles of those, so that
 * the tails do not shrink the caustic to a dot. Returns false when no hit is near. */
static bool quantile_bounds(const mc_world *w, double *u, double *v, int n, double ext[4])
{
    double shadow[4], size = 0.0;
    shadow_extent(w, shadow);
    for (int c = 0; c < w->scene->caster_count; c++) {
        const scene_polyhedron *p = &w->scene->casters[c].poly;
        vec3 mid = vec3_scale(vec3_add(p->bounds_min, p->bounds_max), 0.5);
        size = fmax(size, vec3_length(vec3_sub(p->bounds_max, p->bounds_min)) +
                              fabs(vec3_dot(w->plane.normal, mid) - w->plane.d));
    }
    double reach = 50.0 * (size + fmax(shadow[2] - shadow[0], shadow[3] - shadow[1]));
    double cu = 0.5 * (shadow[0] + shadow[2]), cv = 0.5 * (shadow[1] + shadow[3]);
    int m = 0;
    for (int i = 0; i < n; i++)
        if (fabs(u[i] - cu) <= reach && fabs(v[i] - cv) <= reach)
            u[m] = u[i], v[m++] = v[i];
    if (m == 0)
        return false;
    qsort(u, (size_t)m, sizeof *u, compare_double);
    qsort(v, (size_t)m, sizeof *v, compare_double);
    int lo = (int)(0.01 * m), hi = m - 1 - lo;
    ext[0] = u[lo], ext[1] = v[lo], ext[2] = u[hi], ext[3] = v[hi];
    return true;
}

static void pad_extent(const mc_world *w, double ext[4])
{
    double size = 0.0;
    for (int c = 0; c < w->scene->caster_count; c++)
        size = fmax(size, vec3_length(vec3_sub(w->scene->casters[c].poly.bounds_max,
                                               w->scene->casters[c].poly.bounds_min)));
    double min_half = fmax(1e-3 * size, 1e-9);
    for (int q = 0; q < 2; q++) {
        double mid = 0.5 * (ext[q] + ext[q + 2]);
        double half = fmax(0.5 * (ext[q + 2] - ext[q]) * 1.1, min_half);
        ext[q] = mid - half;
        ext[q + 2] = mid + half;
    }
}

static cx_status pilot_extent(const mc_world *w, uint64_t seed, double ext[4], cx_diag *d)
{
    double *u = malloc(sizeof *u * MC_PILOT_PHOTONS), *v = malloc(sizeof *v * MC_PILOT_PHOTONS);
    if (!u || !v) {
        free(u);
        free(v);
        return diag_fail(d, CX_RUNTIME, "mc: out of memory");
    }
    mc_rng rng;
    mc_rng_seed(&rng, seed, MC_PILOT_STREAM);
    int n = 0;
    for (int i = 0; i < MC_PILOT_PHOTONS && w->emitter_count > 0; i++) {
        mc_outcome o;
        mc_photon_trace(w, &rng, &o);
        if (o.reached_plane && o.throughput > 0.0)
            u[n] = o.u, v[n++] = o.v;
    }
    if (!quantile_bounds(w, u, v, n, ext))
        shadow_extent(w, ext);
    free(u);
    free(v);
    pad_extent(w, ext);
    return CX_OK;
}

/* ---- the run --------------------------------------------------------------------------- */

static bool extent_is_zero(const double e[4])
{
    return e[0] == 0.0 && e[1] == 0.0 && e[2] == 0.0 && e[3] == 0.0;
}

static cx_status check_desc(const mc_desc *desc, cx_diag *d)
{
    if (!desc || !desc->scene)
        return diag_fail(d, CX_INPUT, "mc: no scene");
    if (desc->photons < 0 || desc->photons > MC_MAX_PHOTONS)
        return diag_fail(d, CX_INPUT, "mc: photons %lld is outside [1, %lld]", desc->photons,
                         MC_MAX_PHOTONS);
    if (desc->threads < 0 || desc->threads > MC_MAX_THREADS)
        return diag_fail(d, CX_INPUT, "mc: threads %d is outside [1, %d]", desc->threads,
                         MC_MAX_THREADS);
    if (desc->depth < 0 || desc->depth > MC_MAX_DEPTH)
        return diag_fail(d, CX_INPUT, "mc: depth %d is outside [1, %d]", desc->depth,
                         MC_MAX_DEPTH);
    if (desc->batches < 0 || desc->batches == 1 || desc->batches > MC_MAX_BATCHES)
        return diag_fail(d, CX_INPUT, "mc: batches %d is outside [2, %d]", desc->batches,
                         MC_MAX_BATCHES);
    if (desc->width < 0 || desc->height < 0 || desc->width > 16384 || desc->height > 16384)
        return diag_fail(d, CX_INPUT, "mc: image size %d x %d is outside [1, 16384]",
                         desc->width, desc->height);
    if (desc->spectrum != OPTICS_SPECTRUM_D65 && desc->spectrum != OPTICS_SPECTRUM_EQUAL)
        return diag_fail(d, CX_INPUT, "mc: unknown light spectrum");
    double xyz[3];
    optics_cmf(desc->lambda_nm, xyz);
    if (desc->lambda_nm != 0.0 && !(xyz[1] > 0.0))
        return diag_fail(d, CX_INPUT, "mc: wavelength %g nm is outside the visible range "
                         "(380-780 nm)", desc->lambda_nm);
    const double *e = desc->extent;
    bool zero = extent_is_zero(e);
    bool finite = isfinite(e[0]) && isfinite(e[1]) && isfinite(e[2]) && isfinite(e[3]);
    if (!zero && !(finite && e[2] > e[0] && e[3] > e[1]))
        return diag_fail(d, CX_INPUT, "mc: extent %g,%g,%g,%g is not u0,v0,u1,v1 with u1 > u0 "
                         "and v1 > v0", e[0], e[1], e[2], e[3]);
    return CX_OK;
}

static cx_status alloc_image(mc_image *img, int width, int height, mc_sums *s, cx_diag *d)
{
    size_t n = 3u * (size_t)width * (size_t)height;
    img->width = width;
    img->height = height;
    img->rgb = calloc(n, sizeof *img->rgb);
    img->rgb_stderr = calloc(n, sizeof *img->rgb_stderr);
    s->x = calloc(n, sizeof *s->x);
    s->x2 = calloc(n, sizeof *s->x2);
    if (!img->rgb || !img->rgb_stderr || !s->x || !s->x2)
        return diag_fail(d, CX_RUNTIME, "mc: out of memory for a %d x %d image", width, height);
    return CX_OK;
}

/* Runs every batch; job->acc is allocated by the caller. */
static cx_status run_batches(mc_job *j, const mc_image *img, int threads, int batches,
                             mc_sums *s, cx_diag *d)
{
    long long photons = img->photons, block_first = 0;
    double photon_flux = photons > 0 ? img->incident_flux / (double)photons : 0.0;
    /* A batch holds at most photons / batches + 1 photons. */
    size_t max_blocks = (size_t)(photons > 0 ? photons / batches : 0) / MC_BLOCK_PHOTONS + 1;
    j->stats = malloc(sizeof *j->stats * max_blocks);
    if (!j->stats)
        return diag_fail(d, CX_RUNTIME, "mc: out of memory");
    for (int b = 0; b < batches && d->status == CX_OK; b++) {
        j->batch_photons = photons / batches + (b < photons % batches);
        j->block_first = block_first;
        j->block_count = (j->batch_photons + MC_BLOCK_PHOTONS - 1) / MC_BLOCK_PHOTONS;
        if (j->w->emitter_count > 0)
            run_threads(j, threads);
        else
            memset(j->stats, 0, sizeof *j->stats * (size_t)j->block_count);
        fold_batch(j, s, photon_flux, (double)photons);
        block_first += j->block_count;
        j->photons_before += j->batch_photons;
    }
    free(j->stats);
    return d->status;
}

static cx_status run_world(const mc_desc *desc, const mc_world *w, mc_image *img, cx_diag *d)
{
    int width = desc->width ? desc->width : MC_DEFAULT_SIZE;
    int height = desc->height ? desc->height : MC_DEFAULT_SIZE;
    int batches = desc->batches ? desc->batches : MC_DEFAULT_BATCHES;
    int threads = desc->threads ? desc->threads : MC_DEFAULT_THREADS;
    img->photons = desc->photons ? desc->photons : MC_DEFAULT_PHOTONS;
    img->batches = batches;
    if (img->photons < batches)
        return diag_fail(d, CX_INPUT, "mc: %lld photons cannot fill %d batches", img->photons,
                         batches);
    img->incident_flux = w->illuminance * w->cross_section;
    memcpy(img->extent, desc->extent, sizeof img->extent);
    if (extent_is_zero(img->extent) && pilot_extent(w, desc->seed, img->extent, d) != CX_OK)
        return d->status;
    mc_sums s = {.bounds = {INFINITY, INFINITY, -INFINITY, -INFINITY}};
    mc_job j = {.w = w,
                .seed = desc->seed,
                .width = width,
                .height = height,
                .photons = img->photons,
                .progress = desc->progress,
                .progress_user = desc->progress_user};
    memcpy(j.extent, img->extent, sizeof j.extent);
    j.units_per_colour = MC_FIXED_UNITS / (6.0 * (w->xyz_bound > 0.0 ? w->xyz_bound : 1.0));
    size_t n = 3u * (size_t)width * (size_t)height;
    if (alloc_image(img, width, height, &s, d) == CX_OK &&
        !(j.acc = calloc(n, sizeof *j.acc)))
        diag_fail(d, CX_RUNTIME, "mc: out of memory for a %d x %d image", width, height);
    if (d->status == CX_OK && run_batches(&j, img, threads, batches, &s, d) == CX_OK)
        finish_image(img, &s, batches);
    free((void *)j.acc);
    free(s.x);
    free(s.x2);
    return d->status;
}

cx_status mc_run(const mc_desc *desc, mc_image *out, cx_diag *d)
{
    double t0 = now_ms();
    *out = (mc_image){0};
    if (check_desc(desc, d) != CX_OK)
        return d->status;
    mc_world w;
    if (mc_world_init(&w, desc, d) != CX_OK)
        return d->status;
    cx_status st = run_world(desc, &w, out, d);
    mc_world_deinit(&w);
    if (st != CX_OK) {
        mc_image_free(out);
        return st;
    }
    out->ms = now_ms() - t0;
    return CX_OK;
}

void mc_image_free(mc_image *img)
{
    free(img->rgb);
    free(img->rgb_stderr);
    *img = (mc_image){0};
}
