/* The report's pictures, drawn into a linear RGB buffer and written with io_write_png at
 * exposure 0 (so the PNG holds exactly the display colours chosen here): the log–log
 * error-against-time plot and the contact sheet. Text comes from stb_easy_font's quads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/image.h"
#include "report/report.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

typedef struct canvas {
    int width, height;
    float *rgb; /* linear */
} canvas;

static float srgb_decode(double v)
{
    return (float)(v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4));
}

static void put(canvas *c, int x, int y, const float rgb[3])
{
    if (x < 0 || y < 0 || x >= c->width || y >= c->height)
        return;
    memcpy(&c->rgb[3 * ((long)y * c->width + x)], rgb, 3 * sizeof(float));
}

static void fill_rect(canvas *c, int x0, int y0, int x1, int y1, const float rgb[3])
{
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            put(c, x, y, rgb);
}

/* A line `width` pixels thick, by stepping along its longer axis. */
static void line(canvas *c, double x0, double y0, double x1, double y1, int width,
                 const float rgb[3])
{
    double n = fmax(fabs(x1 - x0), fabs(y1 - y0));
    int steps = (int)fmin(ceil(n), 1e5);
    for (int k = 0; k <= steps; k++) {
        double t = steps ? (double)k / steps : 0.0;
        int x = (int)lround(x0 + t * (x1 - x0)), y = (int)lround(y0 + t * (y1 - y0));
        fill_rect(c, x - width / 2, y - width / 2, x - width / 2 + width, y - width / 2 + width,
                  rgb);
    }
}

/* Text with its top-left corner at (x, y), each font pixel `scale` pixels wide. */
static void text(canvas *c, int x, int y, const char *s, int scale, const float rgb[3])
{
    static char vbuf[64 * 1024];
    char buf[256];
    snprintf(buf, sizeof buf, "%s", s);
    int quads = stb_easy_font_print(0, 0, buf, NULL, vbuf, sizeof vbuf);
    for (int q = 0; q < quads; q++) {
        const float *v0 = (const float *)(vbuf + 64 * q), *v2 = (const float *)(vbuf + 64 * q + 32);
        fill_rect(c, x + (int)(v0[0] * scale), y + (int)(v0[1] * scale), x + (int)(v2[0] * scale),
                  y + (int)(v2[1] * scale), rgb);
    }
}

static int text_width(const char *s, int scale)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", s);
    return stb_easy_font_width(buf) * scale;
}

static cx_status canvas_init(canvas *c, int w, int h, float grey, cx_diag *d)
{
    c->width = w;
    c->height = h;
    c->rgb = malloc(sizeof(float) * 3 * (size_t)w * (size_t)h);
    if (!c->rgb)
        return diag_fail(d, CX_RUNTIME, "out of memory for a %dx%d picture", w, h);
    for (long k = 0; k < 3L * w * h; k++)
        c->rgb[k] = grey;
    return CX_OK;
}

static cx_status canvas_write(canvas *c, const char *path, cx_diag *d)
{
    cx_status s = io_write_png(path, c->width, c->height, c->rgb, &(io_tonemap){0}, d);
    free(c->rgb);
    c->rgb = NULL;
    return s;
}

/* ---- the plot -------------------------------------------------------------------------- */

typedef struct axes {
    int x0, y0, x1, y1;        /* the plotting area in pixels */
    double lx0, lx1, ly0, ly1; /* its range in log10 */
} axes;

static double ax_x(const axes *a, double v)
{
    return a->x0 + (log10(v) - a->lx0) / (a->lx1 - a->lx0) * (a->x1 - a->x0);
}
static double ax_y(const axes *a, double v)
{
    return a->y1 - (log10(v) - a->ly0) / (a->ly1 - a->ly0) * (a->y1 - a->y0);
}

