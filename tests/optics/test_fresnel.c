/* Dielectric Fresnel: normal incidence, Brewster, total internal reflection, energy, continuity
 * at the critical angle, reciprocity, grazing limits, and the complex textbook amplitudes. */
#include "optics/optics.h"
#include "tests/check.h"

#include <complex.h>

static const double pi = 3.14159265358979323846;

static bool finite_fresnel(const optics_fresnel *f)
{
    return isfinite(f->r_s) && isfinite(f->r_p) && isfinite(f->t_s) && isfinite(f->t_p) &&
           isfinite(f->cos_t) && isfinite(optics_fresnel_retardance(f));
}

static void test_normal_incidence(void)
{
    const char *names[2] = {"diamond", "n-bk7"};
    for (int i = 0; i < 2; i++) {
        optics_ior_model m;
        CHECK(optics_ior_preset(names[i], &m));
        double n = optics_ior(&m, OPTICS_LAMBDA_D_NM);
        double r0 = ((n - 1.0) / (n + 1.0)) * ((n - 1.0) / (n + 1.0));
        optics_fresnel in = optics_fresnel_dielectric(1.0, 1.0, n);
        optics_fresnel out = optics_fresnel_dielectric(1.0, n, 1.0);
        CHECK_REL(in.r_s, r0, 1e-14);
        CHECK_REL(in.r_p, r0, 1e-14);
        CHECK_REL(out.r_s, r0, 1e-14);
        CHECK_REL(out.r_p, r0, 1e-14);
        CHECK_NEAR(in.cos_t, 1.0, 0.0);
        CHECK_REL(optics_fresnel_unpolarized(1.0, 1.0, n), r0, 1e-14);
    }
    /* nearly index-matched: R0 = ((n − 1)/(n + 1))² keeps its relative accuracy */
    double n = 1.0 + 1e-7, r0 = (1e-7 / (2.0 + 1e-7)) * (1e-7 / (2.0 + 1e-7));
    CHECK_REL(optics_fresnel_dielectric(1.0, 1.0, n).r_s, r0, 1e-8);
    optics_fresnel same = optics_fresnel_dielectric(0.3, 1.5, 1.5);
    CHECK(same.r_s == 0.0 && same.r_p == 0.0 && same.t_s == 1.0 && same.cos_t == 0.3);
}

static void test_brewster(void)
{
    const double ns[3] = {1.5168, 2.41749, 4.0};
    for (int i = 0; i < 3; i++) {
        /* air → glass at atan(n), glass → air at atan(1/n) */
        for (int dir = 0; dir < 2; dir++) {
            double n1 = dir ? ns[i] : 1.0, n2 = dir ? 1.0 : ns[i];
            double theta_b = atan(n2 / n1);
            optics_fresnel at = optics_fresnel_dielectric(cos(theta_b), n1, n2);
            CHECK(at.r_p < 1e-20);
            CHECK(at.r_s > 0.01);
            CHECK(optics_fresnel_dielectric(cos(theta_b - 0.01), n1, n2).r_p > 1e-8);
            CHECK(optics_fresnel_dielectric(cos(theta_b + 0.01), n1, n2).r_p > 1e-8);
        }
    }
}

static void test_tir(void)
{
    const double ns[3] = {1.5168, 2.41749, 1.0001};
    for (int i = 0; i < 3; i++) {
        double n = ns[i], theta_c = asin(1.0 / n);
        optics_fresnel beyond = optics_fresnel_dielectric(cos(theta_c + 1e-9), n, 1.0);
        CHECK(beyond.tir && beyond.r_s == 1.0 && beyond.r_p == 1.0);
        CHECK(beyond.t_s == 0.0 && beyond.t_p == 0.0 && beyond.cos_t == 0.0);
        optics_fresnel below = optics_fresnel_dielectric(cos(theta_c - 1e-6), n, 1.0);
        CHECK(!below.tir && below.t_s > 0.0 && below.t_p > 0.0 && below.r_s < 1.0);
        /* from the optically thinner side there is never TIR */
        for (double c = 0.0; c <= 1.0; c += 1.0 / 64.0)
            CHECK(!optics_fresnel_dielectric(c, 1.0, n).tir);
    }
}

