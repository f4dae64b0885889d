/* The renderer on hand-built trace results, whose answers are known in closed form:
 *  - energy: Σ_pixels Y · pixel area = the flux of the beams reaching the plane, within 0.5 %
 *    (point sampling at pixel centres), in analytic, discrete and blend:8 modes, for batches
 *    that translate, converge, stand still, have one sample, or lose a sample in the middle;
 *  - a batch that does not move: the analytic integral equals the flat polygons (the black
 *    ends extrapolate to the same polygon), and both equal Σ c_k Φ_k / A inside;
 *  - a batch of sweeps a few pixels in size: analytic and discrete deposit the same image;
 *  - one sample under D65 is white (R = G = B) with irradiance Φ / A;
 *  - the direct light is E |cos θ| outside the casters' shadow and 0 inside;
 *  - no NaN or Inf anywhere, and no validation message. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gpu/gpu_render.h"
#include "gpu/sweep.h"
#include "tests/check.h"

#define MAX_BEAMS 64
#define MAX_BATCHES 16
#define MAX_VERTICES 1024

typedef struct synth {
    trace_result tr;
    trace_beam beams[MAX_BEAMS];
    trace_batch batches[MAX_BATCHES];
    vec3 vertices[MAX_VERTICES];
    double plane_flux;
} synth;

static void synth_init(synth *s)
{
    memset(s, 0, sizeof *s);
    s->tr.beams = s->beams;
    s->tr.batches = s->batches;
    s->tr.batch_vertices = s->vertices;
}

/* Batch of `count` samples from sample_first, each a polygon of n vertices (poly[s·n + i])
 * leaving along dirs[s] with flux[s]; reaches[s] == 0 marks a beam missing the plane. */
static void add_batch(synth *s, int sample_first, int count, int n, const vec3 *poly,
                      const vec3 *dirs, const double *flux, const int *reaches)
{
    trace_result *tr = &s->tr;
    trace_batch *b = &s->batches[tr->batch_count];
    *b = (trace_batch){.sample_first = sample_first,
                       .sample_count = count,
                       .vertex_count = n,
                       .vertex_first = tr->batch_vertex_count,
                       .beam_first = tr->beam_count};
    for (int k = 0; k < count; k++) {
        bool ok = !reaches || reaches[k];
        s->beams[tr->beam_count++] = (trace_beam){.sample = sample_first + k,
                                                  .batch = tr->batch_count,
                                                  .reaches_plane = ok,
                                                  .dir = vec3_normalize(dirs[k]),
                                                  .flux = flux[k]};
        s->plane_flux += ok ? flux[k] : 0.0;
    }
    memcpy(&s->vertices[tr->batch_vertex_count], poly, sizeof(vec3) * (size_t)(count * n));
    tr->batch_vertex_count += count * n;
    tr->batch_count++;
}

/* A regular n-gon of radius r at height y, centred at (cx, cz), counter-clockwise from above
 * (any orientation must work). */
static void ngon(vec3 *out, int n, double cx, double cz, double r, double y, double phase)
{
    for (int i = 0; i < n; i++) {
        double a = phase + 2.0 * 3.14159265358979 * i / n;
        out[i] = vec3_make(cx + r * cos(a), y, cz + r * sin(a));
    }
}

static scene make_scene(void)
{
    scene s = {0};
    s.plane = (scene_plane){.normal = {0, 1, 0}, .d = 0.0};
    return s;
}

/* Hand-made samples whose colours have exactly the stated luminance shares. */
typedef struct samples3 {
    double lambda[3], rgb[3][3], lum[3];
    optics_samples s;
} samples3;

static void samples3_init(samples3 *o)
{
    double rgb[3][3] = {{0.60, 0.10, 0.02}, {0.15, 0.50, 0.10}, {0.05, 0.08, 0.70}};
    memcpy(o->rgb, rgb, sizeof rgb);
    for (int k = 0; k < 3; k++) {
        o->lambda[k] = 650.0 - 100.0 * k;
        o->lum[k] = 0.2126 * rgb[k][0] + 0.7152 * rgb[k][1] + 0.0722 * rgb[k][2];
    }
    o->s = (optics_samples){.count = 3, .lambda_nm = o->lambda, .rgb = o->rgb, .luminance = o->lum};
}

/* Finite everywhere; luminance never negative (a spectral colour's linear sRGB may have a
 * negative channel, but every sample's colour has luminance +1 per unit flux). */
