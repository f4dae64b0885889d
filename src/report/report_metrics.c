/* Image metrics: CIEDE2000, the tone mapping they are taken after, relative L2 and energy,
 * block downsampling, and a PFM reader for reference images. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/image.h"
#include "report/report.h"

#define PI 3.14159265358979323846

static double deg(double rad)
{
    return rad * 180.0 / PI;
}
static double rad(double degrees)
{
    return degrees * PI / 180.0;
}

/* Hue angle in degrees, [0, 360); 0 for a neutral colour (Sharma et al. 2005, eq. 4). */
static double hue_deg(double b, double a)
{
    if (a == 0.0 && b == 0.0)
        return 0.0;
    double h = deg(atan2(b, a));
    return h < 0.0 ? h + 360.0 : h;
}

/* Mean hue h̄' and hue difference Δh' with the 180° wrap rules (Sharma et al. eqs. 10, 14). */
static void hue_terms(double h1, double h2, double c1c2, double *mean, double *diff)
{
    double dh = h2 - h1;
    if (c1c2 == 0.0)
        dh = 0.0;
    else if (dh > 180.0)
        dh -= 360.0;
    else if (dh < -180.0)
        dh += 360.0;
    *diff = dh;
    if (c1c2 == 0.0)
        *mean = h1 + h2;
    else if (fabs(h1 - h2) <= 180.0)
        *mean = 0.5 * (h1 + h2);
    else
        *mean = h1 + h2 < 360.0 ? 0.5 * (h1 + h2 + 360.0) : 0.5 * (h1 + h2 - 360.0);
}

double report_ciede2000(const double lab1[3], const double lab2[3])
{
    double c1 = hypot(lab1[1], lab1[2]), c2 = hypot(lab2[1], lab2[2]);
    double cbar7 = pow(0.5 * (c1 + c2), 7.0);
    double g = 0.5 * (1.0 - sqrt(cbar7 / (cbar7 + pow(25.0, 7.0))));
    double a1 = (1.0 + g) * lab1[1], a2 = (1.0 + g) * lab2[1];
    double cp1 = hypot(a1, lab1[2]), cp2 = hypot(a2, lab2[2]);
    double h1 = hue_deg(lab1[2], a1), h2 = hue_deg(lab2[2], a2);
    double hbar, dh;
    hue_terms(h1, h2, cp1 * cp2, &hbar, &dh);
    double dl = lab2[0] - lab1[0], dc = cp2 - cp1;
    double dhh = 2.0 * sqrt(cp1 * cp2) * sin(rad(0.5 * dh));
    double lbar = 0.5 * (lab1[0] + lab2[0]), cbar = 0.5 * (cp1 + cp2);
    double t = 1.0 - 0.17 * cos(rad(hbar - 30.0)) + 0.24 * cos(rad(2.0 * hbar)) +
               0.32 * cos(rad(3.0 * hbar + 6.0)) - 0.20 * cos(rad(4.0 * hbar - 63.0));
    double l50 = (lbar - 50.0) * (lbar - 50.0);
    double sl = 1.0 + 0.015 * l50 / sqrt(20.0 + l50);
    double sc = 1.0 + 0.045 * cbar, sh = 1.0 + 0.015 * cbar * t;
    double dtheta = 30.0 * exp(-pow((hbar - 275.0) / 25.0, 2.0));
    double cbar7p = pow(cbar, 7.0);
    double rt = -2.0 * sqrt(cbar7p / (cbar7p + pow(25.0, 7.0))) * sin(rad(2.0 * dtheta));
    double x = dl / sl, y = dc / sc, z = dhh / sh;
    return sqrt(x * x + y * y + z * z + rt * y * z);
}