static void test_energy_sweep(void)
{
    const double ns[4] = {1.0001, 1.5168, 2.41749, 4.0};
    for (int i = 0; i < 4; i++) {
        for (int dir = 0; dir < 2; dir++) {
            double n1 = dir ? ns[i] : 1.0, n2 = dir ? 1.0 : ns[i];
            for (int k = 0; k <= 20000; k++) {
                double c = k / 20000.0;
                optics_fresnel f = optics_fresnel_dielectric(c, n1, n2);
                CHECK(finite_fresnel(&f));
                CHECK_NEAR(f.r_s + f.t_s, 1.0, 2.3e-16);
                CHECK_NEAR(f.r_p + f.t_p, 1.0, 2.3e-16);
                CHECK(f.r_s >= 0.0 && f.r_s <= 1.0 && f.r_p >= 0.0 && f.r_p <= 1.0);
                CHECK(f.r_s >= f.r_p - 1e-15); /* s never reflects less than p */
            }
        }
    }
}

static void test_critical_continuity(void)
{
    const double ns[3] = {1.5168, 2.41749, 4.0};
    for (int i = 0; i < 3; i++) {
        double n = ns[i], theta_c = asin(1.0 / n);
        /* 1 − r ~ √(θc − θ) from below: it shrinks monotonically to 0 */
        double prev_s = 1.0, prev_p = 1.0;
        for (double d = 1e-2; d >= 1e-12; d *= 0.1) {
            optics_fresnel f = optics_fresnel_dielectric(cos(theta_c - d), n, 1.0);
            CHECK(!f.tir);
            CHECK(1.0 - f.r_s < prev_s && 1.0 - f.r_p < prev_p);
            CHECK(1.0 - f.r_s <= 20.0 * sqrt(d) && 1.0 - f.r_p <= 20.0 * n * n * sqrt(d));
            prev_s = 1.0 - f.r_s;
            prev_p = 1.0 - f.r_p;
        }
        optics_fresnel lo = optics_fresnel_dielectric(cos(theta_c - 1e-12), n, 1.0);
        optics_fresnel hi = optics_fresnel_dielectric(cos(theta_c + 1e-12), n, 1.0);
        CHECK(finite_fresnel(&lo) && finite_fresnel(&hi));
        CHECK_NEAR(lo.r_s, hi.r_s, 1e-4);
        CHECK_NEAR(lo.r_p, hi.r_p, 1e-4);
        CHECK(fabs(optics_fresnel_retardance(&hi)) < 1e-4); /* the TIR phases start from 0 */
        /* exactly at the critical angle and its floating-point neighbours */
        double c = sqrt(1.0 - 1.0 / (n * n));
        double cs[3] = {nextafter(c, 0.0), c, nextafter(c, 1.0)};
        for (int k = 0; k < 3; k++) {
            optics_fresnel f = optics_fresnel_dielectric(cs[k], n, 1.0);
            CHECK(finite_fresnel(&f));
            CHECK(f.r_s > 0.999 && f.r_p > 0.999);
        }
    }
}

static void test_extremes(void)
{
    const double ns[3] = {1.5168, 2.41749, 4.0};
    for (int i = 0; i < 3; i++) {
        double n = ns[i];
        for (int dir = 0; dir < 2; dir++) {
            double n1 = dir ? n : 1.0, n2 = dir ? 1.0 : n;
            const double cs[4] = {0.0, 1.0, -0.0, 1e-300};
            for (int k = 0; k < 4; k++) {
                optics_fresnel f = optics_fresnel_dielectric(cs[k], n1, n2);
                CHECK(finite_fresnel(&f));
            }
            optics_fresnel graze = optics_fresnel_dielectric(0.0, n1, n2);
            CHECK(graze.r_s == 1.0 && graze.r_p == 1.0);
            CHECK(graze.t_s == 0.0 && graze.t_p == 0.0);
        }
        /* near-grazing from air, t_s → 4 n1 cos θi / (n2 cos θt0) and t_p → 4 n2 cos θi /
         * (n1 cos θt0) with cos θt0 = √(1 − 1/n²): the small transmittances keep their digits */
        double ct0 = sqrt(1.0 - 1.0 / (n * n));
        for (double c = 1e-10; c >= 1e-16; c *= 1e-2) {
            optics_fresnel f = optics_fresnel_dielectric(c, 1.0, n);
            CHECK_REL(f.t_s, 4.0 * c / (n * ct0), 1e-6);
            CHECK_REL(f.t_p, 4.0 * n * c / ct0, 1e-6);
        }
    }
}

