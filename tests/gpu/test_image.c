/* The image writers, read back by independent parsers written from the format definitions:
 * PFM (rows bottom to top, little-endian, scale −1), OpenEXR (magic, version, header
 * attributes, offset table, B/G/R float scanlines), and PNG through stb_image with the sRGB
 * transfer function's closed form. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <stb/stb_image.h>

#include "io/image.h"
#include "tests/check.h"

#define W 5
#define H 3

static float value(int x, int y, int c) { return 0.1f * (float)x + 10.0f * (float)y + 100.0f * (float)c; }

static void make_image(float *rgb)
{
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            for (int c = 0; c < 3; c++)
                rgb[(y * W + x) * 3 + c] = value(x, y, c);
}

static unsigned char *slurp(const char *path, long *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    *size = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *buf = malloc((size_t)*size);
    if (buf && fread(buf, 1, (size_t)*size, f) != (size_t)*size) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    return buf;
}

static uint32_t le32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static float lef(const unsigned char *p)
{
    uint32_t u = le32(p);
    float f;
    memcpy(&f, &u, 4);
    return f;
}

static void test_pfm(const char *path, const float *rgb)
{
    cx_diag d = {0};
    CHECK(io_write_pfm(path, W, H, rgb, &d) == CX_OK);
    long size = 0;
    unsigned char *buf = slurp(path, &size);
    CHECK(buf != NULL);
    if (!buf)
        return;
    int w = 0, h = 0, n = 0;
    double scale = 0;
    CHECK(sscanf((const char *)buf, "PF\n%d %d\n%lf\n%n", &w, &h, &scale, &n) == 3);
    CHECK(w == W && h == H && scale < 0); /* negative scale: little-endian */
    CHECK(size == n + W * H * 12);
    for (int row = 0; row < H && size == n + W * H * 12; row++) /* first row stored = bottom */
        for (int x = 0; x < W; x++)
            for (int c = 0; c < 3; c++)
                CHECK(lef(buf + n + ((row * W + x) * 3 + c) * 4) == value(x, H - 1 - row, c));
    free(buf);
}

/* Finds attribute `name` in the EXR header; returns its value pointer and size. */
static const unsigned char *exr_attribute(const unsigned char *buf, long size, const char *name,
                                          const char *type, uint32_t *value_size, long *end)
{
    long p = 8;
    const unsigned char *found = NULL;
    while (p < size && buf[p] != 0) {
        const char *n = (const char *)buf + p;
        p += (long)strlen(n) + 1;
        const char *t = (const char *)buf + p;
        p += (long)strlen(t) + 1;
        uint32_t s = le32(buf + p);
        p += 4;
        if (strcmp(n, name) == 0 && strcmp(t, type) == 0) {
            found = buf + p;
            *value_size = s;
        }
        p += s;
    }
    *end = p + 1;
    return found;
}

static void test_exr(const char *path, const float *rgb)
{
    cx_diag d = {0};
    CHECK(io_write_exr(path, W, H, rgb, &d) == CX_OK);
    long size = 0, header_end = 0;
    unsigned char *buf = slurp(path, &size);
    CHECK(buf != NULL && size > 8);
    if (!buf)
        return;
    CHECK(le32(buf) == 20000630u && le32(buf + 4) == 2u);
    uint32_t s = 0;
    const unsigned char *ch = exr_attribute(buf, size, "channels", "chlist", &s, &header_end);
    CHECK(ch && s == 55 && ch[0] == 'B' && ch[18] == 'G' && ch[36] == 'R' && le32(ch + 2) == 2);
    const unsigned char *dw = exr_attribute(buf, size, "dataWindow", "box2i", &s, &header_end);
    CHECK(dw && le32(dw + 8) == W - 1 && le32(dw + 12) == H - 1);
    const unsigned char *comp = exr_attribute(buf, size, "compression", "compression", &s,
                                              &header_end);
    CHECK(comp && comp[0] == 0);
    CHECK(exr_attribute(buf, size, "lineOrder", "lineOrder", &s, &header_end) != NULL);
    for (int y = 0; y < H; y++) {
        long off = (long)le32(buf + header_end + 8 * y); /* offsets < 4 GiB here */
        CHECK(off + 8 + W * 12 <= size);
        if (off + 8 + W * 12 > size)
            break;
        CHECK((int)le32(buf + off) == y && le32(buf + off + 4) == W * 12);
        for (int c = 0; c < 3; c++) /* B, G, R planes */
            for (int x = 0; x < W; x++)
                CHECK(lef(buf + off + 8 + (c * W + x) * 4) == value(x, y, 2 - c));
    }
    free(buf);
}

