/* The weighted quantile of a set of values, by selection instead of a sort: the extent fit
 * (gpu_extent.c) takes the flux-weighted quantiles of the beams' centres on every frame.
 *
 *     gpu_weighted e[] = {{value, weight}, ...};
 *     double median = gpu_weighted_quantile(e, n, total_weight, 0.5);   // reorders e
 */
#ifndef CAUSTICS_GPU_QUANTILE_H
#define CAUSTICS_GPU_QUANTILE_H

typedef struct gpu_weighted {
    double value, weight;
} gpu_weighted;

/* The smallest value such that the elements at or below it hold q · total of the weight: what
 * the first element reaching q · total would be in a running sum over e sorted by value. When
 * the weights add up to less (rounding), the largest value; 0 when n is 0. Expected linear
 * time (three-way partitions around median-of-three pivots); e is reordered. */
double gpu_weighted_quantile(gpu_weighted *e, long n, double total, double q);

#endif