/* Whole decades around every positive point. */
static void data_range(const report_plot_desc *p, double *lx0, double *lx1, double *ly0,
                       double *ly1)
{
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (int k = 0; k < p->curve_count; k++)
        for (int i = 0; i < p->curves[k].count; i++) {
            double x = p->curves[k].x[i], y = p->curves[k].y[i];
            if (!(x > 0.0 && y > 0.0 && isfinite(x) && isfinite(y)))
                continue;
            xmin = fmin(xmin, x), xmax = fmax(xmax, x), ymin = fmin(ymin, y), ymax = fmax(ymax, y);
        }
    if (!isfinite(xmin))
        xmin = ymin = 1.0, xmax = ymax = 10.0;
    *lx0 = floor(log10(xmin)), *lx1 = fmax(ceil(log10(xmax)), *lx0 + 1);
    *ly0 = floor(log10(ymin)), *ly1 = fmax(ceil(log10(ymax)), *ly0 + 1);
}

static void draw_grid(canvas *c, const axes *a, const report_plot_desc *p)
{
    static const float grid[3] = {0.6f, 0.6f, 0.6f}, minor[3] = {0.85f, 0.85f, 0.85f},
                       ink[3] = {0, 0, 0};
    char buf[32];
    for (double e = a->lx0; e <= a->lx1 + 1e-9; e++)
        for (int m = 1; m < 10 && e + log10(m) <= a->lx1 + 1e-9; m++) {
            double x = ax_x(a, m * pow(10.0, e));
            line(c, x, a->y0, x, a->y1, 1, m == 1 ? grid : minor);
            snprintf(buf, sizeof buf, "1e%g", e);
            if (m == 1)
                text(c, (int)x - text_width(buf, 2) / 2, a->y1 + 8, buf, 2, ink);
        }
    for (double e = a->ly0; e <= a->ly1 + 1e-9; e++)
        for (int m = 1; m < 10 && e + log10(m) <= a->ly1 + 1e-9; m++) {
            double y = ax_y(a, m * pow(10.0, e));
            line(c, a->x0, y, a->x1, y, 1, m == 1 ? grid : minor);
            snprintf(buf, sizeof buf, "1e%g", e);
            if (m == 1)
                text(c, a->x0 - 8 - text_width(buf, 2), (int)y - 6, buf, 2, ink);
        }
    line(c, a->x0, a->y1, a->x1, a->y1, 2, ink);
    line(c, a->x0, a->y0, a->x0, a->y1, 2, ink);
    if (p->x_label)
        text(c, (a->x0 + a->x1 - text_width(p->x_label, 2)) / 2, a->y1 + 34, p->x_label, 2, ink);
    if (p->y_label)
        text(c, 8, a->y0 - 30, p->y_label, 2, ink);
    if (p->title)
        text(c, a->x0, 8, p->title, 2, ink);
}

static void marker(canvas *c, double x, double y, bool ring, const float rgb[3])
{
    int xi = (int)lround(x), yi = (int)lround(y);
    if (!ring) {
        fill_rect(c, xi - 3, yi - 3, xi + 4, yi + 4, rgb);
        return;
    }
    for (int k = 0; k < 48; k++) {
        double t = 2.0 * M_PI * k / 48;
        fill_rect(c, xi + (int)lround(7 * cos(t)) - 1, yi + (int)lround(7 * sin(t)) - 1,
                  xi + (int)lround(7 * cos(t)) + 1, yi + (int)lround(7 * sin(t)) + 1, rgb);
    }
}

static void draw_curve(canvas *c, const axes *a, const report_curve *k, int index)
{
    float rgb[3] = {srgb_decode(k->rgb[0]), srgb_decode(k->rgb[1]), srgb_decode(k->rgb[2])};
    bool have = false;
    double px = 0, py = 0;
    for (int i = 0; i < k->count; i++) {
        if (!(k->x[i] > 0.0 && k->y[i] > 0.0 && isfinite(k->x[i]) && isfinite(k->y[i])))
            continue;
        double x = ax_x(a, k->x[i]), y = ax_y(a, k->y[i]);
        if (k->line && have)
            line(c, px, py, x, y, 2, rgb);
        marker(c, x, y, k->ring, rgb);
        px = x, py = y, have = true;
    }
    int ly = a->y0 + 10 + 26 * index;
    marker(c, a->x1 + 24, ly + 6, k->ring, rgb);
    if (k->line)
        line(c, a->x1 + 12, ly + 6, a->x1 + 36, ly + 6, 2, rgb);
    text(c, a->x1 + 44, ly, k->label ? k->label : "", 2, (float[3]){0, 0, 0});
}