static void test_png(const char *path)
{
    float rgb[W * H * 3];
    for (int k = 0; k < W * H * 3; k++)
        rgb[k] = (float)k / (W * H * 3 - 1); /* 0 .. 1 */
    rgb[0] = NAN; /* written as black */
    cx_diag d = {0};
    io_tonemap tm = {.exposure_ev = 1.0}; /* × 2 */
    CHECK(io_write_png(path, W, H, rgb, &tm, &d) == CX_OK);
    int w, h, n;
    unsigned char *px = stbi_load(path, &w, &h, &n, 3);
    CHECK(px && w == W && h == H);
    for (int k = 0; px && k < W * H * 3; k++) {
        double v = k == 0 ? 0.0 : fmin(2.0 * rgb[k], 1.0);
        double srgb = v <= 0.0031308 ? 12.92 * v : 1.055 * pow(v, 1 / 2.4) - 0.055;
        CHECK(abs((int)px[k] - (int)lround(255 * srgb)) <= 1);
    }
    stbi_image_free(px);
    /* auto exposure: the median of the non-zero luminances maps to mid grey; a flat image's
     * white point is then 1 (the roll-off never darkens below its input's range) */
    io_tonemap a = {.auto_exposure = true};
    float grey[W * H * 3];
    for (int k = 0; k < W * H * 3; k++)
        grey[k] = 4.0f;
    double white;
    CHECK_REL(io_tonemap_scale(W, H, grey, &a, &white), IO_AUTO_MID_GREY / 4.0, 1e-12);
    CHECK(white == 1.0);
    /* manual exposure has no roll-off */
    CHECK(io_tonemap_scale(W, H, grey, &tm, &white) == 2.0 && isinf(white));
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Auto exposure against the order statistics of the sorted luminances, on images of many sizes
 * with black pixels, NaN and runs of equal values (which a selection must step over). */
static void test_auto_exposure(void)
{
    enum { MAX = 1200 };
    static float rgb[MAX * 3];
    static double lum[MAX];
    uint32_t state = 12345u;
    io_tonemap a = {.auto_exposure = true};
    for (int w = 1; w <= MAX; w += w < 40 ? 1 : 97) {
        int n = 0;
        for (int k = 0; k < w; k++) {
            state = state * 1664525u + 1013904223u;
            uint32_t r = state >> 8;
            /* a quarter black, an eighth NaN, the rest from 16 levels (ties) or continuous */
            float v = r % 4 == 0 ? 0.0f : r % 8 == 1 ? NAN
                      : r % 3 == 0 ? (float)(r % 16) + 1.0f : (float)(r % 100003) / 977.0f + 0.01f;
            for (int c = 0; c < 3; c++)
                rgb[3 * k + c] = v * (float)(c + 1);
            double y = 0.2126 * rgb[3 * k] + 0.7152 * rgb[3 * k + 1] + 0.0722 * rgb[3 * k + 2];
            if (y > 0.0 && isfinite(y))
                lum[n++] = y;
        }
        double white, scale = io_tonemap_scale(w, 1, rgb, &a, &white);
        if (n == 0) {
            CHECK(scale == 1.0 && isinf(white));
            continue;
        }
        qsort(lum, (size_t)n, sizeof lum[0], compare_doubles);
        double expect = IO_AUTO_MID_GREY / lum[(n - 1) / 2];
        CHECK(scale == expect);
        CHECK(white == fmax(1.0, expect * lum[(long)floor(IO_AUTO_WHITE_PERCENTILE * (n - 1))]));
    }
}

/* The step table gives the code that rounding the transfer function gives, exactly: at every
 * step, one ulp either side of it, and at random values over [-0.1, 1.1]. */
static void test_srgb_codes(void)
{
    io_srgb_steps steps;
    io_srgb_steps_init(&steps);
    int wrong = 0;
    for (int k = 0; k < 255; k++) {
        double at = steps.at[k];
        CHECK(k == 0 || at > steps.at[k - 1]);
        double probes[3] = {nextafter(at, 0.0), at, nextafter(at, 2.0)};
        for (int i = 0; i < 3; i++)
            wrong += io_srgb_code(&steps, probes[i]) !=
                     (unsigned char)lround(255.0 * io_srgb_encode(probes[i]));
        CHECK(io_srgb_code(&steps, at) == k + 1 && io_srgb_code(&steps, probes[0]) == k);
    }
    uint32_t state = 7u;
    for (int i = 0; i < 200000; i++) {
        state = state * 1664525u + 1013904223u;
        double v = -0.1 + 1.2 * (double)state / 4294967296.0;
        wrong += io_srgb_code(&steps, v) != (unsigned char)lround(255.0 * io_srgb_encode(v));
    }
    CHECK(wrong == 0);
    CHECK(io_srgb_code(&steps, 0.0) == 0 && io_srgb_code(&steps, 1.0) == 255);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : ".";
    char pfm[1024], exr[1024], png[1024];
    snprintf(pfm, sizeof pfm, "%s/test_image.pfm", dir);
    snprintf(exr, sizeof exr, "%s/test_image.exr", dir);
    snprintf(png, sizeof png, "%s/test_image.png", dir);
    float rgb[W * H * 3];
    make_image(rgb);
    test_pfm(pfm, rgb);
    test_exr(exr, rgb);
    test_png(png);
    test_auto_exposure();
    test_srgb_codes();
    cx_diag d = {0};
    CHECK(io_write_pfm("/nonexistent-dir/x.pfm", W, H, rgb, &d) == CX_RUNTIME);
    return check_finish();
}
