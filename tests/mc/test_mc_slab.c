/* The Monte Carlo reference on plane-parallel slabs, against closed forms:
 * - normal incidence: the plane receives 2n/(1 + n²) of the incident flux (incoherent
 *   multiple reflections, lossless), with an error bar under 1 %;
 * - oblique incidence: with polarisation the s and p series average,
 *   ½ [(1 − R_s)/(1 + R_s) + (1 − R_p)/(1 + R_p)]; without it (1 − R)/(1 + R), R = ½(R_s + R_p),
 *   and the two differ by far more than the noise at 70°;
 * - an index-1 slab is no interface at all: the plane under it is lit with E |cos θ| (lux) in
 *   white, R = G = B, and the per-pixel error bars describe the pixels' scatter.
 * The slabs are 200 × 0.01 × 200 so that their sides catch a negligible share (3e-4). */
#include <stdio.h>

#include "check.h"
#include "models.h"
#include "mc/mc.h"
#include "mc_scenes.h"

/* Textbook Fresnel reflectances from air into index n (Born & Wolf §1.5). */
static void fresnel_air(double theta, double n, double *rs, double *rp)
{
    double ci = cos(theta), st = sin(theta) / n, ct = sqrt(1.0 - st * st);
    double as = (ci - n * ct) / (ci + n * ct), ap = (n * ci - ct) / (n * ci + ct);
    *rs = as * as;
    *rp = ap * ap;
}

static double slab_series(double r) { return (1.0 - r) / (1.0 + r); }

static bool make_slab(scene *s, vec3 light, double ior)
{
    return mc_test_scene_init(s, light, 1.0, vec3_make(0, 1, 0), -1.0, ior) &&
           mc_test_box(s, vec3_make(-100, 0, -100), vec3_make(100, 0.01, 100));
}

static void test_normal_incidence(void)
{
    const double n = 1.5;
    scene s;
    CHECK(make_slab(&s, vec3_make(0, -1, 0), n));
    mc_desc desc = {.scene = &s, .photons = 400000, .seed = 1, .width = 4, .height = 4,
                    .extent = {-1, -1, 1, 1}};
    mc_image img = {0};
    cx_diag d = {0};
    CHECK(mc_run(&desc, &img, &d) == CX_OK);
    double expect = 2.0 * n / (1.0 + n * n);
    double frac = img.plane_flux / img.incident_flux;
    double sigma = img.plane_flux_stderr / img.incident_flux;
    printf("normal: fraction %.6f +- %.6f, expected %.6f\n", frac, sigma, expect);
    CHECK_NEAR(img.incident_flux, 200.0 * 200.0, 1e-6);
    CHECK_NEAR(frac, expect, 4.0 * sigma);
    CHECK(sigma > 0.0 && sigma < 0.01 * frac);
    CHECK(img.absorbed_flux == 0.0 && img.cutoff_flux < 1e-9 * img.incident_flux);
    mc_image_free(&img);
    scene_free(&s);
}

static void run_oblique(scene *s, bool pol_off, double *frac, double *sigma)
{
    mc_desc desc = {.scene = s, .photons = 300000, .seed = 7, .lambda_nm = 550.0,
                    .polarization_off = pol_off, .width = 2, .height = 2,
                    .extent = {-1, -1, 1, 1}};
    mc_image img = {0};
    cx_diag d = {0};
    CHECK(mc_run(&desc, &img, &d) == CX_OK);
    *frac = img.plane_flux / img.incident_flux;
    *sigma = img.plane_flux_stderr / img.incident_flux;
    mc_image_free(&img);
}

