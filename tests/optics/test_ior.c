/* n(λ): the KHR_materials_dispersion law, the literature presets and the Abbe number, against
 * the derived tables and figures of optics-data.md. */
#include "optics/optics.h"
#include "tests/check.h"

#include <string.h>

/* The spec's rearranged form: n = n_d + (n_d − 1)/V_d · (523655/λ² − 1.5168). */
static double khr_rearranged(double n_d, double v_d, double lambda_nm)
{
    return n_d + (n_d - 1.0) / v_d * (523655.0 / (lambda_nm * lambda_nm) - 1.5168);
}

static void test_khr_diamond(void)
{
    optics_ior_model m = optics_make_khr_ior(2.42, 0.36);
    /* optics-data.md, derived to 4 decimals: half a unit of the last place, plus slack */
    const double lambda[5] = {380.0, 486.13, 587.56, 656.27, 780.0};
    const double table[5] = {2.4739, 2.4379, 2.4200, 2.4123, 2.4032};
    for (int i = 0; i < 5; i++) {
        CHECK_NEAR(optics_ior(&m, lambda[i]), table[i], 5.5e-5);
        CHECK_NEAR(optics_ior(&m, lambda[i]), khr_rearranged(2.42, 20.0 / 0.36, lambda[i]), 2e-6);
    }
    CHECK_NEAR(optics_ior(&m, OPTICS_LAMBDA_D_NM), 2.42, 1e-14);
    CHECK_REL(optics_abbe_number(&m), 20.0 / 0.36, 1e-12);
    CHECK(!optics_ior_is_constant(&m));
    /* normal dispersion: n falls with λ */
    for (double l = 380.0; l < 780.0; l += 1.0)
        CHECK(optics_ior(&m, l + 1.0) < optics_ior(&m, l));
}

static void test_khr_family(void)
{
    /* DispersionTest sample: every ior × dispersion reproduces n_d and V_d = 20/dispersion */
    const double iors[5] = {1.0, 1.33, 1.5, 1.76, 2.42};
    const double disps[5] = {0.0, 0.5, 1.0, 2.0, 5.0};
    for (int i = 0; i < 5; i++) {
        for (int j = 0; j < 5; j++) {
            optics_ior_model m = optics_make_khr_ior(iors[i], disps[j]);
            CHECK_NEAR(optics_ior(&m, OPTICS_LAMBDA_D_NM), iors[i], 1e-14);
            for (double l = 380.0; l <= 780.0; l += 20.0)
                CHECK(optics_ior(&m, l) >= 1.0);
            bool constant = disps[j] == 0.0 || iors[i] == 1.0;
            CHECK(optics_ior_is_constant(&m) == constant);
            if (constant) {
                CHECK_NEAR(optics_ior(&m, 400.0), iors[i], 0.0);
                CHECK(isinf(optics_abbe_number(&m)));
            } else {
                CHECK_REL(optics_abbe_number(&m), 20.0 / disps[j], 1e-12);
            }
        }
    }
}

typedef struct literature {
    const char *name;
    double n[6]; /* at 400, 486.13, 550, 587.56, 656.27, 700 nm (5 decimals) */
    double n_d, v_d, v_tol;
} literature;

static void test_sellmeier_presets(void)
{
    const double lambda[6] = {400.0, 486.13, 550.0, 587.56, 656.27, 700.0};
    const literature lit[4] = {
        {"diamond", {2.46413, 2.43554, 2.42295, 2.41749, 2.40991, 2.40624}, 2.41749, 55.3, 0.05},
        {"n-bk7", {1.53085, 1.52238, 1.51852, 1.51680, 1.51432, 1.51306}, 1.51680, 64.17, 0.01},
        {"fused-silica", {1.47012, 1.46313, 1.45991, 1.45846, 1.45637, 1.45529}, 1.45846, 67.8,
         0.05},
        {"sapphire", {1.78652, 1.77551, 1.77045, 1.76817, 1.76488, 1.76321}, 1.76817, 72.3, 0.05},
    };
    for (int i = 0; i < 4; i++) {
        optics_ior_model m;
        CHECK(optics_ior_preset(lit[i].name, &m));
        CHECK(m.kind == OPTICS_IOR_SELLMEIER);
        CHECK(strcmp(m.name, lit[i].name) == 0);
        /* a table entry is rounded to 5 decimals: 5e-6 of rounding, 1e-5 allowed */
        for (int k = 0; k < 6; k++)
            CHECK_NEAR(optics_ior(&m, lambda[k]), lit[i].n[k], 1e-5);
        CHECK_NEAR(m.ior, lit[i].n_d, 1e-5);
        CHECK_NEAR(optics_abbe_number(&m), lit[i].v_d, lit[i].v_tol);
        CHECK_REL(m.dispersion, 20.0 / optics_abbe_number(&m), 1e-12);
        CHECK(!optics_ior_is_constant(&m));
    }
}

