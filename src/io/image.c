#include "io/image.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>

static double luminance(const float *c)
{
    return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; /* Rec. 709 / sRGB primaries */
}

static float finite_or_zero(float v) { return isfinite(v) ? v : 0.0f; }

/* ---- tone mapping and PNG ------------------------------------------------------------- */

double io_srgb_encode(double v)
{
    if (!(v > 0.0))
        return 0.0;
    if (v >= 1.0)
        return 1.0;
    return v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1.0 / 2.4) - 0.055;
}

static unsigned char direct_code(double v)
{
    return (unsigned char)lround(255.0 * io_srgb_encode(v));
}

/* Each step starts from the inverse transfer function at the code's lower rounding edge and
 * is moved by single ulps to where the code (as direct_code rounds it) actually changes. */
void io_srgb_steps_init(io_srgb_steps *steps)
{
    for (int k = 1; k <= 255; k++) {
        double c = (k - 0.5) / 255.0;
        double v = c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
        for (int i = 0; i < 64 && direct_code(v) >= k; i++)
            v = nextafter(v, 0.0);
        for (int i = 0; i < 64 && direct_code(v) < k; i++)
            v = nextafter(v, 2.0);
        steps->at[k - 1] = v;
    }
}

unsigned char io_srgb_code(const io_srgb_steps *steps, double linear)
{
    int code = 0; /* the number of steps at or below linear, by halving */
    for (int half = 128; half > 0; half >>= 1)
        if (code + half <= 255 && linear >= steps->at[code + half - 1])
            code += half;
    return (unsigned char)code;
}

/* Moves the k-th smallest of v[0..n) to v[k], the smaller ones before it and the larger after
 * (Hoare's FIND with a median-of-three pivot): expected linear time where a sort of a whole
 * image's luminances took most of the PNG's time. v holds no NaN. */
static void select_kth(double *v, long n, long k)
{
    long lo = 0, hi = n - 1;
    while (lo < hi) {
        double a = v[lo], b = v[lo + (hi - lo) / 2], c = v[hi];
        double pivot = a < b ? (b < c ? b : a < c ? c : a) : (a < c ? a : b < c ? c : b);
        long i = lo, j = hi;
        while (i <= j) {
            while (v[i] < pivot)
                i++;
            while (v[j] > pivot)
                j--;
            if (i <= j) {
                double t = v[i];
                v[i++] = v[j];
                v[j--] = t;
            }
        }
        /* v[lo..j] <= pivot <= v[i..hi], and every element between j and i equals it */
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return;
    }
}

double io_tonemap_scale(int width, int height, const float *rgb, const io_tonemap *desc,
                        double *white)
{
    *white = INFINITY;
    if (!desc->auto_exposure)
        return pow(2.0, desc->exposure_ev);
    long pixels = (long)width * height, n = 0;
    double *lum = malloc(sizeof(double) * (size_t)(pixels > 0 ? pixels : 1));
    if (!lum)
        return 1.0;
    for (long k = 0; k < pixels; k++) {
        double y = luminance(&rgb[3 * k]);
        if (y > 0.0 && isfinite(y))
            lum[n++] = y;
    }
    double scale = 1.0;
    if (n > 0) {
        /* The white percentile first: the median is then among the values below it. */
        long top = (long)floor(IO_AUTO_WHITE_PERCENTILE * (double)(n - 1)), mid = (n - 1) / 2;
        select_kth(lum, n, top);
        select_kth(lum, top + 1, mid);
        scale = IO_AUTO_MID_GREY / lum[mid];
        *white = fmax(1.0, scale * lum[top]);
    }
    free(lum);
    return scale;
}

/* Extended Reinhard on luminance: L (1 + L / W²) / (1 + L); W = +inf is the identity. */
static double rolloff_gain(double l, double white)
{
    if (!isfinite(white) || !(l > 0.0))
        return 1.0;
    return (1.0 + l / (white * white)) / (1.0 + l);
}

/* libpng reports an error by a long jump back into write_png_rows, which names the file. */
static void png_failed(png_structp png, png_const_charp message)
{
    (void)message;
    png_longjmp(png, 1);
}

static void png_warned(png_structp png, png_const_charp message)
{
    (void)png, (void)message;
}

/* 8-bit RGB rows, top first, through libpng and zlib (its default level). Rows are not
 * filtered: the renders are mostly black or flat, where the adaptive filters made bigger files
 * (the default render: 17 kB against 20 kB) and took twice as long. */
static cx_status write_png_rows(const char *path, int width, int height,
                                const unsigned char *bytes, cx_diag *d)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return diag_fail(d, CX_RUNTIME, "%s: cannot create: %s", path, strerror(errno));
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, png_failed, png_warned);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        fclose(f);
        return diag_fail(d, CX_RUNTIME, "%s: out of memory", path);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(f);
        return diag_fail(d, CX_RUNTIME, "%s: cannot write the PNG", path);
    }
    png_init_io(png, f);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < height; y++)
        png_write_row(png, bytes + (size_t)3 * (size_t)width * (size_t)y);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    if (fclose(f) != 0)
        return diag_fail(d, CX_RUNTIME, "%s: cannot write the PNG: %s", path, strerror(errno));
    return CX_OK;
}

cx_status io_write_png(const char *path, int width, int height, const float *rgb,
                       const io_tonemap *desc, cx_diag *d)
{
    long pixels = (long)width * height;
    unsigned char *bytes = malloc((size_t)(3 * pixels));
    if (!bytes)
        return diag_fail(d, CX_RUNTIME, "%s: out of memory", path);
    double white;
    double scale = io_tonemap_scale(width, height, rgb, desc, &white);
    io_srgb_steps steps;
    io_srgb_steps_init(&steps);
    for (long k = 0; k < pixels; k++) {
        float px[3] = {finite_or_zero(rgb[3 * k]), finite_or_zero(rgb[3 * k + 1]),
                       finite_or_zero(rgb[3 * k + 2])};
        double gain = scale * rolloff_gain(scale * luminance(px), white);
        for (int c = 0; c < 3; c++)
            bytes[3 * k + c] = io_srgb_code(&steps, px[c] * gain);
    }
    cx_status s = write_png_rows(path, width, height, bytes, d);
    free(bytes);
    return s;
}

