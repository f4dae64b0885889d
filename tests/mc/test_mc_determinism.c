/* The same seed gives the same image bit for bit whatever the thread count; another seed
 * gives another image. A dispersive prism under D65 light, with the pilot-run extent. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "mc/mc.h"
#include "mc_scenes.h"

static bool run(const scene *s, const optics_ior_model *ior, unsigned long long seed,
                int threads, mc_image *img)
{
    mc_desc desc = {.scene = s, .ior = ior, .photons = 60000, .seed = seed,
                    .threads = threads, .width = 32, .height = 24};
    cx_diag d = {0};
    return mc_run(&desc, img, &d) == CX_OK;
}

static bool same_image(const mc_image *a, const mc_image *b)
{
    size_t n = 3u * (size_t)a->width * (size_t)a->height;
    return a->width == b->width && a->height == b->height &&
           memcmp(a->rgb, b->rgb, n * sizeof *a->rgb) == 0 &&
           memcmp(a->rgb_stderr, b->rgb_stderr, n * sizeof *a->rgb_stderr) == 0 &&
           memcmp(a->extent, b->extent, sizeof a->extent) == 0 &&
           a->plane_flux == b->plane_flux && a->plane_flux_stderr == b->plane_flux_stderr;
}

int main(void)
{
    scene s;
    CHECK(mc_test_scene_init(&s, vec3_make(0.9, 0.35, 0.1), 2.0, vec3_make(1, 0, 0), 6.0, 1.5));
    CHECK(mc_test_prism(&s, 1.0, 60.0 * MC_TEST_PI / 180.0, 1.0));
    optics_ior_model ior = optics_make_khr_ior(1.7, 2.0);
    mc_image one = {0}, two = {0}, three = {0}, other = {0};
    CHECK(run(&s, &ior, 5, 1, &one));
    CHECK(run(&s, &ior, 5, 2, &two));
    CHECK(run(&s, &ior, 5, 3, &three));
    CHECK(run(&s, &ior, 6, 2, &other));
    printf("plane flux %.9g +- %.3g of %.9g, extent %g %g %g %g\n", one.plane_flux,
           one.plane_flux_stderr, one.incident_flux, one.extent[0], one.extent[1],
           one.extent[2], one.extent[3]);
    CHECK(one.plane_flux > 0.3 * one.incident_flux);
    CHECK(same_image(&one, &two));
    CHECK(same_image(&one, &three));
    CHECK(!same_image(&one, &other));
    CHECK(one.plane_flux != other.plane_flux);
    mc_image_free(&one);
    mc_image_free(&two);
    mc_image_free(&three);
    mc_image_free(&other);
    scene_free(&s);
    return check_finish();
}
