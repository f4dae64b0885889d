/* Weighted quantile by selection (quantile.h). */
#include "gpu/quantile.h"

static double median3(double a, double b, double c)
{
    return a < b ? (b < c ? b : a < c ? c : a) : (a < c ? a : b < c ? c : b);
}

double gpu_weighted_quantile(gpu_weighted *e, long n, double total, double q)
{
    double target = q * total, below = 0.0;
    /* The answer is in e[lo..hi), which is never empty (each step keeps a part with at least
     * one element); e[0..lo) are smaller and hold `below` of the weight. */
    long lo = 0, hi = n;
    while (hi - lo > 1) {
        double pivot = median3(e[lo].value, e[lo + (hi - lo) / 2].value, e[hi - 1].value);
        /* Three-way partition: [lo, lt) < pivot, [lt, gt) == pivot, [gt, hi) > pivot. */
        long lt = lo, i = lo, gt = hi;
        double less = 0.0, equal = 0.0;
        while (i < gt) {
            gpu_weighted x = e[i];
            if (x.value < pivot) {
                e[i++] = e[lt], e[lt++] = x, less += x.weight;
            } else if (x.value > pivot) {
                e[i] = e[--gt], e[gt] = x;
            } else {
                i++, equal += x.weight;
            }
        }
        if (lt > lo && below + less >= target) {
            hi = lt;
        } else if (below + less + equal >= target || gt == hi) {
            return pivot; /* nothing above it: the largest value, where the sums fall short */
        } else {
            below += less + equal;
            lo = gt;
        }
    }
    return n > 0 ? e[lo].value : 0.0;
}
