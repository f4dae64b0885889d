/* Refractive index models n(λ) and the named literature presets (optics-data.md). */
#include "optics/optics.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* KHR_materials_dispersion: a two-term Cauchy law n = A + B/λ² (λ in nm) through n_d at the
 * d line whose Abbe number is V_d = 20 / dispersion:
 *     B = (n_d − 1) / (V_d (λ_F⁻² − λ_C⁻²)),  A = n_d − B / λ_d²,  n = max(A + B/λ², 1). */
static double khr_ior(double n_d, double dispersion, double lambda_nm)
{
    if (!(dispersion > 0.0))
        return n_d;
    double v_d = 20.0 / dispersion;
    double f = 1.0 / (OPTICS_LAMBDA_F_NM * OPTICS_LAMBDA_F_NM);
    double c = 1.0 / (OPTICS_LAMBDA_C_NM * OPTICS_LAMBDA_C_NM);
    double b = (n_d - 1.0) / (v_d * (f - c));
    double a = n_d - b / (OPTICS_LAMBDA_D_NM * OPTICS_LAMBDA_D_NM);
    return fmax(a + b / (lambda_nm * lambda_nm), 1.0);
}

static double sqrt_at_least_one(double n2) { return isfinite(n2) && n2 > 1.0 ? sqrt(n2) : 1.0; }

/* n² − 1 = Σ B_i λ² / (λ² − C_i), λ in µm. Near a pole (never inside 380–780 nm for the
 * presets) n² may leave [1, ∞); n is then held at 1 so no NaN escapes. */
static double sellmeier_ior(const double b[3], const double c[3], double lambda_um)
{
    double l2 = lambda_um * lambda_um;
    double n2 = 1.0;
    for (int i = 0; i < 3; i++)
        if (b[i] != 0.0)
            n2 += b[i] * l2 / (l2 - c[i]);
    return sqrt_at_least_one(n2);
}

double optics_ior(const optics_ior_model *m, double lambda_nm)
{
    double um = lambda_nm * 1e-3, l2 = um * um;
    switch (m->kind) {
    case OPTICS_IOR_KHR:
        return khr_ior(m->ior, m->dispersion, lambda_nm);
    case OPTICS_IOR_SELLMEIER:
        return sellmeier_ior(m->b, m->c, um);
    case OPTICS_IOR_CAUCHY:
        return fmax(m->b[0] + m->b[1] / l2 + m->b[2] / (l2 * l2), 1.0);
    case OPTICS_IOR_RUTILE: /* ordinary ray; fitted on 0.43–1.53 µm, extrapolated below */
        return sqrt_at_least_one(5.913 + 0.2441 / (l2 - 0.0803));
    case OPTICS_IOR_MOISSANITE: /* 6H-SiC ordinary ray; fitted on 0.436–2.325 µm */
        return sqrt_at_least_one(6.57232 + 0.1401 / (l2 - 0.03178) - 0.02153 * l2);
    case OPTICS_IOR_CONSTANT:
    default:
        return m->ior;
    }
}

bool optics_ior_is_constant(const optics_ior_model *m)
{
    switch (m->kind) {
    case OPTICS_IOR_KHR:
        return !(m->dispersion > 0.0) || m->ior == 1.0;
    case OPTICS_IOR_SELLMEIER:
        return m->b[0] == 0.0 && m->b[1] == 0.0 && m->b[2] == 0.0;
    case OPTICS_IOR_CAUCHY:
        return m->b[1] == 0.0 && m->b[2] == 0.0;
    case OPTICS_IOR_RUTILE:
    case OPTICS_IOR_MOISSANITE:
        return false;
    case OPTICS_IOR_CONSTANT:
    default:
        return true;
    }
}

double optics_abbe_number(const optics_ior_model *m)
{
    if (optics_ior_is_constant(m))
        return INFINITY;
    double n_d = optics_ior(m, OPTICS_LAMBDA_D_NM);
    double spread = optics_ior(m, OPTICS_LAMBDA_F_NM) - optics_ior(m, OPTICS_LAMBDA_C_NM);
    return spread != 0.0 ? (n_d - 1.0) / spread : INFINITY;
}

optics_ior_model optics_make_khr_ior(double ior, double dispersion)
{
    optics_ior_model m = {.kind = OPTICS_IOR_KHR, .ior = ior, .dispersion = dispersion};
    snprintf(m.name, sizeof m.name, "gltf");
    return m;
}

/* Literature data, optics-data.md: Sellmeier B_i and C_i (µm²). */
typedef struct preset {
    const char *name;
    optics_ior_kind kind;
    double b[3], c[3];
} preset;

static const preset presets[] = {
    {"diamond", OPTICS_IOR_SELLMEIER, /* Peter 1923, Handbook of Optics */
     {4.3356, 0.3306, 0.0}, {0.1060 * 0.1060, 0.1750 * 0.1750, 0.0}},
    {"n-bk7", OPTICS_IOR_SELLMEIER, /* Schott */
     {1.03961212, 0.231792344, 1.01046945}, {0.00600069867, 0.0200179144, 103.560653}},
    {"fused-silica", OPTICS_IOR_SELLMEIER, /* Malitson 1965 */
     {0.6961663, 0.4079426, 0.8974794},
     {0.0684043 * 0.0684043, 0.1162414 * 0.1162414, 9.896161 * 9.896161}},
    {"sapphire", OPTICS_IOR_SELLMEIER, /* Malitson & Dodge 1972, ordinary ray */
     {1.4313493, 0.65054713, 5.3414021},
     {0.0726631 * 0.0726631, 0.1193242 * 0.1193242, 18.028251 * 18.028251}},
    {"rutile", OPTICS_IOR_RUTILE, {0}, {0}},
    {"moissanite", OPTICS_IOR_MOISSANITE, {0}, {0}},
};

static bool same_name(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
            return false;
    return *a == *b;
}

bool optics_ior_preset(const char *name, optics_ior_model *out)
{
    for (size_t i = 0; name && i < sizeof presets / sizeof presets[0]; i++) {
        const preset *p = &presets[i];
        if (!same_name(name, p->name))
            continue;
        optics_ior_model m = {.kind = p->kind};
        memcpy(m.b, p->b, sizeof m.b);
        memcpy(m.c, p->c, sizeof m.c);
        snprintf(m.name, sizeof m.name, "%s", p->name);
        /* n_d and 20 / V_d of the law, for code that wants the glTF view of the material */
        m.ior = optics_ior(&m, OPTICS_LAMBDA_D_NM);
        m.dispersion = 20.0 / optics_abbe_number(&m);
        *out = m;
        return true;
    }
    return false;
}

const char *optics_ior_preset_names(void)
{
    return "diamond, n-bk7, fused-silica, sapphire, rutile, moissanite";
}