/* ---- little-endian output ------------------------------------------------------------- */

typedef struct le_file {
    FILE *f;
    const char *path;
} le_file;

static void put_bytes(le_file *o, const void *p, size_t n) { fwrite(p, 1, n, o->f); }

static void put_u32(le_file *o, uint32_t v)
{
    unsigned char b[4] = {(unsigned char)v, (unsigned char)(v >> 8), (unsigned char)(v >> 16),
                          (unsigned char)(v >> 24)};
    put_bytes(o, b, 4);
}

static void put_u64(le_file *o, uint64_t v)
{
    put_u32(o, (uint32_t)v);
    put_u32(o, (uint32_t)(v >> 32));
}

static void put_f32(le_file *o, float v)
{
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    put_u32(o, bits);
}

static cx_status open_out(le_file *o, const char *path, cx_diag *d)
{
    o->path = path;
    o->f = fopen(path, "wb");
    if (!o->f)
        return diag_fail(d, CX_RUNTIME, "%s: cannot create: %s", path, strerror(errno));
    return CX_OK;
}

static cx_status close_out(le_file *o, cx_diag *d)
{
    bool failed = ferror(o->f) != 0;
    failed = fclose(o->f) != 0 || failed;
    if (failed)
        return diag_fail(d, CX_RUNTIME, "%s: write failed", o->path);
    return CX_OK;
}

/* ---- PFM ------------------------------------------------------------------------------ */

/* Portable Float Map: "PF", width height, scale −1 (little-endian), rows bottom to top. */
cx_status io_write_pfm(const char *path, int width, int height, const float *rgb, cx_diag *d)
{
    le_file o;
    if (open_out(&o, path, d) != CX_OK)
        return d->status;
    fprintf(o.f, "PF\n%d %d\n-1.0\n", width, height);
    for (int row = height - 1; row >= 0; row--)
        for (long k = (long)row * width * 3; k < ((long)row + 1) * width * 3; k++)
            put_f32(&o, finite_or_zero(rgb[k]));
    return close_out(&o, d);
}

/* ---- OpenEXR -------------------------------------------------------------------------- */

#define EXR_MAGIC 20000630u
#define EXR_PIXEL_FLOAT 2u

static void put_attribute(le_file *o, const char *name, const char *type, uint32_t size)
{
    put_bytes(o, name, strlen(name) + 1);
    put_bytes(o, type, strlen(type) + 1);
    put_u32(o, size);
}

static void put_box(le_file *o, const char *name, int width, int height)
{
    put_attribute(o, name, "box2i", 16);
    put_u32(o, 0);
    put_u32(o, 0);
    put_u32(o, (uint32_t)(width - 1));
    put_u32(o, (uint32_t)(height - 1));
}

/* The header of a single-part scanline image with FLOAT B, G, R channels (alphabetical, as
 * the format requires); returns its size in bytes. */
static long put_exr_header(le_file *o, int width, int height)
{
    put_u32(o, EXR_MAGIC);
    put_u32(o, 2); /* version 2, single-part scanline, no flags */
    put_attribute(o, "channels", "chlist", 3 * 18 + 1);
    for (const char *c = "BGR"; *c; c++) {
        put_bytes(o, c, 1);
        put_bytes(o, "", 1);
        put_u32(o, EXR_PIXEL_FLOAT);
        put_u32(o, 0); /* pLinear and three reserved bytes */
        put_u32(o, 1); /* x sampling */
        put_u32(o, 1); /* y sampling */
    }
    put_bytes(o, "", 1);
    put_attribute(o, "compression", "compression", 1);
    put_bytes(o, "", 1); /* NO_COMPRESSION */
    put_box(o, "dataWindow", width, height);
    put_box(o, "displayWindow", width, height);
    put_attribute(o, "lineOrder", "lineOrder", 1);
    put_bytes(o, "", 1); /* INCREASING_Y */
    put_attribute(o, "pixelAspectRatio", "float", 4);
    put_f32(o, 1.0f);
    put_attribute(o, "screenWindowCenter", "v2f", 8);
    put_f32(o, 0.0f);
    put_f32(o, 0.0f);
    put_attribute(o, "screenWindowWidth", "float", 4);
    put_f32(o, 1.0f);
    put_bytes(o, "", 1); /* end of header */
    return ftell(o->f);
}

cx_status io_write_exr(const char *path, int width, int height, const float *rgb, cx_diag *d)
{
    le_file o;
    if (open_out(&o, path, d) != CX_OK)
        return d->status;
    long header = put_exr_header(&o, width, height);
    uint64_t line_bytes = 8 + 3 * 4 * (uint64_t)width;
    uint64_t first = (uint64_t)header + 8 * (uint64_t)height;
    for (int y = 0; y < height; y++)
        put_u64(&o, first + (uint64_t)y * line_bytes);
    for (int y = 0; y < height; y++) {
        put_u32(&o, (uint32_t)y);
        put_u32(&o, (uint32_t)(3 * 4 * width));
        const float *row = &rgb[(long)y * width * 3];
        for (int c = 2; c >= 0; c--) /* B, G, R */
            for (int x = 0; x < width; x++)
                put_f32(&o, finite_or_zero(row[3 * x + c]));
    }
    return close_out(&o, d);
}
