/* Wavelength samples and hats: placement, partition of unity, colour weights against brute-force
 * integration, D65 white by construction, explicit lists and rejected input. */
#include "optics/optics.h"
#include "tests/check.h"

#include <string.h>

/* ∫ weight(λ) S(λ) cmf(λ) dλ by the midpoint rule at 0.002 nm (k < 0: no hat), in XYZ. */
static void brute_xyz(const optics_samples *s, int k, double out[3])
{
    const double h = 0.002;
    out[0] = out[1] = out[2] = 0.0;
    for (double l = 380.0 + 0.5 * h; l < 780.0; l += h) {
        double xyz[3];
        optics_cmf(l, xyz);
        double w = optics_spectrum_power(s->spectrum, l) * h;
        if (k >= 0)
            w *= optics_samples_hat(s, k, l);
        for (int c = 0; c < 3; c++)
            out[c] += w * xyz[c];
    }
}

static void check_partition_of_unity(const optics_samples *s)
{
    for (double l = 380.0; l <= 780.0; l += 0.037) {
        double sum = 0.0;
        for (int k = 0; k < s->count; k++) {
            double h = optics_samples_hat(s, k, l);
            CHECK(h >= 0.0 && h <= 1.0);
            sum += h;
        }
        CHECK_NEAR(sum, 1.0, 1e-12);
    }
    for (int k = 0; k < s->count; k++)
        for (int j = 0; j < s->count; j++)
            CHECK_NEAR(optics_samples_hat(s, k, s->lambda_nm[j]), j == k ? 1.0 : 0.0, 0.0);
}

static void test_d65_white(void)
{
    const int counts[6] = {1, 3, 5, 20, 1000, OPTICS_MAX_SAMPLES};
    for (int i = 0; i < 6; i++) {
        optics_samples s;
        cx_diag d = {0};
        CHECK(optics_samples_init(&s, &(optics_samples_desc){.count = counts[i]}, &d) == CX_OK);
        CHECK(s.count == counts[i]);
        double rgb[3] = {0, 0, 0}, lum = 0.0;
        for (int k = 0; k < s.count; k++) {
            CHECK_NEAR(s.lambda_nm[k], 380.0 + (k + 0.5) * 400.0 / counts[i], 1e-12);
            for (int c = 0; c < 3; c++)
                rgb[c] += s.rgb[k][c];
            lum += s.luminance[k];
            CHECK(s.luminance[k] > 0.0);
        }
        for (int c = 0; c < 3; c++)
            CHECK_NEAR(rgb[c], 1.0, 1e-3);
        CHECK_NEAR(lum, 1.0, 1e-12);
        if (counts[i] <= 20)
            check_partition_of_unity(&s);
        optics_samples_deinit(&s);
    }
}

/* c_k against brute-force quadrature; the exact piecewise integration must agree with it to
 * the quadrature's own error (about 1e-7 relative at 0.002 nm). */
static void test_weights_brute_force(optics_spectrum spectrum, const double *lambdas, int count)
{
    optics_samples s;
    cx_diag d = {0};
    optics_samples_desc desc = {.count = count, .lambdas = lambdas, .spectrum = spectrum};
    CHECK(optics_samples_init(&s, &desc, &d) == CX_OK);
    double total[3];
    brute_xyz(&s, -1, total);
    for (int k = 0; k < s.count; k++) {
        double xyz[3], rgb[3];
        brute_xyz(&s, k, xyz);
        for (int c = 0; c < 3; c++)
            xyz[c] /= total[1];
        optics_xyz_to_linear_srgb(xyz, rgb);
        for (int c = 0; c < 3; c++)
            CHECK_NEAR(s.rgb[k][c], rgb[c], 1e-6);
        CHECK_NEAR(s.luminance[k], xyz[1], 1e-7);
    }
    optics_samples_deinit(&s);
}

static void test_single_sample(void)
{
    /* N = 1: λ = 580 nm, h ≡ 1, c_0 = the light's own colour at unit luminance */
    optics_samples s;
    cx_diag d = {0};
    CHECK(optics_samples_init(&s, &(optics_samples_desc){.count = 1}, &d) == CX_OK);
    CHECK_NEAR(s.lambda_nm[0], 580.0, 0.0);
    CHECK_NEAR(s.luminance[0], 1.0, 1e-15);
    for (double l = 380.0; l <= 780.0; l += 7.0)
        CHECK_NEAR(optics_samples_hat(&s, 0, l), 1.0, 0.0);
    CHECK(optics_samples_hat(&s, 0, 379.0) == 0.0 && optics_samples_hat(&s, 1, 500.0) == 0.0);
    /* exact integrals, not the 5 nm sums: D65 is white within 5e-4, not 1.2e-4 */
    for (int c = 0; c < 3; c++)
        CHECK_NEAR(s.rgb[0][c], 1.0, 1e-3);
    double colour[3];
    optics_samples_deinit(&s);
    test_weights_brute_force(OPTICS_SPECTRUM_D65, NULL, 1);
    CHECK(optics_samples_init(&s, &(optics_samples_desc){.count = 1}, &d) == CX_OK);
    memcpy(colour, s.rgb[0], sizeof colour);
    optics_samples_deinit(&s);
    /* a laser line given explicitly is the same, wherever it sits */
    double l532 = 532.0;
    CHECK(optics_samples_init(&s, &(optics_samples_desc){.count = 1, .lambdas = &l532}, &d) ==
          CX_OK);
    CHECK(s.count == 1 && s.lambda_nm[0] == 532.0);
    for (int c = 0; c < 3; c++)
        CHECK_NEAR(s.rgb[0][c], colour[c], 1e-15);
    CHECK_NEAR(s.luminance[0], 1.0, 1e-15);
    optics_samples_deinit(&s);
}

