/* Stokes vectors and Mueller matrices of an interface: energy, TIR, frame rotation, and the
 * Mueller matrices against Jones calculus on the complex textbook amplitudes. */
#include "optics/optics.h"
#include "tests/check.h"

#include <complex.h>
#include <stdint.h>

static const double pi = 3.14159265358979323846;

static uint64_t rng_state = 0x9e3779b97f4a7c15u;

/* xorshift64*, uniform in [0, 1) */
static double uniform(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717u) >> 11) * 0x1.0p-53;
}

typedef struct jones {
    double complex s, p;
} jones;

static jones random_jones(void)
{
    double a = uniform() - 0.5, b = uniform() - 0.5, c = uniform() - 0.5, d = uniform() - 0.5;
    return (jones){a + I * b, c + I * d};
}

/* S0 = |Es|² + |Ep|², S1 = |Es|² − |Ep|², S2 = 2 Re(Es* Ep), S3 = 2 Im(Es* Ep) */
static optics_stokes stokes_of(jones e)
{
    double complex x = conj(e.s) * e.p;
    double as = creal(e.s * conj(e.s)), ap = creal(e.p * conj(e.p));
    return (optics_stokes){{as + ap, as - ap, 2.0 * creal(x), 2.0 * cimag(x)}};
}

static double dop(optics_stokes s)
{
    return sqrt(s.s[1] * s.s[1] + s.s[2] * s.s[2] + s.s[3] * s.s[3]) / s.s[0];
}

/* A random Stokes vector of degree of polarisation in [0, 1]. */
static optics_stokes random_stokes(void)
{
    optics_stokes full = stokes_of(random_jones());
    double keep = uniform();
    return (optics_stokes){{full.s[0], keep * full.s[1], keep * full.s[2], keep * full.s[3]}};
}

static void check_stokes_near(optics_stokes a, optics_stokes b, double tol)
{
    for (int i = 0; i < 4; i++)
        CHECK_NEAR(a.s[i], b.s[i], tol);
}

static void test_unpolarized(void)
{
    for (int k = 0; k <= 100; k++) {
        optics_fresnel f = optics_fresnel_dielectric(k / 100.0, 1.0, 2.41749);
        optics_mueller mr = optics_mueller_reflect(&f), mt = optics_mueller_transmit(&f);
        optics_stokes r = optics_mueller_apply(&mr, optics_stokes_unpolarized(2.0));
        optics_stokes t = optics_mueller_apply(&mt, optics_stokes_unpolarized(2.0));
        CHECK_NEAR(r.s[0], f.r_s + f.r_p, 1e-15);
        CHECK_NEAR(r.s[0], 2.0 * optics_fresnel_unpolarized(k / 100.0, 1.0, 2.41749), 1e-15);
        CHECK_NEAR(r.s[1], f.r_s - f.r_p, 1e-15); /* reflection favours s: S1 > 0 */
        CHECK(r.s[1] >= 0.0);
        CHECK_NEAR(r.s[0] + t.s[0], 2.0, 1e-15);
        CHECK_NEAR(r.s[2], 0.0, 0.0);
        CHECK_NEAR(r.s[3], 0.0, 0.0);
    }
}

static void test_energy_random(void)
{
    const double ns[3] = {1.33, 1.5168, 2.41749};
    for (int trial = 0; trial < 3000; trial++) {
        double n = ns[trial % 3], c = uniform();
        bool inside = trial % 2;
        optics_fresnel f = inside ? optics_fresnel_dielectric(c, n, 1.0)
                                  : optics_fresnel_dielectric(c, 1.0, n);
        optics_mueller mr = optics_mueller_reflect(&f), mt = optics_mueller_transmit(&f);
        optics_stokes in = random_stokes();
        optics_stokes r = optics_mueller_apply(&mr, in), t = optics_mueller_apply(&mt, in);
        CHECK_NEAR(r.s[0] + t.s[0], in.s[0], 1e-15);
        /* a physical Mueller matrix keeps the degree of polarisation ≤ 1 */
        CHECK(r.s[0] <= 1e-300 || dop(r) <= 1.0 + 1e-12);
        CHECK(t.s[0] <= 1e-300 || dop(t) <= 1.0 + 1e-12);
        if (f.tir) {
            CHECK_NEAR(r.s[0], in.s[0], 1e-15);
            CHECK_NEAR(dop(r), dop(in), 1e-12);
            CHECK_NEAR(t.s[0], 0.0, 0.0);
        }
    }
}