static void test_other_laws(void)
{
    optics_ior_model rutile, moissanite;
    CHECK(optics_ior_preset("rutile", &rutile));
    CHECK(optics_ior_preset("moissanite", &moissanite));
    /* optics-data.md: n_d ≈ 2.614, V_d ≈ 9.9; n_d ≈ 2.648, V_d ≈ 26 */
    CHECK_NEAR(rutile.ior, 2.614, 5e-4);
    CHECK_NEAR(optics_abbe_number(&rutile), 9.9, 0.1);
    CHECK_NEAR(moissanite.ior, 2.648, 5e-4);
    CHECK_NEAR(optics_abbe_number(&moissanite), 26.0, 1.0);
    /* the laws themselves at the d line, written out: n² = 5.913 + 0.2441 / (λ² − 0.0803) */
    double l2 = 0.58756 * 0.58756;
    CHECK_NEAR(optics_ior(&rutile, 587.56), sqrt(5.913 + 0.2441 / (l2 - 0.0803)), 1e-14);
    for (double l = 380.0; l < 780.0; l += 5.0) {
        CHECK(optics_ior(&rutile, l + 5.0) < optics_ior(&rutile, l));
        CHECK(optics_ior(&moissanite, l + 5.0) < optics_ior(&moissanite, l));
    }
}

static void test_cauchy_and_constant(void)
{
    /* A Cauchy law with only A is constant; with B its Abbe number is
     * (n_d − 1) / (B (λF⁻² − λC⁻²)), λ in µm. */
    optics_ior_model m = {.kind = OPTICS_IOR_CAUCHY, .b = {1.5046, 0.00420, 0.0}};
    double f = 1.0 / (0.48613 * 0.48613), c = 1.0 / (0.65627 * 0.65627);
    double n_d = 1.5046 + 0.00420 / (0.58756 * 0.58756);
    CHECK_NEAR(optics_ior(&m, 587.56), n_d, 1e-14);
    CHECK_REL(optics_abbe_number(&m), (n_d - 1.0) / (0.00420 * (f - c)), 1e-10);
    CHECK(!optics_ior_is_constant(&m));
    optics_ior_model flat = {.kind = OPTICS_IOR_CAUCHY, .b = {1.7, 0.0, 0.0}};
    CHECK(optics_ior_is_constant(&flat));
    optics_ior_model k = {.kind = OPTICS_IOR_CONSTANT, .ior = 1.33};
    CHECK(optics_ior_is_constant(&k));
    CHECK_NEAR(optics_ior(&k, 700.0), 1.33, 0.0);
    CHECK(isinf(optics_abbe_number(&k)));
}

static void test_preset_names(void)
{
    optics_ior_model m;
    CHECK(optics_ior_preset("Diamond", &m));
    CHECK(optics_ior_preset("N-BK7", &m));
    CHECK(!optics_ior_preset("unobtainium", &m));
    CHECK(!optics_ior_preset("diamon", &m));
    CHECK(!optics_ior_preset("diamonds", &m));
    CHECK(!optics_ior_preset("", &m));
    CHECK(!optics_ior_preset(NULL, &m));
    /* every name in the list resolves */
    char list[256];
    snprintf(list, sizeof list, "%s", optics_ior_preset_names());
    int names = 0;
    for (char *tok = strtok(list, ", "); tok; tok = strtok(NULL, ", ")) {
        CHECK(optics_ior_preset(tok, &m));
        names++;
    }
    CHECK(names == 6);
}

int main(void)
{
    test_khr_diamond();
    test_khr_family();
    test_sellmeier_presets();
    test_other_laws();
    test_cauchy_and_constant();
    test_preset_names();
    return check_finish();
}
