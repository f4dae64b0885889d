/* Colour matching, light spectra and the wavelength samples with their hat functions. */
#include "optics/cie_tables.h"
#include "optics/optics.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Cell i and the fraction t within it for λ on the 5 nm grid; false outside 380–780 nm. */
static bool table_cell(double lambda_nm, int *i, double *t)
{
    if (!(lambda_nm >= OPTICS_LAMBDA_MIN_NM && lambda_nm <= OPTICS_LAMBDA_MAX_NM))
        return false;
    double pos = (lambda_nm - OPTICS_TABLE_FIRST_NM) / OPTICS_TABLE_STEP_NM;
    int cell = (int)floor(pos);
    if (cell > OPTICS_TABLE_COUNT - 2)
        cell = OPTICS_TABLE_COUNT - 2;
    *i = cell;
    *t = pos - cell;
    return true;
}

void optics_cmf(double lambda_nm, double xyz[3])
{
    int i;
    double t;
    if (!table_cell(lambda_nm, &i, &t)) {
        xyz[0] = xyz[1] = xyz[2] = 0.0;
        return;
    }
    for (int c = 0; c < 3; c++)
        xyz[c] = (1.0 - t) * optics_cie1931_5nm[i][c] + t * optics_cie1931_5nm[i + 1][c];
}

double optics_spectrum_power(optics_spectrum s, double lambda_nm)
{
    int i;
    double t;
    if (!table_cell(lambda_nm, &i, &t))
        return 0.0;
    if (s == OPTICS_SPECTRUM_EQUAL)
        return 1.0;
    return (1.0 - t) * optics_d65_5nm[i] + t * optics_d65_5nm[i + 1];
}

/* Linear sRGB: the primaries of IEC 61966-2-1 (x, y = 0.64, 0.33 / 0.30, 0.60 / 0.15, 0.06)
 * with the white scaled to CIE D65, XYZ = (0.95047, 1, 1.08883), inverted in exact arithmetic
 * and rounded to double. The standard's printed 4-decimal matrix agrees to 4e-4 but leaves a
 * D65 white unequal by 2e-4; this one maps the 5 nm D65 table to R = G = B within 1.2e-4. */
void optics_xyz_to_linear_srgb(const double xyz[3], double rgb[3])
{
    static const double m[3][3] = {
        {3.2404541621141054, -1.5371385127977166, -0.49853140955601621},
        {-0.96926603050518678, 1.8760108454466942, 0.041556017530349841},
        {0.055643430959114691, -0.20402591351675387, 1.0572251882231791},
    };
    for (int r = 0; r < 3; r++)
        rgb[r] = m[r][0] * xyz[0] + m[r][1] * xyz[1] + m[r][2] * xyz[2];
}

/* ---- wavelength samples ---------------------------------------------------------------- */

double optics_samples_hat(const optics_samples *s, int k, double lambda_nm)
{
    if (k < 0 || k >= s->count || !(lambda_nm >= OPTICS_LAMBDA_MIN_NM) ||
        !(lambda_nm <= OPTICS_LAMBDA_MAX_NM))
        return 0.0;
    const double *l = s->lambda_nm;
    if (lambda_nm <= l[k]) {
        if (k == 0)
            return 1.0;
        return lambda_nm <= l[k - 1] ? 0.0 : (lambda_nm - l[k - 1]) / (l[k] - l[k - 1]);
    }
    if (k == s->count - 1)
        return 1.0;
    return lambda_nm >= l[k + 1] ? 0.0 : (l[k + 1] - lambda_nm) / (l[k + 1] - l[k]);
}

/* weight(λ) · S(λ) · (x̄, ȳ, z̄)(λ) added into acc with the factor w. */
static void add_integrand(const optics_samples *s, int k, double lambda_nm, double w,
                          double acc[3])
{
    double xyz[3];
    optics_cmf(lambda_nm, xyz);
    double f = w * optics_spectrum_power(s->spectrum, lambda_nm);
    if (k >= 0)
        f *= optics_samples_hat(s, k, lambda_nm);
    for (int c = 0; c < 3; c++)
        acc[c] += f * xyz[c];
}

/* ∫ h_k S cmf dλ over [lo, hi] (k < 0: without the hat). Between the breakpoints (the 5 nm
 * grid and the hat's corner λ_k) each factor is linear, so the integrand is a cubic and
 * Simpson's rule on each piece is exact: the result carries only rounding error (it matches
 * a 0.0005 nm midpoint sum to 2e-11). Exact integrals, unlike the plain 5 nm sums, put the
 * colour of D65 at linear sRGB (1.000036, 1.000032, 0.999571). */
