/* Inside the Monte Carlo module: the random number streams, the prepared scene ("world")
 * and one photon's walk. mc.c runs blocks of photons on threads and reduces them. */
#ifndef CAUSTICS_MC_INTERNAL_H
#define CAUSTICS_MC_INTERNAL_H

#include <stdint.h>

#include "mc/mc.h"

/* xoshiro256** (Blackman & Vigna 2018), seeded through splitmix64. */
typedef struct mc_rng {
    uint64_t s[4];
} mc_rng;

/* Stream `stream` of `seed`: independent, reproducible streams, one per block of photons. */
void mc_rng_seed(mc_rng *r, uint64_t seed, uint64_t stream);
/* Uniform in [0, 1), 53 random bits. */
double mc_rng_uniform(mc_rng *r);

#define MC_LAMBDA_BINS 400 /* 1 nm bins over 380–780 nm */

/* A triangle of a lit face; photons start on it with probability ∝ area · |n·L|. */
typedef struct mc_emitter {
    int caster, face;
    vec3 a, ab, ac; /* a + x ab + y ac */
} mc_emitter;

typedef struct mc_world {
    const scene *scene;
    optics_ior_model *ior;     /* [caster_count] */
    bool *absorbs;             /* [caster_count]: the material has a volume attenuation */
    vec3 light;                /* unit direction of travel */
    double illuminance;        /* lux (light units) on a plane facing the light */
    int emitter_count;
    mc_emitter *emitters;
    double *emitter_cdf;       /* [emitter_count], increasing to 1 */
    double cross_section;      /* Σ area · |n·L| of the lit faces */
    scene_plane plane;
    vec3 axis_u, axis_v;
    int depth;
    bool polarization_off;
    /* Wavelengths: a fixed line, or the 1 nm bins with pdf ∝ ∫ S (x̄ + ȳ + z̄) over each. */
    double lambda_fixed;
    optics_spectrum spectrum;
    double bin_cdf[MC_LAMBDA_BINS + 1];
    double bin_mass[MC_LAMBDA_BINS]; /* probability of each bin */
    double luminous_norm;       /* ∫ S ȳ dλ over 380–780 nm */
    double xyz_bound;           /* ≥ every colour component of a photon's unit weight */
} mc_world;

/* What happened to one photon. `throughput` is what is left of its flux when it leaves
 * (Beer–Lambert losses taken out); the other fluxes are fractions of the photon's own. */
typedef struct mc_outcome {
    bool reached_plane;
    double u, v;           /* plane coordinates of the hit */
    double xyz[3];         /* the photon's colour relative to the mean photon's luminous
                            * flux: E[xyz[1]] = 1 over the wavelengths */
    double throughput;     /* arriving fraction; 0 unless reached_plane */
    double absorbed, cutoff, missed;
} mc_outcome;

cx_status mc_world_init(mc_world *w, const mc_desc *desc, cx_diag *d);
void mc_world_deinit(mc_world *w);
void mc_photon_trace(const mc_world *w, mc_rng *rng, mc_outcome *out);

#endif