static void test_reciprocity(void)
{
    const double ns[3] = {1.33, 1.5168, 2.41749};
    for (int i = 0; i < 3; i++) {
        for (int k = 1; k <= 1000; k++) {
            double c = k / 1000.0;
            optics_fresnel in = optics_fresnel_dielectric(c, 1.0, ns[i]);
            optics_fresnel back = optics_fresnel_dielectric(in.cos_t, ns[i], 1.0);
            CHECK(!back.tir);
            /* near grazing the way back starts close to the critical angle, where r(cos θ)
             * is steep (dr/dcos θt ~ 1/cos θi): the rounding of cos θt is amplified by that */
            double tol = 1e-13 / c;
            CHECK_NEAR(back.r_s, in.r_s, tol);
            CHECK_NEAR(back.r_p, in.r_p, tol);
            CHECK_NEAR(back.cos_t, c, 1e-12);
        }
    }
}

/* Phase difference wrapped into (−π, π]. */
static double wrap(double a)
{
    while (a > pi)
        a -= 2.0 * pi;
    while (a <= -pi)
        a += 2.0 * pi;
    return a;
}

/* The textbook complex amplitudes (optics-data.md, with the frame convention of optics.c:
 * r_p = (n2 cos θi − n1 cos θt)/(n2 cos θi + n1 cos θt)). Fields exp(i(ωt − k·r)): the
 * evanescent wave decays when cos θt = −i·|…|. */
static void test_complex_amplitudes(void)
{
    const double ns[3] = {1.5168, 2.41749, 4.0};
    for (int i = 0; i < 3; i++) {
        for (int dir = 0; dir < 2; dir++) {
            double n1 = dir ? ns[i] : 1.0, n2 = dir ? 1.0 : ns[i];
            for (int k = 1; k < 400; k++) {
                double c = k / 400.0, s2 = 1.0 - c * c;
                double complex ct = csqrt(1.0 - (n1 / n2) * (n1 / n2) * s2);
                if (cimag(ct) > 0.0)
                    ct = conj(ct);
                double complex rs = (n1 * c - n2 * ct) / (n1 * c + n2 * ct);
                double complex rp = (n2 * c - n1 * ct) / (n2 * c + n1 * ct);
                optics_fresnel f = optics_fresnel_dielectric(c, n1, n2);
                CHECK_NEAR(f.r_s, cabs(rs) * cabs(rs), 1e-12);
                CHECK_NEAR(f.r_p, cabs(rp) * cabs(rp), 1e-12);
                if (cabs(rp) > 1e-6)
                    CHECK_NEAR(wrap(optics_fresnel_retardance(&f) - (carg(rs) - carg(rp))), 0.0, 1e-9);
            }
        }
    }
}

/* Under TIR, Born & Wolf §1.5.4: tan(δ/2) = cos θ √(sin²θ − n²) / sin²θ with δ = φ_p − φ_s,
 * n = n2/n1; and the half-angle forms for φ_s, φ_p separately. */
static void test_tir_retardance(void)
{
    const double ns[3] = {1.5168, 2.41749, 4.0};
    for (int i = 0; i < 3; i++) {
        double n = 1.0 / ns[i], theta_c = asin(n);
        double best = 0.0, theta_best = 0.0;
        for (int k = 1; k < 1000; k++) {
            double theta = theta_c + (0.5 * pi - theta_c) * k / 1000.0;
            double c = cos(theta), s2 = sin(theta) * sin(theta), q = sqrt(s2 - n * n);
            optics_fresnel f = optics_fresnel_dielectric(c, ns[i], 1.0);
            CHECK(f.tir);
            CHECK_NEAR(-optics_fresnel_retardance(&f), 2.0 * atan(c * q / s2), 1e-12);
            CHECK_NEAR(optics_fresnel_retardance(&f), 2.0 * atan(q / c) - 2.0 * atan(q / (n * n * c)), 1e-12);
            if (-optics_fresnel_retardance(&f) > best) {
                best = -optics_fresnel_retardance(&f);
                theta_best = theta;
            }
        }
        /* the largest retardance: tan(δmax/2) = (1 − n²)/(2n) at sin²θ = 2n²/(1 + n²) */
        CHECK_NEAR(best, 2.0 * atan((1.0 - n * n) / (2.0 * n)), 1e-5);
        CHECK_NEAR(sin(theta_best) * sin(theta_best), 2.0 * n * n / (1.0 + n * n), 2e-3);
    }
}

int main(void)
{
    test_normal_incidence();
    test_brewster();
    test_tir();
    test_energy_sweep();
    test_critical_continuity();
    test_extremes();
    test_reciprocity();
    test_complex_amplitudes();
    test_tir_retardance();
    return check_finish();
}
