/* The reported per-pixel standard error (from 16 batches) against the actual scatter of
 * 8 independent runs (8 seeds) of a dispersive prism's spectrum under D65 light. Pooled
 * over the lit pixels, sqrt(Σ scatter variance / Σ reported variance) must lie within a
 * factor 1.5 of 1. */
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "mc/mc.h"
#include "mc_scenes.h"

#define SEEDS 8

int main(void)
{
    scene s;
    CHECK(mc_test_scene_init(&s, vec3_make(0.9, 0.35, 0.0), 1.0, vec3_make(1, 0, 0), 8.0, 1.5));
    CHECK(mc_test_prism(&s, 1.0, 60.0 * MC_TEST_PI / 180.0, 1.0));
    optics_ior_model ior = optics_make_khr_ior(1.6, 1.5);
    mc_image img[SEEDS] = {{0}};
    double extent[4] = {0, 0, 0, 0};
    for (int k = 0; k < SEEDS; k++) {
        mc_desc desc = {.scene = &s, .ior = &ior, .photons = 40000, .seed = 100 + k,
                        .width = 24, .height = 24};
        if (k > 0) /* every run on the first one's pilot extent */
            for (int q = 0; q < 4; q++)
                desc.extent[q] = extent[q];
        cx_diag d = {0};
        CHECK(mc_run(&desc, &img[k], &d) == CX_OK);
        for (int q = 0; q < 4 && k == 0; q++)
            extent[q] = img[0].extent[q];
    }
    long n = 3L * img[0].width * img[0].height, lit = 0;
    double scatter = 0.0, reported = 0.0;
    for (long i = 0; i < n; i++) {
        double m = 0.0, r = 0.0, v = 0.0;
        for (int k = 0; k < SEEDS; k++)
            m += img[k].rgb[i] / (double)SEEDS;
        for (int k = 0; k < SEEDS; k++) {
            v += (img[k].rgb[i] - m) * (img[k].rgb[i] - m) / (SEEDS - 1);
            r += (double)img[k].rgb_stderr[i] * img[k].rgb_stderr[i] / SEEDS;
        }
        if (r > 0.0)
            lit++;
        scatter += v;
        reported += r;
    }
    double ratio = sqrt(scatter / reported);
    printf("%ld lit values: scatter / reported standard error = %.3f\n", lit, ratio);
    CHECK(lit > n / 10);
    CHECK(ratio > 1.0 / 1.5 && ratio < 1.5);
    for (int k = 0; k < SEEDS; k++)
        mc_image_free(&img[k]);
    scene_free(&s);
    return check_finish();
}