static void check_image(const gpu_image *img, const gpu_frame_stats *st)
{
    long bad = 0, negative = 0;
    for (long k = 0; k < (long)img->width * img->height; k++) {
        const float *c = &img->rgb[3 * k];
        bad += !isfinite(c[0]) || !isfinite(c[1]) || !isfinite(c[2]);
        negative += 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2] < -1e-6;
    }
    CHECK(bad == 0);
    CHECK(negative == 0);
    CHECK(st->nonfinite_pixels == 0);
}

static void render(gpu_renderer *r, const gpu_frame_desc *f, gpu_image *img, gpu_frame_stats *st)
{
    cx_diag d = {0};
    cx_status s = gpu_render_frame(r, f, img, st, &d);
    if (s != CX_OK)
        diag_print(&d);
    CHECK(s == CX_OK);
}

/* Several batches of every shape; the energy must close in all three modes. */
static void test_energy(gpu_renderer *r, const optics_samples *samples)
{
    static synth s;
    synth_init(&s);
    vec3 poly[4 * 8], down = {0, -1, 0};
    vec3 dirs[4] = {down, down, down, down};
    for (int k = 0; k < 3; k++) /* a translating square */
        ngon(&poly[4 * k], 4, 0.3 * k, 0.0, 0.7, 1.0, 0.3);
    add_batch(&s, 0, 3, 4, poly, dirs, (double[]){1.0, 2.0, 1.5}, NULL);
    vec3 tilted[3] = {{0.05, -1, 0.02}, {0.12, -1, 0.03}, {0.2, -1, 0.05}};
    for (int k = 0; k < 3; k++) /* a hexagon that shrinks and tilts */
        ngon(&poly[6 * k], 6, -1.5, 1.0, 0.6 - 0.15 * k, 1.2, 0.1 * k);
    add_batch(&s, 0, 3, 6, poly, tilted, (double[]){0.5, 0.8, 0.3}, NULL);
    ngon(poly, 5, 1.0, -1.5, 0.4, 0.5, 0.0); /* one sample: a flat pentagon */
    add_batch(&s, 1, 1, 5, poly, dirs, (double[]){0.7}, NULL);
    for (int k = 0; k < 4; k++) /* sample 2 misses the plane: runs {0, 1} and {3} */
        ngon(&poly[3 * k], 3, 1.5 + 0.2 * k, 1.2, 0.5, 0.8, 0.0);
    add_batch(&s, 0, 4, 3, poly, dirs, (double[]){0.4, 0.6, 0.5, 0.9}, (int[]){1, 1, 0, 1});
    for (int k = 0; k < 3; k++) /* smaller than a pixel: splatted */
        ngon(&poly[4 * k], 4, 0.5 + 0.001 * k, 0.5, 0.002, 1.0, 0.0);
    add_batch(&s, 0, 3, 4, poly, dirs, (double[]){0.3, 0.2, 0.1}, NULL);
    ngon(poly, 4, -0.5, -0.5, 0.002, 1.0, 0.0);
    add_batch(&s, 0, 1, 4, poly, dirs, (double[]){0.25}, NULL);
    scene sc = make_scene();
    gpu_integrate modes[3] = {GPU_INTEGRATE_ANALYTIC, GPU_INTEGRATE_DISCRETE, GPU_INTEGRATE_BLEND};
    const char *names[3] = {"analytic", "discrete", "blend:8"};
    for (int m = 0; m < 3; m++) {
        /* an extent that covers every polygon and black end of the batches above */
        gpu_frame_desc f = {.scene = &sc, .trace = &s.tr, .samples = samples,
                            .integrate = modes[m], .blend_k = 8, .direct_off = true,
                            .has_extent = true, .extent = {-3.0, -3.0, 3.0, 3.0}};
        gpu_image img = {0};
        gpu_frame_stats st;
        render(r, &f, &img, &st);
        CHECK_REL(st.extent_flux, s.plane_flux, 1e-12);
        printf("%-9s image_flux %.6f plane_flux %.6f (rel %.2e), %ld draws in %ld commands\n",
               names[m], st.image_flux, s.plane_flux, st.image_flux / s.plane_flux - 1.0, st.draws,
               st.draw_commands);
        CHECK_REL(st.image_flux, s.plane_flux, 0.005);
        check_image(&img, &st);
        /* The packed draw lists (compact.comp) draw every record once, some together, in an
         * order that does not change between runs: the same frame again is the same image, bit
         * for bit. */
        CHECK(st.draw_commands >= 1 && st.draw_commands <= st.draws);
        gpu_image again = {0};
        gpu_frame_stats st2;
        render(r, &f, &again, &st2);
        CHECK(st2.draw_commands == st.draw_commands);
        size_t bytes = sizeof *img.rgb * 3 * (size_t)img.width * img.height;
        CHECK(again.width == img.width && again.height == img.height &&
              memcmp(again.rgb, img.rgb, bytes) == 0);
        gpu_image_free(&again);
        gpu_image_free(&img);
    }
}

