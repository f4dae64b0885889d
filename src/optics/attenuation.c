#include <math.h>

#include "optics/optics.h"

bool optics_attenuation_channels(const double color[3], double distance, double kappa[3])
{
    if (!(distance > 0.0) || !isfinite(distance))
        return false;
    bool any = false;
    for (int c = 0; c < 3; c++) {
        double col = isfinite(color[c]) ? fmin(fmax(color[c], 1e-30), 1.0) : 1.0;
        kappa[c] = -log(col) / distance;
        any = any || kappa[c] > 0.0;
    }
    return any;
}

double optics_attenuation_coefficient(const double kappa[3], double lambda_nm)
{
    if (kappa[0] == kappa[1] && kappa[1] == kappa[2])
        return kappa[0];
    double xyz[3], rgb[3], w = 0.0, k = 0.0;
    optics_cmf(lambda_nm, xyz);
    optics_xyz_to_linear_srgb(xyz, rgb);
    for (int c = 0; c < 3; c++) {
        double wc = fmax(rgb[c], 0.0);
        w += wc;
        k += wc * kappa[c];
    }
    return w > 0.0 ? k / w : (kappa[0] + kappa[1] + kappa[2]) / 3.0;
}
