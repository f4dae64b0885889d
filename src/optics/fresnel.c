/* Exact dielectric Fresnel coefficients and the Mueller calculus of one interface.
 *
 * Conventions (stated once, used by every function here):
 * - Fields are written exp(i(ωt − k·r)); a phase φ means the reflected amplitude is |r|·e^{iφ}.
 * - Each beam has the frame (s, p, d) with s = the interface normal × d normalised (shared by
 *   the incident, reflected and refracted beams) and p = d × s. In that frame the amplitude
 *   coefficients are r_s = (n1 cos θi − n2 cos θt)/(n1 cos θi + n2 cos θt) and
 *   r_p = (n2 cos θi − n1 cos θt)/(n2 cos θi + n1 cos θt), so at normal incidence r_p = −r_s
 *   (a mirror flips the handedness of the frame).
 * - Stokes: S0 = |E_s|² + |E_p|², S1 = |E_s|² − |E_p|² (S1 > 0 = s-polarised),
 *   S2 = 2 Re(E_s* E_p), S3 = 2 Im(E_s* E_p).
 * Born & Wolf §1.5 and Azzam & Bashara §4 give the same laws with other sign choices. */
#include "optics/optics.h"

#include <assert.h>
#include <math.h>


/* Identical media: no interface at all. */
static optics_fresnel fresnel_none(double cos_i)
{
    return (optics_fresnel){.t_s = 1.0, .t_p = 1.0, .cos_t = cos_i};
}

/* Total internal reflection, n = n2/n1 < 1, sin θ ≥ n: |r_s| = |r_p| = 1 with
 *     tan(φ_s/2) = q/cos θ,   tan(φ_p/2) = q/(n² cos θ),   q = √(sin²θ − n²).
 * So φ_s/2 = arg(cos θ + i q) and φ_p/2 = arg(n² cos θ + i q), and e^{iδ} = z² / |z|² for
 * z = (cos θ + i q)(n² cos θ − i q): no atan2, cos or sin needed. excess is sin²θ − n² ≥ 0. */
static optics_fresnel fresnel_tir(double cos_i, double n, double excess)
{
    double q = sqrt(excess), cp = n * n * cos_i;
    double re = cos_i * cp + q * q, im = q * (cp - cos_i), norm = re * re + im * im;
    optics_fresnel f = {.r_s = 1.0, .r_p = 1.0, .cos_ret = 1.0, .tir = true};
    if (norm > 0.0) {
        double inv = 1.0 / norm;
        f.cos_ret = (re - im) * (re + im) * inv;
        f.sin_ret = 2.0 * re * im * inv;
    }
    return f;
}

/* Makes r + t = 1 to rounding while keeping the smaller of the two (the one that 1 − x would
 * ruin by cancellation) at full relative accuracy: both r and t come from closed forms. */
static void split_power(double r, double t, double *r_out, double *t_out)
{
    if (r <= t) {
        *r_out = r;
        *t_out = 1.0 - r;
    } else {
        *r_out = 1.0 - t;
        *t_out = t;
    }
}

optics_fresnel optics_fresnel_dielectric(double cos_i, double n1, double n2)
{
    assert(n1 > 0.0 && n2 > 0.0);
    cos_i = cos_i > 0.0 ? (cos_i < 1.0 ? cos_i : 1.0) : 0.0; /* also maps NaN to grazing */
    if (n1 == n2)
        return fresnel_none(cos_i);
    /* sin²θi = (1 − cos)(1 + cos): no cancellation at grazing incidence. Total internal
     * reflection is sin θi ≥ n2/n1, tested on the squares: inside a gem most hits are TIR,
     * and this way they take one square root and two divisions (n2/n1 and fresnel_tir's
     * norm). Near the critical angle the difference is as good as sin²θi and n² are, to an
     * ulp of each. */
    double n = n2 / n1;
    double sin2 = (1.0 - cos_i) * (1.0 + cos_i), excess = sin2 - n * n;
    if (excess >= 0.0)
        return fresnel_tir(cos_i, n, excess);
    double eta = n1 / n2;
    /* cos²θt = 1 − η² sin²θi = (1 − η sin θi)(1 + η sin θi): no cancellation near the critical
     * angle beyond the rounding of η sin θi itself. Within rounding of that angle the product
     * may still come out ≤ 0: cos θt is then 0, the limit both sides share (R = 1). */
    double eta_sin = eta * sqrt(sin2);
    double cos2_t = (1.0 - eta_sin) * (1.0 + eta_sin);
    double cos_t = cos2_t > 0.0 ? sqrt(cos2_t) : 0.0;
    /* Amplitudes with the cancelling numerators rewritten exactly:
     *   n1 cos θi − n2 cos θt = (n1² − n2²) / (n1 cos θi + n2 cos θt)
     *   n2 cos θi − n1 cos θt = (n1² − n2²)(n1² − cos²θi (n1² + n2²))
     *                            / (n2² (n2 cos θi + n1 cos θt))
     * The second vanishes at Brewster's angle, tan θB = n2/n1. Denominators are > 0 here. */
    double ds = n1 * cos_i + n2 * cos_t, dp = n2 * cos_i + n1 * cos_t;
    double inv_s = 1.0 / (ds * ds), inv_p = 1.0 / (dp * dp);
    double dn2 = (n1 - n2) * (n1 + n2);
    double amp_s = dn2 * inv_s;
    double amp_p = dn2 * (n1 * n1 - cos_i * cos_i * (n1 * n1 + n2 * n2)) * inv_p / (n2 * n2);
    double four = 4.0 * n1 * n2 * cos_i * cos_t;
    optics_fresnel f = {.cos_t = cos_t, .cos_ret = 1.0};
    split_power(amp_s * amp_s, four * inv_s, &f.r_s, &f.t_s);
    split_power(amp_p * amp_p, four * inv_p, &f.r_p, &f.t_p);
    /* Real amplitudes: the s and p waves are in phase or in antiphase. */
    if ((amp_s < 0.0) != (amp_p < 0.0) && amp_p != 0.0)
        f.cos_ret = -1.0;
    return f;
}

