/* The spectral Monte Carlo reference (DESIGN §8): an independent check of the beam tracer
 * and the analytic spectral integral. It shares only the scene and optics modules.
 *
 * Photons start uniformly on the lit cross-section of the casters with a random wavelength,
 * then follow exact refraction and reflection, choosing one of the two at random with the
 * (polarised) Fresnel probabilities, until they leave the caster; those that reach the plane
 * are splatted into an image of the plane. The image is linear sRGB whose luminance is the
 * plane's irradiance in the light's units (lux for the sun), like the renderer's with the
 * direct light off. The noise is estimated from independent batches of photons.
 *
 *     mc_desc desc = { .scene = &s, .photons = 1000000, .width = 256, .height = 256,
 *                      .extent = {-0.01, -0.01, 0.01, 0.01} };     // zero = defaults
 *     mc_image img = {0};
 *     if (mc_run(&desc, &img, &d) != CX_OK) ...
 *     ... img.rgb[3 * (row * img.width + col) + channel], img.plane_flux ...
 *     mc_image_free(&img);
 *
 * The result depends only on the desc: the same seed gives bit-identical images whatever the
 * thread count. Casters are traced independently of each other: a photon leaving one caster
 * passes through the others (the beam tracer makes the same simplification). Only the
 * directional light is supported. */
#ifndef CAUSTICS_MC_H
#define CAUSTICS_MC_H

#include <stdbool.h>

#include "common/diag.h"
#include "optics/optics.h"
#include "scene/scene.h"

#define MC_DEFAULT_PHOTONS 1000000LL
#define MC_DEFAULT_THREADS 2
#define MC_DEFAULT_DEPTH 64
#define MC_DEFAULT_BATCHES 16
#define MC_DEFAULT_SIZE 256
#define MC_MAX_DEPTH 4096
#define MC_MAX_THREADS 256
#define MC_MAX_BATCHES 4096
#define MC_MAX_PIXELS (16384LL * 16384LL)
#define MC_MAX_PHOTONS 1000000000000LL

typedef struct mc_desc {
    const scene *scene;
    const optics_ior_model *ior; /* [caster_count]; NULL → KHR law from each material */
    optics_spectrum spectrum;    /* the light's spectrum, default D65 */
    double lambda_nm;            /* > 0: every photon at this one wavelength (a laser line) */
    long long photons;           /* 0 → MC_DEFAULT_PHOTONS */
    unsigned long long seed;
    int threads;                 /* 0 → MC_DEFAULT_THREADS */
    int depth;                   /* interactions inside per path, 0 → MC_DEFAULT_DEPTH */
    bool polarization_off;       /* true: unpolarised Fresnel averages at every interface */
    int width, height;           /* image size in pixels, 0 → MC_DEFAULT_SIZE */
    /* {u0, v0, u1, v1} in plane coordinates (scene_plane_basis). Column i covers
     * u0 + (i + ½)(u1 − u0)/W, row j (row 0 first in memory, "top") v0 + (j + ½)(v1 − v0)/H.
     * All zero → from a quick pilot run (16384 photons): the 1 % to 99 % quantiles of its
     * plane hits within 50 caster sizes of the shadow, widened by 10 %. */
    double extent[4];
    int batches;                 /* independent batches for the noise estimate, 0 → 16 */
    /* Called now and then on the calling thread, as blocks of photons start, with the photons
     * started so far and the total; NULL → not called. */
    void (*progress)(void *user, long long started, long long total);
    void *progress_user;
} mc_desc;

typedef struct mc_image {
    int width, height;
    float *rgb;           /* 3·W·H, linear sRGB, luminance = irradiance (lux) */
    float *rgb_stderr;    /* 3·W·H, standard error of each value, from the batch means */
    double extent[4];     /* the extent used (the pilot's when the desc gave none) */
    double hit_bounds[4]; /* {u0, v0, u1, v1} of every plane hit; all 0 when none */
    double incident_flux; /* luminous flux on the casters' lit cross-section, lm */
    double plane_flux;    /* luminous flux reaching the plane (inside the image or not) */
    double plane_flux_stderr;
    double image_flux;    /* the part of plane_flux that falls inside the extent */
    double absorbed_flux; /* Beer–Lambert inside */
    double cutoff_flux;   /* photons still inside after `depth` interactions */
    double missed_flux;   /* left a caster heading away from (or parallel to) the plane */
    long long photons;
    long long plane_photons;
    int batches;
    double ms;            /* wall time of mc_run */
} mc_image;

/* Fills *out (overwritten: free an earlier result first); on failure *out is empty. */
cx_status mc_run(const mc_desc *desc, mc_image *out, cx_diag *d);
void mc_image_free(mc_image *img);

/* Volume absorption of a material at one wavelength, per world unit (0 = none): the
 * KHR_materials_volume law κ_c = −ln(attenuationColor_c) / attenuationDistance turned into a
 * spectrum by optics_attenuation_coefficient — the same mapping the beam tracer uses, so the
 * two references absorb alike. */
double mc_attenuation_coefficient(const scene_material *m, double lambda_nm);

#endif