static void integrate(const optics_samples *s, int k, double lo, double hi, double out[3])
{
    out[0] = out[1] = out[2] = 0.0;
    double corner = k >= 0 ? s->lambda_nm[k] : hi;
    for (double a = lo; a < hi;) {
        double cell = floor((a - OPTICS_TABLE_FIRST_NM) / OPTICS_TABLE_STEP_NM) + 1.0;
        double b = fmin(OPTICS_TABLE_FIRST_NM + cell * OPTICS_TABLE_STEP_NM, hi);
        if (corner > a && corner < b)
            b = corner;
        if (!(b > a)) /* cannot happen on this grid; guards the loop against rounding */
            b = hi;
        double w = (b - a) / 6.0;
        add_integrand(s, k, a, w, out);
        add_integrand(s, k, 0.5 * (a + b), 4.0 * w, out);
        add_integrand(s, k, b, w, out);
        a = b;
    }
}

static cx_status check_lambdas(const double *l, int count, cx_diag *d)
{
    for (int k = 0; k < count; k++) {
        if (!isfinite(l[k]))
            return diag_fail(d, CX_INPUT, "wavelength %d is not a finite number", k + 1);
        if (l[k] < OPTICS_LAMBDA_MIN_NM || l[k] > OPTICS_LAMBDA_MAX_NM)
            return diag_fail(d, CX_INPUT, "wavelength %g nm is outside %g-%g nm", l[k],
                             OPTICS_LAMBDA_MIN_NM, OPTICS_LAMBDA_MAX_NM);
        if (k > 0 && !(l[k] > l[k - 1]))
            return diag_fail(d, CX_INPUT,
                             "wavelengths must be strictly increasing (%g nm after %g nm)",
                             l[k], l[k - 1]);
    }
    return CX_OK;
}

static cx_status check_desc(const optics_samples_desc *desc, int count, cx_diag *d)
{
    if (count < 1 || count > OPTICS_MAX_SAMPLES)
        return diag_fail(d, CX_INPUT, "wavelength count %d is outside 1-%d", count,
                         OPTICS_MAX_SAMPLES);
    if (desc->spectrum != OPTICS_SPECTRUM_D65 && desc->spectrum != OPTICS_SPECTRUM_EQUAL)
        return diag_fail(d, CX_INPUT, "unknown light spectrum %d", (int)desc->spectrum);
    return desc->lambdas ? check_lambdas(desc->lambdas, count, d) : CX_OK;
}

/* c_k and luminance[k] from the exact integrals, normalised by the light's ∫ S ȳ dλ. */
static void weigh_samples(optics_samples *s)
{
    double total[3], part[3];
    integrate(s, -1, OPTICS_LAMBDA_MIN_NM, OPTICS_LAMBDA_MAX_NM, total);
    for (int k = 0; k < s->count; k++) {
        double lo = k > 0 ? s->lambda_nm[k - 1] : OPTICS_LAMBDA_MIN_NM;
        double hi = k < s->count - 1 ? s->lambda_nm[k + 1] : OPTICS_LAMBDA_MAX_NM;
        integrate(s, k, lo, hi, part);
        for (int c = 0; c < 3; c++)
            part[c] /= total[1];
        optics_xyz_to_linear_srgb(part, s->rgb[k]);
        s->luminance[k] = part[1];
    }
}

cx_status optics_samples_init(optics_samples *s, const optics_samples_desc *desc, cx_diag *d)
{
    assert(s);
    static const optics_samples_desc defaults = {0};
    if (!desc)
        desc = &defaults;
    memset(s, 0, sizeof *s);
    int count = desc->count == 0 ? 3 : desc->count;
    cx_status st = check_desc(desc, count, d);
    if (st != CX_OK)
        return st;
    s->lambda_nm = malloc(sizeof *s->lambda_nm * (size_t)count);
    s->rgb = malloc(sizeof *s->rgb * (size_t)count);
    s->luminance = malloc(sizeof *s->luminance * (size_t)count);
    if (!s->lambda_nm || !s->rgb || !s->luminance) {
        optics_samples_deinit(s);
        return diag_fail(d, CX_RUNTIME, "out of memory for %d wavelength samples", count);
    }
    s->count = count;
    s->spectrum = desc->spectrum;
    double span = OPTICS_LAMBDA_MAX_NM - OPTICS_LAMBDA_MIN_NM;
    for (int k = 0; k < count; k++)
        s->lambda_nm[k] = desc->lambdas ? desc->lambdas[k]
                                        : OPTICS_LAMBDA_MIN_NM + (k + 0.5) * span / count;
    weigh_samples(s);
    return CX_OK;
}

void optics_samples_deinit(optics_samples *s)
{
    if (!s)
        return;
    free(s->lambda_nm);
    free(s->rgb);
    free(s->luminance);
    memset(s, 0, sizeof *s);
}