double optics_fresnel_retardance(const optics_fresnel *f)
{
    return atan2(f->sin_ret, f->cos_ret);
}

double optics_fresnel_unpolarized(double cos_i, double n1, double n2)
{
    optics_fresnel f = optics_fresnel_dielectric(cos_i, n1, n2);
    return 0.5 * (f.r_s + f.r_p);
}

/* The four distinct entries of the Mueller matrix of the Jones matrix diag(a, b) with
 * |a|² = ps, |b|² = pp and arg a − arg b = δ (given as cos δ, sin δ), in the Stokes convention
 * above: (S0, S1) mix by the sum and difference, (S2, S3) turn by δ scaled by |a||b|. */
typedef struct diagonal_terms {
    double sum, diff, c, s;
} diagonal_terms;

static diagonal_terms diagonal(double ps, double pp, double cos_d, double sin_d)
{
    double g = sqrt(ps * pp);
    return (diagonal_terms){0.5 * (ps + pp), 0.5 * (ps - pp), g * cos_d, g * sin_d};
}

static optics_mueller mueller_diagonal(diagonal_terms t)
{
    return (optics_mueller){{
        {t.sum, t.diff, 0.0, 0.0},
        {t.diff, t.sum, 0.0, 0.0},
        {0.0, 0.0, t.c, t.s},
        {0.0, 0.0, -t.s, t.c},
    }};
}

optics_mueller optics_mueller_reflect(const optics_fresnel *f)
{
    return mueller_diagonal(diagonal(f->r_s, f->r_p, f->cos_ret, f->sin_ret));
}

/* Transmitted amplitudes t_s, t_p are real and positive: no retardance. The power factors
 * are T = 1 − R, the flux the beam carries (its cross-section change is geometric). */
optics_mueller optics_mueller_transmit(const optics_fresnel *f)
{
    return mueller_diagonal(diagonal(f->t_s, f->t_p, 1.0, 0.0));
}

/* The product with mueller_diagonal(t), written out. */
static optics_stokes diagonal_apply(diagonal_terms t, optics_stokes in)
{
    const double *v = in.s;
    return (optics_stokes){{t.sum * v[0] + t.diff * v[1], t.diff * v[0] + t.sum * v[1],
                            t.c * v[2] + t.s * v[3], -t.s * v[2] + t.c * v[3]}};
}

void optics_fresnel_stokes(const optics_fresnel *f, optics_stokes in, optics_stokes *reflected,
                           optics_stokes *transmitted)
{
    if (f->tir) { /* |r_s| = |r_p| = 1: diagonal's terms without its square root; no T */
        *reflected = diagonal_apply((diagonal_terms){1.0, 0.0, f->cos_ret, f->sin_ret}, in);
        *transmitted = (optics_stokes){{0.0, 0.0, 0.0, 0.0}};
        return;
    }
    *reflected = diagonal_apply(diagonal(f->r_s, f->r_p, f->cos_ret, f->sin_ret), in);
    *transmitted = diagonal_apply(diagonal(f->t_s, f->t_p, 1.0, 0.0), in);
}

optics_stokes optics_mueller_apply(const optics_mueller *m, optics_stokes s)
{
    optics_stokes out = {{0.0, 0.0, 0.0, 0.0}};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            out.s[i] += m->m[i][j] * s.s[j];
    return out;
}

/* Turning the frame's s axis by phi about d: linear polarisation at angle α in the old frame
 * lies at α − phi in the new one; (S1, S2) turns by −2 phi, S0 and S3 stay. */
optics_stokes optics_stokes_rotate(optics_stokes s, double phi)
{
    double c = cos(2.0 * phi), sn = sin(2.0 * phi);
    return (optics_stokes){{s.s[0], c * s.s[1] + sn * s.s[2], -sn * s.s[1] + c * s.s[2], s.s[3]}};
}

optics_stokes optics_stokes_unpolarized(double flux)
{
    return (optics_stokes){{flux, 0.0, 0.0, 0.0}};
}
