/* Optics: refractive index models, exact dielectric Fresnel with polarisation, spectra.
 *
 * Pure functions and caller-owned structs; no I/O, no knowledge of scenes or beams.
 *
 *     optics_ior_model m = optics_make_khr_ior(2.42, 0.36);    // glTF ior + dispersion
 *     double n = optics_ior(&m, 550.0);
 *     optics_fresnel f = optics_fresnel_dielectric(cos_i, 1.0, n);
 *     optics_samples s; optics_samples_init(&s, &(optics_samples_desc){.count = 3}, &d);
 *
 * Wavelengths are in nanometres everywhere in the API; the Sellmeier laws take µm inside. */
#ifndef CAUSTICS_OPTICS_H
#define CAUSTICS_OPTICS_H

#include <stdbool.h>

#include "common/diag.h"

#define OPTICS_LAMBDA_MIN_NM 380.0
#define OPTICS_LAMBDA_MAX_NM 780.0
#define OPTICS_LAMBDA_F_NM 486.13
#define OPTICS_LAMBDA_D_NM 587.56
#define OPTICS_LAMBDA_C_NM 656.27
#define OPTICS_MAX_SAMPLES 4096

/* ---- refractive index n(λ) ------------------------------------------------------------- */

typedef enum optics_ior_kind {
    OPTICS_IOR_CONSTANT,   /* n(λ) = n_d */
    OPTICS_IOR_KHR,        /* KHR_materials_dispersion: Cauchy law from ior and 20/V_d */
    OPTICS_IOR_SELLMEIER,  /* n² − 1 = Σ B_i λ² / (λ² − C_i), λ in µm */
    OPTICS_IOR_CAUCHY,     /* n = A + B/λ² + C/λ⁴, λ in µm */
    OPTICS_IOR_RUTILE,     /* n² = 5.913 + 0.2441 / (λ² − 0.0803) */
    OPTICS_IOR_MOISSANITE, /* n² = 6.57232 + 0.1401 / (λ² − 0.03178) − 0.02153 λ² */
} optics_ior_kind;

typedef struct optics_ior_model {
    optics_ior_kind kind;
    double ior;        /* n_d for CONSTANT and KHR */
    double dispersion; /* KHR: 20 / V_d; 0 = none */
    double b[3], c[3]; /* Sellmeier B_i, C_i (µm²); Cauchy A, B, C in b[0..2] */
    char name[32];     /* preset name, or "gltf" */
} optics_ior_model;

optics_ior_model optics_make_khr_ior(double ior, double dispersion);
/* Named literature presets: diamond, n-bk7, fused-silica, sapphire, rutile, moissanite.
 * Returns false for an unknown name. Case-insensitive. */
bool optics_ior_preset(const char *name, optics_ior_model *out);
/* Comma-separated list of the preset names, for --help and error messages. */
const char *optics_ior_preset_names(void);
double optics_ior(const optics_ior_model *m, double lambda_nm);
/* True when n does not depend on λ (a single wavelength then suffices, DESIGN §9). */
bool optics_ior_is_constant(const optics_ior_model *m);
/* Abbe number V_d = (n_d − 1) / (n_F − n_C); +inf without dispersion. */
double optics_abbe_number(const optics_ior_model *m);

/* ---- Fresnel -------------------------------------------------------------------------- */

/* One dielectric interface, light going from index n1 into n2, cos_i = cos θ_i ∈ [0, 1].
 * Power coefficients for the beam's flux (T = 1 − R exactly, the beam's cross-section change
 * is the geometry's business). Under TIR, r_s = r_p = 1 and the reflected s and p waves
 * pick up phases φ_s, φ_p; the retardance is δ = φ_s − φ_p.
 * Convention (fresnel.c): fields exp(i(ωt − k·r)), every beam's frame (s, p = d × s) with s
 * shared by the incident, reflected and refracted beams, so r_p = −r_s at normal incidence.
 * Under TIR tan(φ_s/2) = √(sin²θ − n²)/cos θ, tan(φ_p/2) = √(sin²θ − n²)/(n² cos θ), n = n2/n1,
 * hence retardance ∈ (−π, 0]; outside TIR the amplitudes are real and retardance is 0 (same
 * sign) or π (opposite signs). Exactly at the critical angle the interface counts as TIR. */
typedef struct optics_fresnel {
    double r_s, r_p;   /* reflectance per polarisation */
    double t_s, t_p;   /* transmittance per polarisation, 1 − r */
    double cos_t;      /* cos θ_t, 0 under TIR */
    /* cos δ and sin δ of the retardance δ, the phase of the reflected s wave minus that of
     * the p wave: what the Mueller matrices need, found without trigonometric functions */
    double cos_ret, sin_ret;
    bool tir;
} optics_fresnel;