static double srgb_decode(double v)
{
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

/* CIE 1976 L*a*b* companding: f(t) = t^(1/3) above (6/29)³, linear below. */
static double lab_f(double t)
{
    const double e = 216.0 / 24389.0, k = 24389.0 / 27.0;
    return t > e ? cbrt(t) : (k * t + 16.0) / 116.0;
}

void report_srgb_to_lab(const double srgb[3], double lab[3])
{
    double r = srgb_decode(srgb[0]), g = srgb_decode(srgb[1]), b = srgb_decode(srgb[2]);
    /* Linear sRGB → XYZ (the sRGB primaries and D65 white at full precision, so that white
     * maps to the white point exactly), relative to the D65 white (0.95047, 1, 1.08883). */
    double x = (0.4124564 * r + 0.3575761 * g + 0.1804375 * b) / 0.95047;
    double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
    double z = (0.0193339 * r + 0.1191920 * g + 0.9503041 * b) / 1.08883;
    double fx = lab_f(x), fy = lab_f(y), fz = lab_f(z);
    lab[0] = 116.0 * fy - 16.0;
    lab[1] = 500.0 * (fx - fy);
    lab[2] = 200.0 * (fy - fz);
}

static double luminance(const float *c)
{
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}

void report_tonemap_pixel(const float rgb[3], double scale, double white, double srgb[3])
{
    float px[3];
    for (int c = 0; c < 3; c++)
        px[c] = isfinite(rgb[c]) ? rgb[c] : 0.0f;
    double l = scale * luminance(px), gain = scale;
    /* io_write_png's extended Reinhard roll-off on luminance, L (1 + L / W²) / (1 + L). */
    if (isfinite(white) && l > 0.0)
        gain *= (1.0 + l / (white * white)) / (1.0 + l);
    for (int c = 0; c < 3; c++)
        srgb[c] = io_srgb_encode(px[c] * gain);
}

report_errors report_compare(int width, int height, const float *ref, const float *img)
{
    long n = (long)width * height;
    double white;
    double scale =
        io_tonemap_scale(width, height, ref, &(io_tonemap){.auto_exposure = true}, &white);
    double diff2 = 0.0, ref2 = 0.0, yi = 0.0, yr = 0.0, de = 0.0;
    for (long k = 0; k < n; k++) {
        const float *a = &ref[3 * k], *b = &img[3 * k];
        for (int c = 0; c < 3; c++) {
            double e = (double)b[c] - a[c];
            diff2 += e * e;
            ref2 += (double)a[c] * a[c];
        }
        yr += luminance(a);
        yi += luminance(b);
        double sa[3], sb[3], la[3], lb[3];
        report_tonemap_pixel(a, scale, white, sa);
        report_tonemap_pixel(b, scale, white, sb);
        report_srgb_to_lab(sa, la);
        report_srgb_to_lab(sb, lb);
        de += report_ciede2000(la, lb);
    }
    return (report_errors){
        .rel_l2 = ref2 > 0.0 ? sqrt(diff2 / ref2) : sqrt(diff2),
        .mean_de2000 = n > 0 ? de / (double)n : 0.0,
        .energy_error = yr != 0.0 ? (yi - yr) / yr : yi,
    };
}

float *report_downsample(int width, int height, const float *rgb, int factor, bool stderr_mode,
                         int *out_width, int *out_height)
{
    int f = factor > 0 ? factor : 1;
    int ow = (width + f - 1) / f, oh = (height + f - 1) / f;
    float *out = calloc((size_t)ow * (size_t)oh * 3, sizeof *out);
    if (!out)
        return NULL;
    for (int by = 0; by < oh; by++)
        for (int bx = 0; bx < ow; bx++) {
            double sum[3] = {0, 0, 0};
            int n = 0;
            for (int y = by * f; y < height && y < (by + 1) * f; y++)
                for (int x = bx * f; x < width && x < (bx + 1) * f; x++, n++)
                    for (int c = 0; c < 3; c++) {
                        double v = rgb[3 * ((long)y * width + x) + c];
                        sum[c] += stderr_mode ? v * v : v;
                    }
            for (int c = 0; c < 3; c++)
                out[3 * ((long)by * ow + bx) + c] =
                    (float)(stderr_mode ? sqrt(sum[c]) / n : sum[c] / n);
        }
    *out_width = ow;
    *out_height = oh;
    return out;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double report_median(double *v, int n)
{
    if (n <= 0)
        return 0.0;
    qsort(v, (size_t)n, sizeof v[0], compare_doubles);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* ---- PFM ------------------------------------------------------------------------------- */

static cx_status pfm_header(FILE *f, const char *path, int *w, int *h, double *scale, cx_diag *d)
{
    char magic[3] = {0};
    if (fscanf(f, "%2s %d %d %lf", magic, w, h, scale) != 4 || strcmp(magic, "PF") != 0 ||
        fgetc(f) == EOF)
        return diag_fail(d, CX_INPUT, "%s: not a 3-channel Portable Float Map", path);
    if (*w < 1 || *h < 1 || *w > GPU_MAX_IMAGE_SIZE || *h > GPU_MAX_IMAGE_SIZE ||
        !isfinite(*scale) || *scale == 0.0)
        return diag_fail(d, CX_INPUT, "%s: bad PFM size %d x %d or scale", path, *w, *h);
    return CX_OK;
}

static float pfm_value(const unsigned char *b, bool little)
{
    uint32_t u =
        little ? (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24
               : (uint32_t)b[3] | (uint32_t)b[2] << 8 | (uint32_t)b[1] << 16 | (uint32_t)b[0] << 24;
    float v;
    memcpy(&v, &u, sizeof v);
    return isfinite(v) ? v : 0.0f;
}

cx_status report_pfm_load(const char *path, int *width, int *height, float **rgb, cx_diag *d)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return diag_fail(d, CX_INPUT, "%s: cannot open the reference image", path);
    int w = 0, h = 0;
    double scale = 0.0;
    unsigned char *bytes = NULL;
    float *out = NULL;
    if (pfm_header(f, path, &w, &h, &scale, d) != CX_OK)
        goto done;
    size_t n = (size_t)w * (size_t)h * 3;
    bytes = malloc(4 * n);
    out = malloc(sizeof *out * n);
    if (!bytes || !out) {
        diag_fail(d, CX_RUNTIME, "%s: out of memory", path);
        goto done;
    }
    if (fread(bytes, 4, n, f) != n) {
        diag_fail(d, CX_INPUT, "%s: the PFM is truncated", path);
        goto done;
    }
    /* Rows are stored bottom to top (the format's definition); scale < 0 = little-endian. */
    for (int y = 0; y < h; y++)
        for (size_t k = 0; k < 3 * (size_t)w; k++)
            out[(size_t)(h - 1 - y) * 3 * (size_t)w + k] =
                pfm_value(&bytes[4 * ((size_t)y * 3 * (size_t)w + k)], scale < 0.0);
    *width = w;
    *height = h;
    *rgb = out;
    out = NULL;
done:
    free(bytes);
    free(out);
    fclose(f);
    return d->status;
}