static void pixel_at(const gpu_image *img, const double extent[4], double x, double z, float *c)
{
    int i = (int)floor((x - extent[0]) / (extent[2] - extent[0]) * img->width);
    int j = (int)floor((z - extent[1]) / (extent[3] - extent[1]) * img->height);
    memcpy(c, &img->rgb[3 * ((long)j * img->width + i)], 3 * sizeof(float));
}

/* The extent render_both draws. */
static const double both_extent[4] = {-1, -1, 1, 1};

/* The batches of s over both_extent, direct light off: analytic mode into a (its stats in st),
 * then discrete mode into b. */
static void render_both(gpu_renderer *r, synth *s, const optics_samples *samples, gpu_image *a,
                        gpu_frame_stats *st, gpu_image *b)
{
    scene sc = make_scene();
    gpu_frame_desc f = {.scene = &sc, .trace = &s->tr, .samples = samples, .direct_off = true,
                        .has_extent = true,
                        .extent = {both_extent[0], both_extent[1], both_extent[2], both_extent[3]}};
    render(r, &f, a, st);
    gpu_frame_stats discrete;
    f.integrate = GPU_INTEGRATE_DISCRETE;
    render(r, &f, b, &discrete);
}

/* Three samples on one unmoving square: analytic = discrete = Σ c_k Φ_k / A inside. */
static void test_still(gpu_renderer *r, const samples3 *o)
{
    static synth s;
    synth_init(&s);
    vec3 poly[12], down = {0, -1, 0}, dirs[3] = {down, down, down};
    double flux[3] = {1.0, 2.0, 0.5}, half = 0.5; /* square of side 1 */
    for (int k = 0; k < 3; k++) {
        poly[4 * k + 0] = vec3_make(-half, 1, -half);
        poly[4 * k + 1] = vec3_make(half, 1, -half);
        poly[4 * k + 2] = vec3_make(half, 1, half);
        poly[4 * k + 3] = vec3_make(-half, 1, half);
    }
    add_batch(&s, 0, 3, 4, poly, dirs, flux, NULL);
    gpu_image a = {0}, b = {0};
    gpu_frame_stats st;
    render_both(r, &s, &o->s, &a, &st, &b);
    /* Pixels wholly inside or outside the square agree; on its boundary discrete has the exact
     * pixel coverage and analytic the mean of its jittered samples, within a quarter pixel. */
    double worst = 0.0, worst_edge = 0.0, peak = 0.0;
    double dx = 2.0 / a.width, dz = 2.0 / a.height;
    for (long k = 0; k < 3L * a.width * a.height; k++) {
        long pix = k / 3;
        double x0 = -1 + (double)(pix % a.width) * dx, z0 = -1 + (double)(pix / a.width) * dz;
        bool edge = (x0 < -half && x0 + dx > -half) || (x0 < half && x0 + dx > half) ||
                    (z0 < -half && z0 + dz > -half) || (z0 < half && z0 + dz > half);
        double diff = fabs(a.rgb[k] - b.rgb[k]);
        if (edge)
            worst_edge = fmax(worst_edge, diff);
        else
            worst = fmax(worst, diff);
        peak = fmax(peak, fabs(b.rgb[k]));
    }
    CHECK(peak > 0.0);
    CHECK(worst <= 1e-4 * peak);
    CHECK(worst_edge <= 0.5 * peak);
    float c[3];
    pixel_at(&a, both_extent, 0.1, -0.2, c);
    for (int ch = 0; ch < 3; ch++) {
        double expect = 0.0;
        for (int k = 0; k < 3; k++)
            expect += o->rgb[k][ch] / o->lum[k] * flux[k] / 1.0;
        CHECK_REL(c[ch], expect, 1e-4);
    }
    gpu_image_free(&a);
    gpu_image_free(&b);
}

