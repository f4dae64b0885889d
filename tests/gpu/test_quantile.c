/* The weighted quantile by selection (src/gpu/quantile.c) against its definition: a running
 * sum over the values sorted. Integer weights make every sum exact, so the two must agree to
 * the bit on random sets with many ties, sorted and reversed input, and every q; weights that
 * add up to less than the total give the largest value. */
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "gpu/quantile.h"

static int by_value(const void *a, const void *b)
{
    double x = ((const gpu_weighted *)a)->value, y = ((const gpu_weighted *)b)->value;
    return (x > y) - (x < y);
}

/* The definition: sorted by value, the first element whose running sum reaches q · total. */
static double reference(const gpu_weighted *e, long n, double total, double q)
{
    gpu_weighted *s = malloc(sizeof *s * (size_t)(n > 0 ? n : 1));
    for (long k = 0; k < n; k++)
        s[k] = e[k];
    qsort(s, (size_t)n, sizeof *s, by_value);
    double acc = 0.0, v = n > 0 ? s[n - 1].value : 0.0;
    for (long k = 0; k < n; k++) {
        acc += s[k].weight;
        if (acc >= q * total) {
            v = s[k].value;
            break;
        }
    }
    free(s);
    return v;
}

static uint64_t rng = 12345;
static uint64_t next(void)
{
    rng = rng * 6364136223846793005u + 1442695040888963407u;
    return rng >> 33;
}

/* gpu_weighted_quantile on a copy of e (it reorders), equal to the reference. */
static void check_case(const gpu_weighted *e, long n, double total, double q)
{
    gpu_weighted *c = malloc(sizeof *c * (size_t)(n > 0 ? n : 1));
    for (long k = 0; k < n; k++)
        c[k] = e[k];
    double got = gpu_weighted_quantile(c, n, total, q), want = reference(e, n, total, q);
    CHECK(got == want);
    if (got != want)
        fprintf(stderr, "  n %ld q %g: %.17g, want %.17g\n", n, q, got, want);
    free(c);
}

int main(void)
{
    const double qs[] = {0.0, 1e-9, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0};
    gpu_weighted e[2000];
    for (int round = 0; round < 200; round++) {
        long n = 1 + (long)(next() % 2000);
        int distinct = 1 + (int)(next() % (round % 3 == 0 ? 5 : 1000)); /* many ties or few */
        double total = 0.0;
        for (long k = 0; k < n; k++) {
            e[k] = (gpu_weighted){(double)(next() % (uint64_t)distinct) - 0.5 * distinct,
                                  (double)(next() % 7)}; /* zero weights too */
            total += e[k].weight;
        }
        if (round % 5 == 1) /* sorted input, the worst order for a naive pivot */
            qsort(e, (size_t)n, sizeof e[0], by_value);
        if (round % 5 == 2)
            for (long k = 0; k < n / 2; k++) {
                gpu_weighted t = e[k];
                e[k] = e[n - 1 - k], e[n - 1 - k] = t;
            }
        for (size_t i = 0; i < sizeof qs / sizeof qs[0]; i++)
            check_case(e, n, total, qs[i]);
        check_case(e, n, total + 1.0, 1.0); /* the weights fall short: the largest value */
    }
    /* One element, all values equal, and none. */
    gpu_weighted one = {3.5, 2.0};
    CHECK(gpu_weighted_quantile(&one, 1, 2.0, 0.5) == 3.5);
    for (int k = 0; k < 100; k++)
        e[k] = (gpu_weighted){-1.25, 1.0};
    CHECK(gpu_weighted_quantile(e, 100, 100.0, 0.3) == -1.25);
    CHECK(gpu_weighted_quantile(e, 0, 0.0, 0.5) == 0.0);
    /* The value that crosses: weights 1, 1, 8 on values 0, 1, 2; 20 % is reached at 1. */
    gpu_weighted three[] = {{2.0, 8.0}, {0.0, 1.0}, {1.0, 1.0}};
    CHECK(gpu_weighted_quantile(three, 3, 10.0, 0.2) == 1.0);
    CHECK(gpu_weighted_quantile(three, 3, 10.0, 0.21) == 2.0);
    return check_finish();
}