static void test_defaults_and_lists(void)
{
    optics_samples s;
    cx_diag d = {0};
    CHECK(optics_samples_init(&s, &(optics_samples_desc){0}, &d) == CX_OK);
    CHECK(s.count == 3 && s.spectrum == OPTICS_SPECTRUM_D65);
    /* the outer hats lean blue and red; the middle one, nearest the peak of ȳ, carries the most
     * luminous flux */
    CHECK(s.rgb[0][2] > s.rgb[0][0] && s.rgb[0][2] > s.rgb[0][1]);
    CHECK(s.rgb[2][0] > s.rgb[2][1] && s.rgb[2][0] > s.rgb[2][2]);
    CHECK(s.luminance[1] > s.luminance[0] && s.luminance[1] > s.luminance[2]);
    optics_samples_deinit(&s);
    CHECK(optics_samples_init(&s, NULL, &d) == CX_OK && s.count == 3);
    optics_samples_deinit(&s);
    optics_samples_deinit(&s); /* twice is harmless */

    const double rgbish[3] = {450.0, 532.0, 650.0};
    CHECK(optics_samples_init(&s, &(optics_samples_desc){.count = 3, .lambdas = rgbish}, &d) ==
          CX_OK);
    check_partition_of_unity(&s);
    double sum = 0.0;
    for (int k = 0; k < 3; k++)
        sum += s.rgb[k][1];
    CHECK_NEAR(sum, 1.0, 1e-3);
    optics_samples_deinit(&s);
    const double ends[2] = {380.0, 780.0};
    CHECK(optics_samples_init(&s, &(optics_samples_desc){.count = 2, .lambdas = ends}, &d) ==
          CX_OK);
    check_partition_of_unity(&s);
    optics_samples_deinit(&s);
    CHECK(d.status == CX_OK);
}

static void expect_rejected(optics_samples_desc desc)
{
    optics_samples s;
    memset(&s, 0x5a, sizeof s);
    cx_diag d = {0};
    CHECK(optics_samples_init(&s, &desc, &d) == CX_INPUT);
    CHECK(d.status == CX_INPUT && d.message[0] != '\0' && !strchr(d.message, '\n'));
    CHECK(s.count == 0 && s.lambda_nm == NULL && s.rgb == NULL && s.luminance == NULL);
    optics_samples_deinit(&s);
}

static void test_invalid(void)
{
    expect_rejected((optics_samples_desc){.count = -1});
    expect_rejected((optics_samples_desc){.count = OPTICS_MAX_SAMPLES + 1});
    expect_rejected((optics_samples_desc){.count = 1, .spectrum = (optics_spectrum)7});
    const double same[2] = {500.0, 500.0}, down[2] = {600.0, 500.0}, low[1] = {379.0};
    const double high[1] = {781.0}, nan[2] = {500.0, NAN}, inf[1] = {INFINITY};
    expect_rejected((optics_samples_desc){.count = 2, .lambdas = same});
    expect_rejected((optics_samples_desc){.count = 2, .lambdas = down});
    expect_rejected((optics_samples_desc){.count = 1, .lambdas = low});
    expect_rejected((optics_samples_desc){.count = 1, .lambdas = high});
    expect_rejected((optics_samples_desc){.count = 2, .lambdas = nan});
    expect_rejected((optics_samples_desc){.count = 1, .lambdas = inf});
}

int main(void)
{
    test_d65_white();
    test_weights_brute_force(OPTICS_SPECTRUM_D65, NULL, 3);
    test_weights_brute_force(OPTICS_SPECTRUM_EQUAL, NULL, 7);
    const double uneven[4] = {401.3, 433.0, 587.56, 701.0};
    test_weights_brute_force(OPTICS_SPECTRUM_D65, uneven, 4);
    test_single_sample();
    test_defaults_and_lists();
    test_invalid();
    return check_finish();
}
