/* A 60° N-BK7 prism at minimum deviation (optics-data.md): n = sin((A + D)/2) / sin(A/2).
 * Light of one wavelength enters the left face at (A + D)/2, runs parallel to the base and
 * leaves the right face at the mirror angle, turned by D; its exit points are the mirror
 * images of the uniform entry points, so the spot's centroid is the right face's centre
 * carried along the exit direction to the plane x = X. The base is lit too (the light rises
 * towards it at D/2) and its external reflection leaves in exactly the same direction, in a
 * band next to the spot: the window holds both, with Fresnel weights computed here.
 * Checks: the window's flux and centroid, and the exit direction from the centroid's shift
 * between two plane distances (the same seed traces the same photons), within 0.02° of D. */
#include <stdio.h>

#include "check.h"
#include "mc/mc.h"
#include "mc_scenes.h"

/* Schott N-BK7 Sellmeier law, λ in µm (optics-data.md). */
static double n_bk7(double lambda_nm)
{
    static const double b[3] = {1.03961212, 0.231792344, 1.01046945};
    static const double c[3] = {0.00600069867, 0.0200179144, 103.560653};
    double l2 = lambda_nm * lambda_nm * 1e-6, n2 = 1.0;
    for (int k = 0; k < 3; k++)
        n2 += b[k] * l2 / (l2 - c[k]);
    return sqrt(n2);
}

static const double apex = 60.0 * MC_TEST_PI / 180.0;

/* Minimum deviation at λ and the v (= y) where the spot's centroid lands. */
static double min_deviation(double lambda_nm)
{
    return 2.0 * asin(n_bk7(lambda_nm) * sin(0.5 * apex)) - apex;
}

/* Textbook Fresnel from air into n at incidence angle i: unpolarised R, and ½(T_s² + T_p²),
 * the transmittance through two faces crossed at the same angle (in, and out by symmetry). */
static void fresnel_air(double i, double n, double *r, double *t2)
{
    double ci = cos(i), ct = sqrt(1.0 - pow(sin(i) / n, 2));
    double rs = pow((ci - n * ct) / (ci + n * ct), 2), rp = pow((n * ci - ct) / (n * ci + ct), 2);
    *r = 0.5 * (rs + rp);
    *t2 = 0.5 * ((1.0 - rs) * (1.0 - rs) + (1.0 - rp) * (1.0 - rp));
}

/* The window's expected share of the incident flux and its centroid on the plane x = X. */
static double predicted_v(double dev, double x_plane, double *fraction)
{
    double h = 0.5 / tan(0.5 * apex); /* base 1: apex height */
    double i = 0.5 * (apex + dev), n = n_bk7(OPTICS_LAMBDA_D_NM), r_left, t2, r_base, t_base;
    fresnel_air(i, n, &r_left, &t2);
    fresnel_air(0.5 * MC_TEST_PI - 0.5 * dev, n, &r_base, &t_base);
    /* Lit cross-sections per unit length: left face cos i, base sin(D/2). */
    double lit = cos(i) + sin(0.5 * dev);
    double w_main = cos(i) / lit * t2, w_base = sin(0.5 * dev) / lit * r_base;
    double v_main = 0.5 * h - (x_plane - 0.25) * tan(0.5 * dev);
    double v_base = -x_plane * tan(0.5 * dev);
    *fraction = w_main + w_base;
    return (w_main * v_main + w_base * v_base) / (w_main + w_base);
}

/* Centroid along v of the luminance in the image. */
static double centroid_v(const mc_image *img, double *flux)
{
    double sum = 0.0, moment = 0.0, dv = (img->extent[3] - img->extent[1]) / img->height;
    for (int j = 0; j < img->height; j++)
        for (int i = 0; i < img->width; i++) {
            double y = mc_test_luminance(img->rgb + 3L * (j * img->width + i));
            sum += y;
            moment += y * (img->extent[1] + (j + 0.5) * dv);
        }
    *flux = sum;
    return moment / sum;
}

/* Runs the prism at one wavelength lit at the d line's minimum deviation angle, the plane at
 * x = x_plane, the window 1.5 × 1.5 around centre_v. */
static double spot_v(double lambda_nm, double x_plane, double centre_v, double *window_fraction)
{
    double dev_d = min_deviation(OPTICS_LAMBDA_D_NM);
    scene s;
    CHECK(mc_test_scene_init(&s, vec3_make(cos(0.5 * dev_d), sin(0.5 * dev_d), 0), 1.0,
                             vec3_make(1, 0, 0), x_plane, 1.5));
    CHECK(mc_test_prism(&s, 1.0, apex, 1.0));
    optics_ior_model bk7;
    CHECK(optics_ior_preset("n-bk7", &bk7));
    mc_desc desc = {.scene = &s, .ior = &bk7, .photons = 200000, .seed = 11,
                    .lambda_nm = lambda_nm, .width = 4, .height = 600,
                    .extent = {-0.75, centre_v - 0.75, 0.75, centre_v + 0.75}};
    mc_image img = {0};
    cx_diag d = {0};
    CHECK(mc_run(&desc, &img, &d) == CX_OK);
    double flux;
    double v = centroid_v(&img, &flux);
    double area = 1.5 * 1.5 / (img.width * img.height);
    *window_fraction = flux * area / img.incident_flux;
    mc_image_free(&img);
    scene_free(&s);
    return v;
}

int main(void)
{
    const double deg = MC_TEST_PI / 180.0, x1 = 10.0, x2 = 20.0;
    double dev = min_deviation(OPTICS_LAMBDA_D_NM);
    printf("N-BK7 n_d %.5f, D %.4f deg\n", n_bk7(OPTICS_LAMBDA_D_NM), dev / deg);
    CHECK_NEAR(dev / deg, 38.6467, 1e-3); /* optics-data.md */
    double frac_expect, frac, frac2, unused;
    double pred = predicted_v(dev, x1, &frac_expect), pred2 = predicted_v(dev, x2, &unused);
    double v = spot_v(OPTICS_LAMBDA_D_NM, x1, pred, &frac);
    double v2 = spot_v(OPTICS_LAMBDA_D_NM, x2, pred2, &frac2);
    double dev_measured = 2.0 * atan((v - v2) / (x2 - x1));
    printf("d line: centroid v %.5f (predicted %.5f), window %.4f (predicted %.4f)\n", v, pred,
           frac, frac_expect);
    printf("d line: deviation from the shift %.4f deg\n", dev_measured / deg);
    CHECK_NEAR(dev_measured / deg, dev / deg, 0.02);
    CHECK_NEAR(v, pred, 0.005);
    CHECK_NEAR(frac, frac_expect, 0.01 * frac_expect);
    CHECK_NEAR(frac2, frac, 1e-3 * frac); /* nothing else enters or leaves the window */
    /* Blue (F line) deviates more than red (C line): its spot lies lower. */
    double f_frac, c_frac;
    double v_f = spot_v(OPTICS_LAMBDA_F_NM, x1, pred, &f_frac);
    double v_c = spot_v(OPTICS_LAMBDA_C_NM, x1, pred, &c_frac);
    printf("F line v %.5f, C line v %.5f\n", v_f, v_c);
    CHECK(v_f < v - 0.01 && v_c > v + 0.005);
    return check_finish();
}
