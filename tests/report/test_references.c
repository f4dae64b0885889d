/* The two references agree (DESIGN §8): the converged beam reference (exact tracer, analytic
 * spectral integral on the GPU, 64 samples) and the independent spectral Monte Carlo light
 * tracer, on the brilliant, the prism and the emerald, same depth, same pixel grid.
 *
 * The statistical bound: both images are averaged over blocks of 16 × 16 pixels; with σ_b the
 * Monte Carlo standard error of block b (from its per-pixel batch estimates, pixels taken as
 * independent), the expected squared distance of an unbiased estimate is Σ σ_b², so
 *     ‖ref − mc‖ ≤ 3 √(Σ σ_b²) + 0.02 ‖ref‖
 * where 0.02 allows for the renderer's sampling at 4 positions per pixel of features narrower
 * than a pixel (and its measured ~1 % energy deficit on the prism). The plane flux of the two
 * agrees within 4 standard errors plus 0.2 % (the tracer's per-beam cut-off). The bound has
 * teeth: the reference mirrored left to right fails it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "models.h"
#include "mc/mc.h"
#include "report/report.h"

#define W 256
#define H 224
#define BLOCK 16
#define DEPTH 8
#define SAMPLES 64

typedef struct distance {
    double rel, noise; /* ‖ref − mc‖ / ‖ref‖ and √(Σ σ²) / ‖ref‖, on blocks */
} distance;

static distance block_distance(const float *ref, const float *mc, const float *mc_se)
{
    int bw, bh;
    float *r = report_downsample(W, H, ref, BLOCK, false, &bw, &bh);
    float *m = report_downsample(W, H, mc, BLOCK, false, &bw, &bh);
    float *s = report_downsample(W, H, mc_se, BLOCK, true, &bw, &bh);
    double d2 = 0.0, r2 = 0.0, v = 0.0;
    for (long k = 0; r && m && s && k < 3L * bw * bh; k++) {
        d2 += ((double)r[k] - m[k]) * ((double)r[k] - m[k]);
        r2 += (double)r[k] * r[k];
        v += (double)s[k] * s[k];
    }
    free(r), free(m), free(s);
    return (distance){sqrt(d2 / r2), sqrt(v / r2)};
}

static bool within(distance x)
{
    return x.rel <= 3.0 * x.noise + 0.02;
}

/* Mirrors the image left to right: the scenes are symmetric top to bottom (the light travels
 * in the x–y plane), not left to right. */
static void flip_columns(float *rgb)
{
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W / 2; x++)
            for (int c = 0; c < 3; c++) {
                float *a = &rgb[3 * (W * y + x) + c], *b = &rgb[3 * (W * y + W - 1 - x) + c];
                float t = *a;
                *a = *b, *b = t;
            }
}

static void test_model(gpu_renderer *ren, const char *dir, const char *name, long long photons)
{
    scene s;
    cx_diag d = {0};
    if (!check_load_model(dir, name, &s))
        return;
    report_frame f = {0};
    report_frame_desc fd = {.scene = &s,
                            .wavelengths = SAMPLES,
                            .depth = DEPTH,
                            .min_flux = TRACE_DEFAULT_MIN_FLUX,
                            .integrate = GPU_INTEGRATE_ANALYTIC};
    CHECK(report_frame_trace(&fd, &f, &d) == CX_OK &&
          report_frame_render(ren, &fd, &f, &d) == CX_OK);
    printf("%s: beam reference %ld beams, trace %.0f ms, frame %.0f ms\n", name,
           f.trace.stats.beams, f.trace_ms, f.upload_ms + f.gpu_ms + f.readback_ms);
    mc_desc md = {
        .scene = &s, .photons = photons, .seed = 7, .depth = DEPTH, .width = W, .height = H};
    memcpy(md.extent, f.stats.extent, sizeof md.extent);
    mc_image mc = {0};
    CHECK(mc_run(&md, &mc, &d) == CX_OK);
    if (d.status != CX_OK) {
        diag_print(&d);
        return;
    }
    distance x = block_distance(f.image.rgb, mc.rgb, mc.rgb_stderr);
    double flux_gap = fabs(f.trace.stats.plane_flux - mc.plane_flux);
    printf("%s: blocks rel. L2 %.4f, Monte Carlo noise %.4f (bound %.4f); plane flux %.6g vs "
           "%.6g +- %.2g\n",
           name, x.rel, x.noise, 3 * x.noise + 0.02, f.trace.stats.plane_flux, mc.plane_flux,
           mc.plane_flux_stderr);
    CHECK(within(x));
    CHECK(flux_gap <= 4.0 * mc.plane_flux_stderr + 2e-3 * mc.plane_flux);
    flip_columns(f.image.rgb);
    distance flipped = block_distance(f.image.rgb, mc.rgb, mc.rgb_stderr);
    CHECK(!within(flipped));
    printf("%s: mirrored %.4f\n", name, flipped.rel);
    mc_image_free(&mc);
    report_frame_free(&f);
    scene_free(&s);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "models";
    setvbuf(stdout, NULL, _IONBF, 0);
    vk_context ctx = {0};
    gpu_renderer ren = {0};
    cx_diag d = {0};
    if (vk_context_create(&(vk_context_desc){0}, &ctx, &d) != CX_OK ||
        gpu_renderer_create(&ctx, &(gpu_renderer_desc){.width = W, .height = H}, &ren, &d)) {
        diag_print(&d);
        return 1;
    }
    test_model(&ren, dir, "prism.gltf", 2000000);
    test_model(&ren, dir, "brilliant.gltf", 2000000);
    test_model(&ren, dir, "emerald.gltf", 2000000);
    gpu_renderer_destroy(&ren);
    CHECK(!ctx.validation || ctx.message_count == 0);
    vk_context_destroy(&ctx);
    return check_finish();
}