static void test_tir_retardance(void)
{
    /* glass → air beyond the critical angle: 45° linear light (S2 = 1) comes back elliptical,
     * S2 = cos δ, S3 = −sin δ with Born & Wolf's tan(δ'/2) = cos θ √(sin²θ − n²)/sin²θ,
     * δ' = φ_p − φ_s = −δ, n = 1/1.5168 */
    double n = 1.0 / 1.5168, theta_c = asin(n);
    for (int k = 1; k < 200; k++) {
        double theta = theta_c + (0.5 * pi - theta_c) * k / 200.0;
        double c = cos(theta), s2 = sin(theta) * sin(theta);
        double delta = -2.0 * atan(c * sqrt(s2 - n * n) / s2);
        optics_fresnel f = optics_fresnel_dielectric(c, 1.5168, 1.0);
        CHECK(f.tir);
        optics_mueller m = optics_mueller_reflect(&f);
        optics_stokes out = optics_mueller_apply(&m, (optics_stokes){{1.0, 0.0, 1.0, 0.0}});
        CHECK_NEAR(out.s[0], 1.0, 1e-15);
        CHECK_NEAR(out.s[1], 0.0, 1e-15);
        CHECK_NEAR(out.s[2], cos(delta), 1e-12);
        CHECK_NEAR(out.s[3], -sin(delta), 1e-12);
    }
}

/* Complex textbook amplitudes in the frame convention of the module (see fresnel.c). */
static void amplitudes(double c, double n1, double n2, double complex *rs, double complex *rp,
                       double complex *ts, double complex *tp)
{
    double complex ct = csqrt(1.0 - (n1 / n2) * (n1 / n2) * (1.0 - c * c));
    if (cimag(ct) > 0.0)
        ct = conj(ct);
    *rs = (n1 * c - n2 * ct) / (n1 * c + n2 * ct);
    *rp = (n2 * c - n1 * ct) / (n2 * c + n1 * ct);
    *ts = 2.0 * n1 * c / (n1 * c + n2 * ct);
    *tp = 2.0 * n1 * c / (n2 * c + n1 * ct);
    /* power transmittance: amplitude² × (n2 Re cos θt)/(n1 cos θi) */
    double k = creal(n2 * ct) / (n1 * c);
    *ts *= csqrt(k);
    *tp *= csqrt(k);
}

static void test_against_jones(void)
{
    const double ns[2] = {1.5168, 2.41749};
    for (int trial = 0; trial < 2000; trial++) {
        double n = ns[trial % 2], c = 0.001 + 0.998 * uniform();
        double n1 = trial % 4 < 2 ? 1.0 : n, n2 = trial % 4 < 2 ? n : 1.0;
        double complex rs, rp, ts, tp;
        amplitudes(c, n1, n2, &rs, &rp, &ts, &tp);
        optics_fresnel f = optics_fresnel_dielectric(c, n1, n2);
        optics_mueller mr = optics_mueller_reflect(&f), mt = optics_mueller_transmit(&f);
        jones e = random_jones();
        optics_stokes in = stokes_of(e);
        check_stokes_near(optics_mueller_apply(&mr, in),
                          stokes_of((jones){rs * e.s, rp * e.p}), 1e-12);
        check_stokes_near(optics_mueller_apply(&mt, in),
                          stokes_of((jones){ts * e.s, tp * e.p}), 1e-12);
        /* the tracer's matrix-free form, against the same fields */
        optics_stokes r, t;
        optics_fresnel_stokes(&f, in, &r, &t);
        check_stokes_near(r, stokes_of((jones){rs * e.s, rp * e.p}), 1e-12);
        check_stokes_near(t, stokes_of((jones){ts * e.s, tp * e.p}), 1e-12);
    }
}

static void test_rotation(void)
{
    for (int trial = 0; trial < 1000; trial++) {
        jones e = random_jones();
        optics_stokes s = stokes_of(e);
        check_stokes_near(optics_stokes_rotate(s, pi), s, 1e-15);
        optics_stokes half = optics_stokes_rotate(s, 0.5 * pi); /* s ↔ p */
        check_stokes_near(half, (optics_stokes){{s.s[0], -s.s[1], -s.s[2], s.s[3]}}, 1e-15);
        double a = 2.0 * pi * uniform(), b = 2.0 * pi * uniform();
        check_stokes_near(optics_stokes_rotate(optics_stokes_rotate(s, a), b),
                          optics_stokes_rotate(s, a + b), 1e-14);
        /* against the fields: new axes s' = cos φ s + sin φ p, p' = −sin φ s + cos φ p */
        jones turned = {cos(a) * e.s + sin(a) * e.p, -sin(a) * e.s + cos(a) * e.p};
        check_stokes_near(optics_stokes_rotate(s, a), stokes_of(turned), 1e-14);
        CHECK_NEAR(dop(optics_stokes_rotate(s, a)), dop(s), 1e-12);
    }
    optics_stokes u = optics_stokes_unpolarized(3.0);
    check_stokes_near(optics_stokes_rotate(u, 0.7), u, 0.0);
}

int main(void)
{
    test_unpolarized();
    test_energy_random();
    test_tir_retardance();
    test_against_jones();
    test_rotation();
    return check_finish();
}