/* N = 1 under D65: the one sample's colour per unit luminous flux is white. */
static void test_white(gpu_renderer *r)
{
    optics_samples one;
    cx_diag d = {0};
    CHECK(optics_samples_init(&one, &(optics_samples_desc){.count = 1}, &d) == CX_OK);
    static synth s;
    synth_init(&s);
    vec3 poly[6], down = {0, -1, 0};
    ngon(poly, 6, 0.0, 0.0, 0.5, 2.0, 0.0);
    add_batch(&s, 0, 1, 6, poly, &down, (double[]){3.0}, NULL);
    scene sc = make_scene();
    gpu_frame_desc f = {.scene = &sc, .trace = &s.tr, .samples = &one, .direct_off = true,
                        .has_extent = true, .extent = {-1, -1, 1, 1}};
    gpu_image img = {0};
    gpu_frame_stats st;
    render(r, &f, &img, &st);
    float c[3];
    pixel_at(&img, f.extent, 0.05, 0.05, c);
    double area = 1.5 * sqrt(3.0) * 0.25; /* regular hexagon of radius 1/2 */
    for (int ch = 0; ch < 3; ch++)
        CHECK_REL(c[ch], 3.0 / area, 2e-3);
    CHECK_REL(st.image_flux, 3.0, 0.005);
    gpu_image_free(&img);
    optics_samples_deinit(&one);
}

/* Vulkan's standard sample positions (the centre for one sample), in pixel units. */
/* The twin's colour at plane point x: the four sweeps of test_twin. */
static void twin_colour(const double (*p)[4][2], const double *flux, const samples3 *o,
                        const double x[2], double rgb[3])
{
    for (int sw = 0; sw < 4; sw++) {
        double phi_a = sw > 0 ? flux[sw - 1] : 0, phi_b = sw < 3 ? flux[sw] : 0;
        double coef[3], wa, wb, i0, i1;
        const double (*pa)[2] = p[sw], (*pb)[2] = p[sw + 1];
        sweep_area_quadratic(pa, pb, 4, coef);
        CHECK(sweep_weights_scaled(phi_a, phi_b, coef, sweep_extent(pa, pb, 4), &wa, &wb) == 0);
        sweep_coverage(x, pa, pb, 4, &i0, &i1);
        for (int c = 0; c < 3; c++)
            rgb[c] += (sw > 0 ? o->rgb[sw - 1][c] / o->lum[sw - 1] * wa * i0 : 0) +
                      (sw < 3 ? o->rgb[sw][c] / o->lum[sw] * wb * i1 : 0);
    }
}

/* The analytic image of a translating, growing square against the double C twin evaluated
 * at the pixels' sample points: four sweeps (two interior, two to the extrapolated black
 * ends). Every pixel is compared, so one sample lost at an edge (a hull grown too little for
 * the jittered points) fails: it changes its pixel by up to a quarter. */
static void test_twin(gpu_renderer *r, const samples3 *o)
{
    static synth s;
    synth_init(&s);
    vec3 poly[12], down = {0, -1, 0}, dirs[3] = {down, down, down};
    double flux[3] = {1.0, 2.0, 0.5}, p[5][4][2];
    for (int k = 0; k < 3; k++)
        ngon(&poly[4 * k], 4, -0.3 + 0.25 * k, 0.1 * k, 0.3 + 0.05 * k, 1.0, 0.2);
    add_batch(&s, 0, 3, 4, poly, dirs, flux, NULL);
    for (int i = 0; i < 4; i++)
        for (int k = 0; k < 3; k++)
            p[k + 1][i][0] = poly[4 * k + i].x, p[k + 1][i][1] = poly[4 * k + i].z;
    for (int i = 0; i < 4; i++)
        for (int c = 0; c < 2; c++) {
            p[0][i][c] = 2 * p[1][i][c] - p[2][i][c];
            p[4][i][c] = 2 * p[3][i][c] - p[2][i][c];
        }
    scene sc = make_scene();
    gpu_frame_desc f = {.scene = &sc, .trace = &s.tr, .samples = &o->s, .direct_off = true,
                        .has_extent = true, .extent = {-1.2, -0.8, 1.2, 1.2}};
    gpu_image img = {0};
    gpu_frame_stats st;
    render(r, &f, &img, &st);
    double worst = 0.0, peak = 0.0;
    int n = r->samples;
    double dx = (f.extent[2] - f.extent[0]) / img.width, dz = (f.extent[3] - f.extent[1]) / img.height;
    for (int pix = 0; pix < img.width * img.height; pix++) {
        int i = pix % img.width, j = pix / img.width;
        double rgb[3] = {0, 0, 0};
        for (int k = 0; k < n; k++) {
            /* the shader's jittered sample points, from the twin of its hash */
            double pos[2];
            sweep_jitter((uint32_t)i, (uint32_t)j, (uint32_t)k, (uint32_t)n, pos);
            double x[2] = {f.extent[0] + (i + pos[0]) * dx, f.extent[1] + (j + pos[1]) * dz};
            double one[3] = {0, 0, 0};
            twin_colour((const double (*)[4][2])p, flux, o, x, one);
            for (int c = 0; c < 3; c++)
                rgb[c] += one[c] / n;
        }
        for (int c = 0; c < 3; c++) {
            worst = fmax(worst, fabs(rgb[c] - img.rgb[3 * pix + c]));
            peak = fmax(peak, fabs(rgb[c]));
        }
    }
    printf("analytic vs C twin (%d jittered points per pixel): worst %.3g of peak %.3g\n", n, worst,
           peak);
    CHECK(peak > 0.0);
    CHECK(worst <= 1e-4 * peak);
    gpu_image_free(&img);
}

