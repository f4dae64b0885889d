/* The report's maths against independent oracles: CIEDE2000 against the published test pairs
 * of Sharma, Wu and Dalal (2005, Table 1), CIELAB of the sRGB primaries and white, relative L2
 * and energy errors in closed form, block means, the Pareto front by brute force, PFM round
 * trips through io_write_pfm, and the plot's PNG. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "io/image.h"
#include "report/report.h"

/* L1 a1 b1 L2 a2 b2 ΔE00, from Sharma, Wu, Dalal, Color Res. Appl. 30 (2005), Table 1. */
static const double sharma[][7] = {
    {50.0000, 2.6772, -79.7751, 50.0000, 0.0000, -82.7485, 2.0425},
    {50.0000, 3.1571, -77.2803, 50.0000, 0.0000, -82.7485, 2.8615},
    {50.0000, 2.8361, -74.0200, 50.0000, 0.0000, -82.7485, 3.4412},
    {50.0000, -1.3802, -84.2814, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, 0.0000, 0.0000, 50.0000, -1.0000, 2.0000, 2.3669},
    {50.0000, 2.5000, 0.0000, 73.0000, 25.0000, -18.0000, 27.1492},
    {50.0000, 2.5000, 0.0000, 61.0000, -5.0000, 29.0000, 22.8977},
    {50.0000, 2.5000, 0.0000, 56.0000, -27.0000, -3.0000, 31.9030},
    {50.0000, 2.5000, 0.0000, 58.0000, 24.0000, 15.0000, 19.4535},
    {60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644},
};

static void test_ciede2000(void)
{
    for (size_t k = 0; k < sizeof sharma / sizeof sharma[0]; k++) {
        const double *p = sharma[k];
        CHECK_NEAR(report_ciede2000(p, p + 3), p[6], 1e-4);
        CHECK_NEAR(report_ciede2000(p + 3, p), p[6], 1e-4); /* symmetric */
        CHECK_NEAR(report_ciede2000(p, p), 0.0, 1e-12);
    }
}

static void test_lab(void)
{
    double lab[3];
    report_srgb_to_lab((double[3]){1, 1, 1}, lab); /* the D65 white */
    CHECK_NEAR(lab[0], 100.0, 1e-3);
    CHECK_NEAR(lab[1], 0.0, 1e-2);
    CHECK_NEAR(lab[2], 0.0, 1e-2);
    report_srgb_to_lab((double[3]){0, 0, 0}, lab);
    CHECK_NEAR(lab[0], 0.0, 1e-9);
    /* sRGB red: L* 53.24, a* 80.09, b* 67.20 (the standard primaries through CIE 1976). */
    report_srgb_to_lab((double[3]){1, 0, 0}, lab);
    CHECK_NEAR(lab[0], 53.24, 0.05);
    CHECK_NEAR(lab[1], 80.09, 0.1);
    CHECK_NEAR(lab[2], 67.20, 0.1);
    /* Mid grey 0.5 display value: Y = 0.2140, L* = 116 Y^(1/3) − 16 = 53.39. */
    report_srgb_to_lab((double[3]){0.5, 0.5, 0.5}, lab);
    CHECK_NEAR(lab[0], 53.39, 0.02);
}

static void test_compare(void)
{
    enum { W = 8, H = 4 };
    float ref[W * H * 3], img[W * H * 3];
    for (int k = 0; k < W * H * 3; k++)
        ref[k] = (float)(1 + k % 5), img[k] = 1.1f * ref[k];
    report_errors e = report_compare(W, H, ref, ref);
    CHECK_NEAR(e.rel_l2, 0.0, 0.0);
    CHECK_NEAR(e.mean_de2000, 0.0, 1e-12);
    e = report_compare(W, H, ref, img); /* a uniform 10 % gain */
    CHECK_NEAR(e.rel_l2, 0.1, 1e-6);
    CHECK_NEAR(e.energy_error, 0.1, 1e-6);
    CHECK(e.mean_de2000 > 0.0);
    memset(img, 0, sizeof img); /* black against anything: rel. L2 = 1, energy −1 */
    e = report_compare(W, H, ref, img);
    CHECK_NEAR(e.rel_l2, 1.0, 1e-12);
    CHECK_NEAR(e.energy_error, -1.0, 1e-12);
}