static void test_oblique_polarization(void)
{
    const double n = 1.5, theta = 70.0 * MC_TEST_PI / 180.0;
    scene s;
    CHECK(make_slab(&s, vec3_make(sin(theta), -cos(theta), 0), n));
    double rs, rp;
    fresnel_air(theta, n, &rs, &rp);
    double t_pol = 0.5 * (slab_series(rs) + slab_series(rp));
    double t_unpol = slab_series(0.5 * (rs + rp));
    double on, on_sigma, off, off_sigma;
    run_oblique(&s, false, &on, &on_sigma);
    run_oblique(&s, true, &off, &off_sigma);
    printf("oblique: on %.6f +- %.6f (expect %.6f), off %.6f +- %.6f (expect %.6f)\n", on,
           on_sigma, t_pol, off, off_sigma, t_unpol);
    CHECK_NEAR(on, t_pol, 4.0 * on_sigma);
    CHECK_NEAR(off, t_unpol, 4.0 * off_sigma);
    double sigma_diff = sqrt(on_sigma * on_sigma + off_sigma * off_sigma);
    CHECK(t_pol - t_unpol > 6.0 * sigma_diff); /* the angle is one where it shows */
    CHECK(on - off > 6.0 * sigma_diff);
    scene_free(&s);
}

/* Channel means against the truth, and the mean of z² = ((value − truth) / stderr)² over
 * every pixel and channel: about 15/13 (Student's t with B − 1 = 15 degrees of freedom) when
 * the error bars are right. */
static void check_white(const mc_image *img, double truth)
{
    long np = (long)img->width * img->height;
    double mean[3] = {0, 0, 0}, var[3] = {0, 0, 0}, z2 = 0.0;
    for (long p = 0; p < np; p++) {
        for (int c = 0; c < 3; c++) {
            double v = img->rgb[3 * p + c], e = img->rgb_stderr[3 * p + c];
            z2 += (v - truth) * (v - truth) / (e * e) / (3.0 * np);
            mean[c] += v / np;
            var[c] += e * e / ((double)np * np);
        }
    }
    printf("unobstructed: rgb %.6f %.6f %.6f (truth %.6f), mean z^2 %.3f\n", mean[0], mean[1],
           mean[2], truth, z2);
    /* The D65 table's own white is (1.000036, 1.000032, 0.999571): 5e-4 slack. */
    for (int c = 0; c < 3; c++)
        CHECK_NEAR(mean[c], truth, 4.0 * sqrt(var[c]) + 5e-4 * truth);
    CHECK(z2 > 0.6 && z2 < 1.8);
}

static void test_unobstructed(void)
{
    const double lux = 3.0, theta = 30.0 * MC_TEST_PI / 180.0;
    scene s;
    CHECK(mc_test_scene_init(&s, vec3_make(sin(theta), -cos(theta), 0), lux, vec3_make(0, 1, 0),
                             -1.0, 1.0));
    CHECK(mc_test_box(&s, vec3_make(-2, 0, -2), vec3_make(2, 1, 2)));
    /* The bottom face's shadow, x ∈ [−2, 2] + tan θ, z ∈ [−2, 2], holds this rectangle. */
    mc_desc desc = {.scene = &s, .photons = 400000, .seed = 3, .width = 8, .height = 8,
                    .extent = {-1.0, -1.5, 2.0, 1.5}};
    mc_image img = {0};
    cx_diag d = {0};
    CHECK(mc_run(&desc, &img, &d) == CX_OK);
    check_white(&img, lux * cos(theta));
    CHECK_NEAR(img.plane_flux, img.incident_flux, 4.0 * img.plane_flux_stderr);
    CHECK(img.missed_flux == 0.0 && img.cutoff_flux == 0.0);
    mc_image_free(&img);
    scene_free(&s);
}

/* Beer–Lambert inside a grey slab (KHR_materials_volume colour 0.5 after 0.01): internal
 * transmittance τ = 0.5 per pass, so T = (1 − R)² τ / (1 − R² τ²) and the absorbed share is
 * (1 − R)(1 − τ)(1 + R τ) / (1 − R² τ²), R = ((n − 1)/(n + 1))². */