optics_fresnel optics_fresnel_dielectric(double cos_i, double n1, double n2);
/* Unpolarised reflectance, (r_s + r_p) / 2. */
double optics_fresnel_unpolarized(double cos_i, double n1, double n2);
/* The retardance δ in radians, atan2(sin_ret, cos_ret): in (−π, 0] under TIR, else 0 or π. */
double optics_fresnel_retardance(const optics_fresnel *f);

/* ---- polarisation: Stokes vectors and Mueller matrices -------------------------------- */

/* Stokes vector (S0 = flux, S1, S2, S3) in a frame (s, p) perpendicular to the direction:
 * S1 = |E_s|² − |E_p|² (S1 > 0 = s-polarised), S2 = 2 Re(E_s* E_p), S3 = 2 Im(E_s* E_p). */
typedef struct optics_stokes {
    double s[4];
} optics_stokes;

typedef struct optics_mueller {
    double m[4][4];
} optics_mueller;

/* Mueller matrices in the interface's s/p frame (S1 > 0 = s-polarised). */
optics_mueller optics_mueller_reflect(const optics_fresnel *f);
optics_mueller optics_mueller_transmit(const optics_fresnel *f);
optics_stokes optics_mueller_apply(const optics_mueller *m, optics_stokes s);
/* Both Mueller products at once, reflected and transmitted Stokes vectors of `in`, without
 * building the matrices (the tracer's inner loop): equal to optics_mueller_apply of
 * optics_mueller_reflect and optics_mueller_transmit. */
void optics_fresnel_stokes(const optics_fresnel *f, optics_stokes in, optics_stokes *reflected,
                           optics_stokes *transmitted);
/* Rotates the reference frame by angle phi (radians) about the direction of travel. */
optics_stokes optics_stokes_rotate(optics_stokes s, double phi);
optics_stokes optics_stokes_unpolarized(double flux);

/* ---- absorption (KHR_materials_volume) ------------------------------------------------ */

/* After a path x inside, the transmittance is attenuationColor^(x / distance) per linear RGB
 * channel, so κ_c = −ln(colour_c) / distance. Colours are clamped to [1e-30, 1] (no gain;
 * black stays finite). Returns false when nothing absorbs (distance infinite, colour white). */
bool optics_attenuation_channels(const double color[3], double distance, double kappa[3]);
/* κ(λ) from the channels' κ. An approximation, since RGB does not determine a spectrum: the
 * channels blended with the weights of the linear sRGB coordinates of monochromatic light at
 * λ, negative lobes clamped to 0. A grey attenuation is exact: its common κ at every λ. */
double optics_attenuation_coefficient(const double kappa[3], double lambda_nm);

/* ---- spectra and colour --------------------------------------------------------------- */

typedef enum optics_spectrum {
    OPTICS_SPECTRUM_D65,   /* CIE standard illuminant D65 (default sunlight) */
    OPTICS_SPECTRUM_EQUAL, /* equal-energy illuminant E */
} optics_spectrum;

/* CIE 1931 2° colour matching functions (5 nm tables, linear in between; 0 outside). */
void optics_cmf(double lambda_nm, double xyz[3]);
/* Relative spectral power of the light at λ. */
double optics_spectrum_power(optics_spectrum s, double lambda_nm);
/* XYZ → linear sRGB (D65 white point). */
void optics_xyz_to_linear_srgb(const double xyz[3], double rgb[3]);

/* Wavelength samples with hat functions (DESIGN §3).
 *
 * lambdas == NULL: `count` samples spread evenly, λ_k = 380 + (k + ½)·400/count nm.
 * Otherwise the `count` explicit wavelengths (strictly increasing, within 380–780 nm).
 * Sample k's hat h_k peaks at λ_k and falls to 0 at its neighbours; the first and last hats
 * stay at 1 out to the ends of the range, so Σ h_k = 1 on all of 380–780 nm.
 *
 * rgb[k]: c_k = ∫ h_k S cmf dλ → linear sRGB, normalised so that Σ_k luminance(c_k) = 1,
 *         hence Σ_k c_k = the light's colour at unit luminance (D65 → 1, 1, 1).
 * luminance[k] = ∫ h_k S ȳ / ∫ S ȳ, the share of the light's luminous flux that sample k carries.
 * The integrals are exact over the piecewise-linear tables (D65 then sums to 1 within 5e-4). */
typedef struct optics_samples_desc {
    int count;              /* 0 → 3 */
    const double *lambdas;  /* optional explicit wavelengths, nm */
    optics_spectrum spectrum;
} optics_samples_desc;

typedef struct optics_samples {
    int count;
    double *lambda_nm;      /* [count] */
    double (*rgb)[3];       /* [count] */
    double *luminance;      /* [count] */
    optics_spectrum spectrum;
} optics_samples;

cx_status optics_samples_init(optics_samples *s, const optics_samples_desc *desc, cx_diag *d);
void optics_samples_deinit(optics_samples *s);
/* The hat function h_k(λ) of sample k (for tests and the Monte Carlo reference). */
double optics_samples_hat(const optics_samples *s, int k, double lambda_nm);

#endif