static void test_downsample(void)
{
    enum { W = 5, H = 3 };
    float rgb[W * H * 3];
    for (int k = 0; k < W * H; k++)
        for (int c = 0; c < 3; c++)
            rgb[3 * k + c] = (float)(k + c);
    int ow, oh;
    float *o = report_downsample(W, H, rgb, 2, false, &ow, &oh);
    CHECK(o && ow == 3 && oh == 2);
    /* Block (0,0): pixels 0, 1, 5, 6 → mean 3; partial block (2,1): pixel 14 alone. */
    CHECK_NEAR(o[0], 3.0, 1e-6);
    CHECK_NEAR(o[3 * (1 * 3 + 2) + 1], 15.0, 1e-6);
    free(o);
    for (int k = 0; k < W * H * 3; k++)
        rgb[k] = 2.0f;
    o = report_downsample(W, H, rgb, 2, true, &ow, &oh); /* σ/√n for n equal errors */
    CHECK_NEAR(o[0], 1.0, 1e-6);
    CHECK_NEAR(o[3 * 2], 2.0 / sqrt(2.0), 1e-6);
    free(o);
}

static void test_pareto(void)
{
    double t[] = {1, 2, 3, 4, 2, 5}, e[] = {0.5, 0.4, 0.45, 0.1, 0.4, 0.1};
    bool front[6];
    report_pareto(t, e, 6, front);
    bool expect[] = {true, true, false, true, true, false};
    for (int k = 0; k < 6; k++)
        CHECK(front[k] == expect[k]);
}

static void test_pfm_and_plot(const char *dir)
{
    enum { W = 7, H = 3 };
    float rgb[W * H * 3];
    for (int k = 0; k < W * H * 3; k++)
        rgb[k] = (float)k * 0.25f - 3.0f;
    char path[1024];
    snprintf(path, sizeof path, "%s/report_metrics.pfm", dir);
    cx_diag d = {0};
    CHECK(io_write_pfm(path, W, H, rgb, &d) == CX_OK);
    int w = 0, h = 0;
    float *back = NULL;
    CHECK(report_pfm_load(path, &w, &h, &back, &d) == CX_OK);
    CHECK(w == W && h == H && back && memcmp(back, rgb, sizeof rgb) == 0);
    free(back);
    FILE *f = fopen(path, "wb"); /* truncated: a clean CX_INPUT */
    fputs("PF\n7 3\n-1\n", f);
    fclose(f);
    d = (cx_diag){0};
    CHECK(report_pfm_load(path, &w, &h, &back, &d) == CX_INPUT);
    double x[] = {1, 10, 100}, y[] = {1, 0.1, 0.01};
    report_curve c = {.label = "slope -1", .count = 3, .x = x, .y = y, .line = true};
    snprintf(path, sizeof path, "%s/report_plot.png", dir);
    d = (cx_diag){0};
    CHECK(report_plot_write(path, &(report_plot_desc){.curve_count = 1, .curves = &c}, &d) ==
          CX_OK);
    f = fopen(path, "rb");
    unsigned char sig[8] = {0};
    CHECK(f && fread(sig, 1, 8, f) == 8 && memcmp(sig, "\x89PNG", 4) == 0);
    if (f)
        fclose(f);
}

int main(int argc, char **argv)
{
    test_ciede2000();
    test_lab();
    test_compare();
    test_downsample();
    test_pareto();
    test_pfm_and_plot(argc > 1 ? argv[1] : ".");
    return check_finish();
}