/* A unit cube above the plane under a vertical sun of 2 lux: shadow 1 × 1. */
static void test_direct(const vk_context *ctx, const optics_samples *d65)
{
    gpu_renderer r = {0};
    cx_diag d = {0};
    CHECK(gpu_renderer_create(ctx, &(gpu_renderer_desc){.width = 200, .height = 200}, &r, &d) ==
          CX_OK);
    vec3 cube[8];
    for (int k = 0; k < 8; k++)
        cube[k] = vec3_make(k & 1 ? 0.5 : -0.5, k & 2 ? 2.0 : 1.0, k & 4 ? 0.5 : -0.5);
    scene sc = make_scene();
    scene_caster caster = {.poly = {.vertex_count = 8, .vertices = cube,
                                    .bounds_min = {-0.5, 1, -0.5}, .bounds_max = {0.5, 2, 0.5}}};
    scene_light sun = {.type = SCENE_LIGHT_DIRECTIONAL, .direction = {0, -1, 0}, .intensity = 2.0};
    sc.casters = &caster, sc.caster_count = 1, sc.lights = &sun, sc.light_count = 1;
    trace_result empty = {0};
    gpu_frame_desc f = {.scene = &sc, .trace = &empty, .samples = d65, .has_extent = true,
                        .extent = {-2, -2, 2, 2}};
    gpu_image img = {0};
    gpu_frame_stats st;
    render(&r, &f, &img, &st);
    float in[3], out[3];
    pixel_at(&img, f.extent, 0.1, 0.2, in);
    pixel_at(&img, f.extent, 1.5, -1.2, out);
    for (int ch = 0; ch < 3; ch++) {
        CHECK(in[ch] == 0.0f);
        CHECK_NEAR(out[ch], 2.0, 2e-3); /* D65 is white */
    }
    CHECK_REL(st.image_flux, 2.0 * (16.0 - 1.0), 1e-3);
    check_image(&img, &st);
    gpu_image_free(&img);
    gpu_renderer_destroy(&r);
}

static void test_sizes(const vk_context *ctx)
{
    gpu_renderer r = {0};
    cx_diag d = {0};
    CHECK(gpu_renderer_create(ctx, &(gpu_renderer_desc){.width = -3, .height = 10}, &r, &d) ==
          CX_INPUT);
    d = (cx_diag){0};
    CHECK(gpu_renderer_create(ctx, &(gpu_renderer_desc){.width = 10, .height = 16385}, &r, &d) ==
          CX_INPUT);
}

/* A focus: the middle sample's polygon collapses to a point (zero area, non-zero flux). The
 * analytic sweeps need no fallback (their weights integrate |A(t)| over t, which stays
 * positive); discrete mode has a flat polygon of no area, whose flux goes into one pixel and is
 * counted. Energy closes either way; without the focus nothing is counted. */
