/* Overlay text from stb_easy_font (quads of 16-byte vertices: x, y, z, RGBA8), turned into
 * triangles on a translucent panel. */
#include <stdio.h>
#include <string.h>

#include "view/view_internal.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#include <stb/stb_easy_font.h>
#pragma GCC diagnostic pop

#define PANEL_RGBA 0xb0000000u /* black, alpha 0.69 (A in the top byte: R is byte 0) */
#define PANEL_MARGIN 4.0f
#define MAX_TEXT_QUADS 8000

typedef struct easy_vertex {
    float x, y, z;
    unsigned char rgba[4];
} easy_vertex;

/* Quad (x0, y0)–(x1, y1) as two triangles. */
static long emit_quad(view_text_vertex *out, long at, long capacity, const float q[4],
                      unsigned rgba)
{
    if (capacity - at < 6)
        return at;
    const float corners[6][2] = {{q[0], q[1]}, {q[2], q[1]}, {q[2], q[3]},
                                 {q[0], q[1]}, {q[2], q[3]}, {q[0], q[3]}};
    for (int k = 0; k < 6; k++)
        out[at + k] = (view_text_vertex){{corners[k][0], corners[k][1]}, rgba};
    return at + 6;
}

long view_text_panel(view_text_vertex *out, long capacity, float x, float y, float scale,
                     const char *text, unsigned rgba)
{
    static easy_vertex quads[MAX_TEXT_QUADS * 4];
    char buf[8192];
    snprintf(buf, sizeof buf, "%s", text);
    float w = (float)stb_easy_font_width(buf) * scale, h = (float)stb_easy_font_height(buf) * scale;
    const float panel[4] = {x - PANEL_MARGIN, y - PANEL_MARGIN, x + w + PANEL_MARGIN,
                            y + h + PANEL_MARGIN};
    long at = emit_quad(out, 0, capacity, panel, PANEL_RGBA);
    unsigned char colour[4];
    memcpy(colour, &rgba, sizeof colour);
    int n = stb_easy_font_print(0, 0, buf, colour, quads, (int)sizeof quads);
    for (int k = 0; k < n; k++) {
        const easy_vertex *v = &quads[4 * k];
        const float q[4] = {x + v[0].x * scale, y + v[0].y * scale, x + v[2].x * scale,
                            y + v[2].y * scale};
        at = emit_quad(out, at, capacity, q, rgba);
    }
    return at;
}