static void test_absorbing_slab(void)
{
    const double n = 1.5, tau = 0.5, r = pow((n - 1.0) / (n + 1.0), 2);
    scene s;
    CHECK(make_slab(&s, vec3_make(0, -1, 0), n));
    scene_material *m = &s.casters[0].material;
    m->attenuation_distance = 0.01;
    m->attenuation_color[0] = m->attenuation_color[1] = m->attenuation_color[2] = tau;
    m->has_volume = true;
    CHECK_REL(mc_attenuation_coefficient(m, 500.0), -log(tau) / 0.01, 1e-12);
    mc_desc desc = {.scene = &s, .photons = 200000, .seed = 4, .lambda_nm = 550.0,
                    .width = 2, .height = 2, .extent = {-1, -1, 1, 1}};
    mc_image img = {0};
    cx_diag d = {0};
    CHECK(mc_run(&desc, &img, &d) == CX_OK);
    double t_expect = (1 - r) * (1 - r) * tau / (1 - r * r * tau * tau);
    double a_expect = (1 - r) * (1 - tau) * (1 + r * tau) / (1 - r * r * tau * tau);
    double frac = img.plane_flux / img.incident_flux;
    double sigma = img.plane_flux_stderr / img.incident_flux;
    printf("absorbing: T %.6f +- %.6f (expect %.6f), absorbed %.6f (expect %.6f)\n", frac,
           sigma, t_expect, img.absorbed_flux / img.incident_flux, a_expect);
    CHECK_NEAR(frac, t_expect, 4.0 * sigma);
    CHECK_NEAR(img.absorbed_flux / img.incident_flux, a_expect, 0.01 * a_expect);
    CHECK_REL(img.plane_flux + img.absorbed_flux + img.missed_flux + img.cutoff_flux,
              img.incident_flux, 1e-9);
    mc_image_free(&img);
    /* A red attenuation colour absorbs blue light more than red light. */
    m->attenuation_color[0] = 0.9, m->attenuation_color[1] = m->attenuation_color[2] = 0.1;
    CHECK(mc_attenuation_coefficient(m, 450.0) > 3.0 * mc_attenuation_coefficient(m, 630.0));
    scene_free(&s);
}

/* models/slab.gltf (20 × 2 × 20 mm N-BK7) under a vertical sun at the d line: its sides are
 * not lit and the light never reaches them, so the infinite-slab law holds exactly. */
static void test_model_slab(const char *models_dir)
{
    scene s;
    cx_diag d = {0};
    if (!check_load_model(models_dir, "slab.gltf", &s))
        return;
    CHECK(scene_set_light_direction(&s, vec3_make(0, -1, 0), &d) == CX_OK);
    mc_desc desc = {.scene = &s, .photons = 300000, .seed = 2, .lambda_nm = OPTICS_LAMBDA_D_NM,
                    .width = 4, .height = 4, .extent = {-0.011, -0.011, 0.011, 0.011}};
    mc_image img = {0};
    CHECK(mc_run(&desc, &img, &d) == CX_OK);
    double n = s.casters[0].material.ior; /* n_d by the KHR law's definition */
    double expect = 2.0 * n / (1.0 + n * n);
    double frac = img.plane_flux / img.incident_flux;
    double sigma = img.plane_flux_stderr / img.incident_flux;
    printf("slab.gltf: n_d %.4f, fraction %.6f +- %.6f, expected %.6f\n", n, frac, sigma, expect);
    CHECK_NEAR(frac, expect, 4.0 * sigma);
    CHECK(sigma > 0.0 && sigma < 0.01 * frac);
    /* Everything lands in the slab's shadow, the 20 mm square: inside the extent. */
    CHECK_NEAR(img.image_flux, img.plane_flux, 1e-12);
    mc_image_free(&img);
    scene_free(&s);
}

int main(int argc, char **argv)
{
    test_model_slab(argc > 1 ? argv[1] : "models");
    test_normal_incidence();
    test_absorbing_slab();
    test_oblique_polarization();
    test_unobstructed();
    return check_finish();
}