static void test_focus(gpu_renderer *r, const optics_samples *samples)
{
    for (int focus = 0; focus < 2; focus++)
        for (int m = 0; m < 2; m++) {
            static synth s;
            synth_init(&s);
            vec3 poly[12], down = {0, -1, 0}, dirs[3] = {down, down, down};
            ngon(&poly[0], 4, -0.4, 0.0, 0.5, 1.0, 0.3);
            ngon(&poly[4], 4, 0.0, 0.1, focus ? 0.0 : 0.4, 1.0, 0.3);
            ngon(&poly[8], 4, 0.4, 0.2, 0.5, 1.0, 0.3);
            add_batch(&s, 0, 3, 4, poly, dirs, (double[]){1.0, 2.0, 1.0}, NULL);
            scene sc = make_scene();
            gpu_frame_desc f = {.scene = &sc, .trace = &s.tr, .samples = samples,
                                .integrate = m ? GPU_INTEGRATE_DISCRETE : GPU_INTEGRATE_ANALYTIC,
                                .direct_off = true, .has_extent = true,
                                .extent = {-2.0, -2.0, 2.0, 2.0}};
            gpu_image img = {0};
            gpu_frame_stats st;
            render(r, &f, &img, &st);
            printf("focus %d, %s: %ld focus records, image_flux %.6f of %.6f\n", focus,
                   m ? "discrete" : "analytic", st.focus_records, st.image_flux, s.plane_flux);
            CHECK(st.focus_records == (focus && m ? 1 : 0));
            CHECK_REL(st.image_flux, s.plane_flux, 0.005);
            check_image(&img, &st);
            gpu_image_free(&img);
        }
}

/* A batch whose sweeps are all a few pixels: analytic mode deposits each sample's polygon by
 * its exact pixel coverage, as discrete mode does, so the two images agree to float rounding
 * and the energy closes. */
static void test_small(gpu_renderer *r, const samples3 *o)
{
    static synth s;
    synth_init(&s);
    vec3 poly[12], down = {0, -1, 0}, dirs[3] = {down, down, down};
    for (int k = 0; k < 3; k++) /* about 1.5 pixels across, half a pixel apart */
        ngon(&poly[4 * k], 4, 0.1 + 0.002 * k, -0.2 + 0.001 * k, 0.004, 1.0, 0.3);
    add_batch(&s, 0, 3, 4, poly, dirs, (double[]){1.0, 2.0, 0.5}, NULL);
    gpu_image a = {0}, b = {0};
    gpu_frame_stats st;
    render_both(r, &s, &o->s, &a, &st, &b);
    CHECK_REL(st.image_flux, s.plane_flux, 0.005);
    check_image(&a, &st);
    double worst = 0.0, peak = 0.0;
    long lit = 0;
    for (long k = 0; k < 3L * a.width * a.height; k++) {
        worst = fmax(worst, fabs((double)a.rgb[k] - b.rgb[k]));
        peak = fmax(peak, fabs((double)b.rgb[k]));
        lit += k % 3 == 0 && b.rgb[k] + b.rgb[k + 1] + b.rgb[k + 2] != 0.0f;
    }
    printf("small batch: %ld pixels lit, analytic - discrete at most %.2e of the peak\n", lit,
           worst / peak);
    CHECK(lit >= 4 && lit <= 32);
    CHECK(worst <= 1e-5 * peak);
    gpu_image_free(&a);
    gpu_image_free(&b);
}

int main(void)
{
    vk_context ctx;
    cx_diag d = {0};
    if (vk_context_create(&(vk_context_desc){.validation = true}, &ctx, &d) != CX_OK) {
        diag_print(&d);
        return 1;
    }
    gpu_renderer r = {0};
    CHECK(gpu_renderer_create(&ctx, &(gpu_renderer_desc){0}, &r, &d) == CX_OK);
    samples3 o;
    samples3_init(&o);
    optics_samples d65;
    CHECK(optics_samples_init(&d65, &(optics_samples_desc){.count = 3}, &d) == CX_OK);
    if (r.pipelines) {
        test_energy(&r, &o.s);
        test_energy(&r, &d65);
        test_still(&r, &o);
        test_small(&r, &o);
        test_focus(&r, &o.s);
        test_twin(&r, &o); /* 4 points per pixel, evaluated together */
        gpu_renderer one = {0};
        CHECK(gpu_renderer_create(&ctx, &(gpu_renderer_desc){.single_sample = true}, &one, &d) ==
              CX_OK);
        if (one.pipelines)
            test_twin(&one, &o); /* 1 point per pixel */
        gpu_renderer_destroy(&one);
        test_white(&r);
        test_direct(&ctx, &d65);
        test_sizes(&ctx);
    }
    optics_samples_deinit(&d65);
    gpu_renderer_destroy(&r);
    vk_context_destroy(&ctx);
    CHECK(ctx.message_count == 0);
    return check_finish();
}
