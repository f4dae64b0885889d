/* Image writers: linear float RGB images (rows top to bottom, 3 floats per pixel) to files.
 *
 *     io_write_pfm("out.pfm", w, h, rgb, &d);    // Portable Float Map, as that format defines
 *     io_write_exr("out.exr", w, h, rgb, &d);    // OpenEXR, uncompressed FLOAT scanlines
 *     io_tonemap desc = {.exposure_ev = 0, .auto_exposure = true};
 *     io_write_png("out.png", w, h, rgb, &desc, &d);  // tone mapped to 8-bit sRGB
 *
 * Float files keep the values as they are (linear, unclamped); non-finite values are written
 * as 0 so that no reader meets a NaN. Failures are CX_RUNTIME with the file name. */
#ifndef CAUSTICS_IO_IMAGE_H
#define CAUSTICS_IO_IMAGE_H

#include <stdbool.h>

#include "common/diag.h"

/* PNG tone mapping. Manual exposure: scale = 2^exposure_ev, then clamp. Auto exposure: the
 * scale that maps the median luminance of the non-zero pixels to IO_AUTO_MID_GREY (with the
 * direct light on, the sunlit plane; with it off, the typical caustic), then a highlight
 * roll-off on luminance — extended Reinhard, L' = L (1 + L / W²) / (1 + L) with the white W at
 * the IO_AUTO_WHITE_PERCENTILE luminance — that keeps each pixel's chromaticity, so caustics
 * far brighter than the sunlit plane keep their colour instead of clipping to white. Then the
 * sRGB transfer function. */
#define IO_AUTO_MID_GREY 0.18
#define IO_AUTO_WHITE_PERCENTILE 0.999

typedef struct io_tonemap {
    double exposure_ev;
    bool auto_exposure;
} io_tonemap;

/* The linear scale that desc applies to the image before the roll-off and transfer function,
 * and (auto exposure) the scaled white luminance of the roll-off; +inf means none. */
double io_tonemap_scale(int width, int height, const float *rgb, const io_tonemap *desc,
                        double *white);
/* sRGB transfer function (IEC 61966-2-1) of a linear value, clamped to [0, 1]. */
double io_srgb_encode(double linear);

/* The 8-bit code lround(255 io_srgb_encode(v)) found among the 255 linear values where it
 * steps up (io_srgb_steps_init, about a thousand power functions once per image), so a PNG
 * costs no power function per channel. */
typedef struct io_srgb_steps {
    double at[255]; /* at[k]: the least linear value whose code is k + 1 */
} io_srgb_steps;
void io_srgb_steps_init(io_srgb_steps *steps);
unsigned char io_srgb_code(const io_srgb_steps *steps, double linear);

cx_status io_write_png(const char *path, int width, int height, const float *rgb,
                       const io_tonemap *desc, cx_diag *d);
cx_status io_write_pfm(const char *path, int width, int height, const float *rgb, cx_diag *d);
cx_status io_write_exr(const char *path, int width, int height, const float *rgb, cx_diag *d);

#endif