cx_status report_plot_write(const char *path, const report_plot_desc *p, cx_diag *d)
{
    canvas c;
    int w = p->width > 0 ? p->width : 960, h = p->height > 0 ? p->height : 640;
    if (canvas_init(&c, w, h, 1.0f, d) != CX_OK)
        return d->status;
    axes a = {.x0 = 110, .y0 = 72, .x1 = w - 260, .y1 = h - 70};
    data_range(p, &a.lx0, &a.lx1, &a.ly0, &a.ly1);
    draw_grid(&c, &a, p);
    for (int k = 0; k < p->curve_count; k++)
        draw_curve(&c, &a, &p->curves[k], k);
    return canvas_write(&c, path, d);
}

/* ---- the contact sheet ----------------------------------------------------------------- */

/* Tile t scaled to tw × th by box filtering (nearest pixel when enlarging), tone mapped. */
static void draw_tile(canvas *c, const report_tile *t, int ox, int oy, int tw, int th, double scale,
                      double white)
{
    for (int y = 0; y < th; y++)
        for (int x = 0; x < tw; x++) {
            int sx0 = x * t->width / tw, sx1 = (x + 1) * t->width / tw;
            int sy0 = y * t->height / th, sy1 = (y + 1) * t->height / th;
            sx1 = sx1 > sx0 ? sx1 : sx0 + 1, sy1 = sy1 > sy0 ? sy1 : sy0 + 1;
            double sum[3] = {0, 0, 0};
            int n = 0;
            for (int sy = sy0; sy < sy1 && sy < t->height; sy++)
                for (int sx = sx0; sx < sx1 && sx < t->width; sx++, n++)
                    for (int k = 0; k < 3; k++)
                        sum[k] += t->rgb[3 * ((long)sy * t->width + sx) + k];
            float mean[3] = {(float)(sum[0] / n), (float)(sum[1] / n), (float)(sum[2] / n)};
            double srgb[3];
            report_tonemap_pixel(mean, scale, white, srgb);
            float lin[3] = {srgb_decode(srgb[0]), srgb_decode(srgb[1]), srgb_decode(srgb[2])};
            put(c, ox + x, oy + y, lin);
        }
}

cx_status report_sheet_write(const char *path, const report_tile *tiles, int count, int columns,
                             int tile_width, double scale, double white, cx_diag *d)
{
    if (count <= 0 || columns <= 0 || tile_width <= 0 || tiles[0].width <= 0)
        return diag_fail(d, CX_INPUT, "%s: no images for the contact sheet", path);
    int tw = tile_width, th = (int)lround((double)tw * tiles[0].height / tiles[0].width);
    int label_h = 14, gap = 4, rows = (count + columns - 1) / columns;
    canvas c;
    if (canvas_init(&c, columns * (tw + gap) + gap, rows * (th + label_h + gap) + gap, 0.02f, d) !=
        CX_OK)
        return d->status;
    static const float ink[3] = {1, 1, 1};
    for (int k = 0; k < count; k++) {
        int ox = gap + (k % columns) * (tw + gap), oy = gap + (k / columns) * (th + label_h + gap);
        if (tiles[k].rgb && tiles[k].width > 0 && tiles[k].height > 0)
            draw_tile(&c, &tiles[k], ox, oy, tw, th, scale, white);
        text(&c, ox + 2, oy + th + 3, tiles[k].label ? tiles[k].label : "", 1, ink);
    }
    return canvas_write(&c, path, d);
}
