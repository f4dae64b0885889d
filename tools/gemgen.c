/* gemgen: writes the glTF 2.0 models of models/ (gems, prism, slab, simple solids).
 *
 * Each solid is a convex polyhedron given as an intersection of half-spaces, one per facet.
 * Its faces are found by clipping a large square lying in each plane by all the other planes
 * (Sutherland–Hodgman on convex polygons); the corners are then welded so that neighbouring
 * faces share identical coordinates. A defined facet that does not come out as a face is an
 * error, so the face counts printed are those of the cut's design. Geometry is built in
 * millimetres and written in metres, lowest point at y = 0, table or top facing +Y.
 *
 *     gemgen OUTDIR      writes every model into OUTDIR
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "common/diag.h"
#include "common/vec3.h"

#define GG_PI 3.14159265358979323846
#define GG_MAX_PLANES 96
#define GG_MAX_POLY (GG_MAX_PLANES + 8)  /* each convex clip adds at most one corner */
#define GG_MAX_VERTICES 512
#define GG_MAX_FACE_INDICES (GG_MAX_PLANES * GG_MAX_POLY)
#define GG_METRES_PER_MM 0.001
#define GG_RECEIVER_DROP_MM 8.0   /* receiver plane distance below the lowest point */
#define GG_RECEIVER_SIDE_MM 60.0
#define GG_MIN_EDGE_MM 0.05       /* shorter edges are slivers: a design error */
#define GG_MAX_EXTENT_MM 50.0     /* every model is smaller: sets the clip square and tolerances */

static double deg(double degrees) { return degrees * GG_PI / 180.0; }

/* ---------------------------------------------------------------- polyhedra */

/* Inside is dot(n, x) <= d; n is unit length and points out of the solid. */
typedef struct gg_plane {
    vec3 n;
    double d;
} gg_plane;

typedef struct gg_polygon {
    int count;
    vec3 v[GG_MAX_POLY];
} gg_polygon;

typedef struct gg_solid {
    int plane_count;
    gg_plane planes[GG_MAX_PLANES];
    int vertex_count;
    vec3 vertices[GG_MAX_VERTICES];
    int face_count;
    int face_plane[GG_MAX_PLANES];
    int face_first[GG_MAX_PLANES];
    int face_size[GG_MAX_PLANES];
    int face_index_count;
    int face_vertices[GG_MAX_FACE_INDICES];
    vec3 lo, hi;    /* bounding box, mm */
} gg_solid;

static void solid_add_plane(gg_solid *s, vec3 n, double d)
{
    if (s->plane_count >= GG_MAX_PLANES) {
        fprintf(stderr, "gemgen: more than %d facet planes\n", GG_MAX_PLANES);
        exit(1);
    }
    double l = vec3_length(n);
    n = vec3_scale(n, 1.0 / l);
    /* cos(90°) is 6e-17, not 0: snap such crumbs so axis-aligned facets stay exact. */
    n = vec3_make(fabs(n.x) < 1e-15 ? 0.0 : n.x, fabs(n.y) < 1e-15 ? 0.0 : n.y,
                  fabs(n.z) < 1e-15 ? 0.0 : n.z);
    s->planes[s->plane_count++] = (gg_plane){n, d / l};
}

/* The plane through a, b, c, oriented so that `inside` lies behind it. */
static void solid_add_plane_points(gg_solid *s, vec3 a, vec3 b, vec3 c, vec3 inside)
{
    vec3 n = vec3_normalize(vec3_cross(vec3_sub(b, a), vec3_sub(c, a)));
    double d = vec3_dot(n, a);
    if (vec3_dot(n, inside) > d) {
        n = vec3_neg(n);
        d = -d;
    }
    solid_add_plane(s, n, d);
}

/* A square of half-side `half` in the plane, counter-clockwise seen from outside (along +n). */
static void polygon_make_square(gg_polygon *p, gg_plane pl, double half)
{
    vec3 a = fabs(pl.n.y) < 0.9 ? vec3_make(0, 1, 0) : vec3_make(1, 0, 0);
    vec3 u = vec3_normalize(vec3_cross(a, pl.n));
    vec3 v = vec3_cross(pl.n, u); /* u × v = n */
    vec3 c = vec3_scale(pl.n, pl.d);
    static const double su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
    p->count = 4;
    for (int i = 0; i < 4; i++)
        p->v[i] = vec3_madd(vec3_madd(c, u, su[i] * half), v, sv[i] * half);
}

/* Keeps the part of a convex polygon with dot(n, x) <= d + eps; corners within eps of the
 * plane are kept as they are, so a plane through a corner never splits it. */
static void polygon_clip(gg_polygon *p, gg_plane c, double eps)
{
    gg_polygon out = {0};
    for (int i = 0; i < p->count; i++) {
        vec3 a = p->v[i], b = p->v[(i + 1) % p->count];
        double da = vec3_dot(c.n, a) - c.d, db = vec3_dot(c.n, b) - c.d;
        if (da <= eps)
            out.v[out.count++] = a;
        if ((da < -eps && db > eps) || (da > eps && db < -eps))
            out.v[out.count++] = vec3_lerp(a, b, da / (da - db));
    }
    *p = out;
}

static int solid_weld(gg_solid *s, vec3 x, double tol)
{
    for (int i = 0; i < s->vertex_count; i++)
        if (vec3_length(vec3_sub(s->vertices[i], x)) <= tol)
            return i;
    if (s->vertex_count >= GG_MAX_VERTICES) {
        fprintf(stderr, "gemgen: more than %d vertices\n", GG_MAX_VERTICES);
        exit(1);
    }
    s->vertices[s->vertex_count] = x;
    return s->vertex_count++;
}

/* Drops repeated corners (welded together) and corners on the line through their
 * neighbours: a corner of a convex polyhedron is never inside an edge of a face. */
static int face_simplify(const gg_solid *s, int *idx, int count, double tol)
{
    bool changed = true;
    while (changed && count >= 3) {
        changed = false;
        for (int i = 0; i < count && count >= 3; i++) {
            vec3 a = s->vertices[idx[(i + count - 1) % count]], b = s->vertices[idx[i]];
            vec3 c = s->vertices[idx[(i + 1) % count]];
            double base = vec3_length(vec3_sub(c, a));
            vec3 cr = vec3_cross(vec3_sub(b, a), vec3_sub(c, a));
            double off = base > 0 ? vec3_length(cr) / base : 0;
            bool repeated = idx[i] == idx[(i + count - 1) % count];
            if (repeated || off <= tol) {
                memmove(idx + i, idx + i + 1, (size_t)(count - i - 1) * sizeof *idx);
                count--;
                changed = true;
            }
        }
    }
    return count;
}

static double polygon_area(const gg_polygon *p, vec3 n)
{
    vec3 sum = {0, 0, 0};
    for (int i = 0; i < p->count; i++)
        sum = vec3_add(sum, vec3_cross(p->v[i], p->v[(i + 1) % p->count]));
    return 0.5 * vec3_dot(sum, n);
}

static void solid_add_face(gg_solid *s, int plane, const gg_polygon *p, double tol)
{
    int *idx = s->face_vertices + s->face_index_count;
    for (int i = 0; i < p->count; i++)
        idx[i] = solid_weld(s, p->v[i], tol);
    int count = face_simplify(s, idx, p->count, tol);
    if (count < 3)
        return;
    s->face_plane[s->face_count] = plane;
    s->face_first[s->face_count] = s->face_index_count;
    s->face_size[s->face_count] = count;
    s->face_count++;
    s->face_index_count += count;
}

/* Turns the planes into faces; `extent_mm` bounds the solid's size from above. */
static void solid_build(gg_solid *s, double extent_mm)
{
    double eps = 1e-10 * extent_mm, tol = 1e-7 * extent_mm;
    s->vertex_count = s->face_count = s->face_index_count = 0;
    for (int f = 0; f < s->plane_count; f++) {
        gg_polygon p;
        polygon_make_square(&p, s->planes[f], 100.0 * extent_mm);
        for (int g = 0; g < s->plane_count && p.count >= 3; g++)
            if (g != f)
                polygon_clip(&p, s->planes[g], eps);
        if (p.count >= 3 && polygon_area(&p, s->planes[f].n) > tol * extent_mm)
            solid_add_face(s, f, &p, tol);
    }
    s->lo = s->hi = s->vertices[0];
    for (int i = 1; i < s->vertex_count; i++) {
        s->lo = vec3_min(s->lo, s->vertices[i]);
        s->hi = vec3_max(s->hi, s->vertices[i]);
    }
}

/* Every directed edge must appear once, and its reverse once, in another face. */
static bool solid_is_closed(const gg_solid *s)
{
    for (int f = 0; f < s->face_count; f++) {
        const int *a = s->face_vertices + s->face_first[f];
        for (int i = 0; i < s->face_size[f]; i++) {
            int u = a[i], v = a[(i + 1) % s->face_size[f]], forward = 0, reverse = 0;
            for (int g = 0; g < s->face_count; g++) {
                const int *b = s->face_vertices + s->face_first[g];
                for (int j = 0; j < s->face_size[g]; j++) {
                    int p = b[j], q = b[(j + 1) % s->face_size[g]];
                    forward += p == u && q == v;
                    reverse += p == v && q == u;
                }
            }
            if (forward != 1 || reverse != 1)
                return false;
        }
    }
    return true;
}

static double solid_shortest_edge(const gg_solid *s)
{
    double shortest = INFINITY;
    for (int f = 0; f < s->face_count; f++) {
        const int *a = s->face_vertices + s->face_first[f];
        for (int i = 0; i < s->face_size[f]; i++) {
            vec3 u = s->vertices[a[i]], v = s->vertices[a[(i + 1) % s->face_size[f]]];
            shortest = fmin(shortest, vec3_length(vec3_sub(u, v)));
        }
    }
    return shortest;
}

/* ------------------------------------------------------------ brilliant cut */

/* Round (x_scale 1) or oval brilliant. Table and star/lower-half lengths follow the GIA
 * definitions: table across corners as a fraction of the diameter; star length as the
 * fraction of the distance from table edge to girdle; lower-half length as the fraction
 * of the distance from girdle to centre. Knife-edge girdle at y = 0, pointed culet. */
typedef struct gg_brilliant_desc {
    double diameter_mm, table, crown_deg, pavilion_deg, star, lower_half, x_scale;
} gg_brilliant_desc;

static vec3 at_azimuth(double radius, double azimuth, double y, double x_scale)
{
    return vec3_make(x_scale * radius * cos(azimuth), y, radius * sin(azimuth));
}

/* Corners of the brilliant: T table, S star tips, G girdle under the kites, H girdle between
 * them, L lower-half tips, C culet. The star and lower-half tips are placed on the ridge
 * where two neighbouring kites (or pavilion mains) meet, so every facet is a plane. */
typedef struct gg_brilliant_corners {
    vec3 t[8], s[8], g[8], h[8], l[8], c;
} gg_brilliant_corners;

static void brilliant_corners(const gg_brilliant_desc *b, gg_brilliant_corners *k)
{
    double r = 0.5 * b->diameter_mm, tc = tan(deg(b->crown_deg)), tp = tan(deg(b->pavilion_deg));
    double half = cos(GG_PI / 8), rt = b->table * r, crown = (r - rt) * tc;
    double rs = rt * half + b->star * (r - rt * half), rl = r * (1.0 - b->lower_half);
    for (int i = 0; i < 8; i++) {
        double phi = i * GG_PI / 4, psi = phi + GG_PI / 8;
        k->t[i] = at_azimuth(rt, phi, crown, b->x_scale);
        k->g[i] = at_azimuth(r, phi, 0.0, b->x_scale);
        k->h[i] = at_azimuth(r, psi, 0.0, b->x_scale);
        k->s[i] = at_azimuth(rs, psi, (r - rs * half) * tc, b->x_scale);
        k->l[i] = at_azimuth(rl, psi, (rl * half - r) * tp, b->x_scale);
    }
    k->c = vec3_make(0, -r * tp, 0);
}

/* 57 facets: table 1, star 8, kite 8, upper girdle 16, pavilion main 8, lower girdle 16. */
static void brilliant_planes(gg_solid *s, const gg_brilliant_desc *b)
{
    gg_brilliant_corners k;
    brilliant_corners(b, &k);
    vec3 in = vec3_make(0, 0, 0);
    solid_add_plane(s, vec3_make(0, 1, 0), k.t[0].y);
    for (int i = 0; i < 8; i++) {
        int j = (i + 1) % 8;
        solid_add_plane_points(s, k.t[i], k.t[j], k.s[i], in);  /* star */
        solid_add_plane_points(s, k.t[i], k.g[i], k.s[i], in);  /* kite */
        solid_add_plane_points(s, k.s[i], k.g[i], k.h[i], in);  /* upper girdle */
        solid_add_plane_points(s, k.s[i], k.h[i], k.g[j], in);
        solid_add_plane_points(s, k.c, k.g[i], k.l[i], in);     /* pavilion main */
        solid_add_plane_points(s, k.l[i], k.g[i], k.h[i], in);  /* lower girdle */
        solid_add_plane_points(s, k.l[i], k.h[i], k.g[j], in);
    }
}

/* Tolkowsky-like proportions. */
static void build_brilliant(gg_solid *s)
{
    gg_brilliant_desc b = {.diameter_mm = 6.5, .table = 0.55, .crown_deg = 34.5,
                           .pavilion_deg = 40.75, .star = 0.5, .lower_half = 0.775, .x_scale = 1};
    brilliant_planes(s, &b);
}

/* The round pattern stretched along x: 8.1 × 6.0 mm. */
static void build_oval(gg_solid *s)
{
    gg_brilliant_desc b = {.diameter_mm = 6.0, .table = 0.55, .crown_deg = 34.5,
                           .pavilion_deg = 40.75, .star = 0.5, .lower_half = 0.775, .x_scale = 1.35};
    brilliant_planes(s, &b);
}

/* ----------------------------------------------------- step and chevron cuts */

/* A ring of facets, one per outline edge (or two, at azimuth ±spread from the edge's
 * normal, for chevrons). On each edge's centre line a ring starts as far inside the outline
 * as the widths of the rings before it add up to, on the surface of the ring before it. */
typedef struct gg_ring {
    double tilt_deg, spread_deg, width_mm; /* width: inset of the next ring minus this one's */
} gg_ring;

/* A convex outline: edges with outward normals at `azimuth` (degrees, in x–z) and their
 * distances from the centre. */
typedef struct gg_outline {
    int edge_count;
    double azimuth_deg[8], dist_mm[8];
    double girdle_mm; /* vertical girdle band from y = 0 to y = girdle_mm */
} gg_outline;

static vec3 facet_normal(double azimuth, double tilt, double up)
{
    return vec3_make(sin(tilt) * cos(azimuth), up * cos(tilt), sin(tilt) * sin(azimuth));
}

/* Adds the rings on one side (up = +1 crown, −1 pavilion) from the girdle line at height y0
 * and returns the height where the last ring ends. Moving w inwards on a ring's centre line
 * changes the height by w tan(tilt) cos(spread), the same on every edge, so the rings meet
 * in horizontal steps. */
static double add_rings(gg_solid *s, const gg_outline *o, const gg_ring *rings, int ring_count,
                        double up, double y0)
{
    double inset = 0.0, y = y0;
    for (int r = 0; r < ring_count; r++) {
        double tilt = deg(rings[r].tilt_deg), spread = deg(rings[r].spread_deg);
        for (int e = 0; e < o->edge_count; e++) {
            double az = deg(o->azimuth_deg[e]), c = o->dist_mm[e] - inset;
            vec3 start = vec3_make(c * cos(az), y, c * sin(az));
            for (int side = spread > 0 ? -1 : 1; side <= 1; side += 2) {
                vec3 n = facet_normal(az + side * spread, tilt, up);
                solid_add_plane(s, n, vec3_dot(n, start));
            }
        }
        y += up * rings[r].width_mm * tan(tilt) * cos(spread);
        inset += rings[r].width_mm;
    }
    return y;
}

static void add_girdle(gg_solid *s, const gg_outline *o)
{
    for (int e = 0; e < o->edge_count; e++)
        solid_add_plane(s, facet_normal(deg(o->azimuth_deg[e]), GG_PI / 2, 0), o->dist_mm[e]);
}

/* A cut on an outline: vertical girdle, crown rings up to the table, pavilion rings. */
static void outline_cut_planes(gg_solid *s, const gg_outline *o, const gg_ring *crown,
                               int crown_count, const gg_ring *pavilion, int pavilion_count)
{
    add_girdle(s, o);
    double table = add_rings(s, o, crown, crown_count, 1.0, o->girdle_mm);
    solid_add_plane(s, vec3_make(0, 1, 0), table);
    add_rings(s, o, pavilion, pavilion_count, -1.0, 0.0);
}

/* Princess: 5.5 mm square; two crown steps; a chevron pavilion: a main ring along the
 * girdle, then two rings of mirrored pairs whose steps form V shapes, each flatter and
 * spread wider than the one before; the inner pairs meet in the culet. The spreads are small
 * enough that no pair reaches above the girdle at the corners. */
static void build_princess(gg_solid *s)
{
    gg_outline o = {.edge_count = 4, .azimuth_deg = {0, 90, 180, 270},
                    .dist_mm = {2.75, 2.75, 2.75, 2.75}, .girdle_mm = 0.12};
    static const gg_ring crown[] = {{38, 0, 0.55}, {26, 0, 0.45}};
    static const gg_ring pavilion[] = {{50, 0, 1.0}, {40, 8, 0.9}, {34, 16, 0}};
    outline_cut_planes(s, &o, crown, 2, pavilion, 3);
}

/* Emerald: 7 × 5 mm rectangle with 1 mm corner cuts, three crown and three pavilion steps;
 * the last pavilion step closes in a keel. */
static void build_emerald(gg_solid *s)
{
    double corner = (3.5 + 2.5 - 1.0) / sqrt(2.0);
    gg_outline o = {.edge_count = 8, .azimuth_deg = {0, 45, 90, 135, 180, 225, 270, 315},
                    .dist_mm = {3.5, corner, 2.5, corner, 3.5, corner, 2.5, corner},
                    .girdle_mm = 0.12};
    static const gg_ring crown[] = {{45, 0, 0.3}, {35, 0, 0.3}, {25, 0, 0.3}};
    static const gg_ring pavilion[] = {{55, 0, 0.6}, {45, 0, 0.7}, {35, 0, 0}};
    outline_cut_planes(s, &o, crown, 3, pavilion, 3);
}

/* ------------------------------------------------------------ simple solids */

static void add_box(gg_solid *s, double x_mm, double y_mm, double z_mm)
{
    solid_add_plane(s, vec3_make(1, 0, 0), 0.5 * x_mm);
    solid_add_plane(s, vec3_make(-1, 0, 0), 0.5 * x_mm);
    solid_add_plane(s, vec3_make(0, 1, 0), y_mm);
    solid_add_plane(s, vec3_make(0, -1, 0), 0.0);
    solid_add_plane(s, vec3_make(0, 0, 1), 0.5 * z_mm);
    solid_add_plane(s, vec3_make(0, 0, -1), 0.5 * z_mm);
}

static void build_slab(gg_solid *s) { add_box(s, 20, 2, 20); }
static void build_cube(gg_solid *s) { add_box(s, 10, 10, 10); }

/* 60° prism, side 10 mm, length 20 mm along z, on one rectangular face, apex edge up. */
static void build_prism(gg_solid *s)
{
    double side = 10.0, apothem = side * sqrt(3.0) / 6.0; /* inradius of the triangle */
    vec3 centre = vec3_make(0, apothem, 0);
    for (int i = 0; i < 3; i++) {
        vec3 n = facet_normal(deg(-90.0 + 120.0 * i), GG_PI / 2, 0);
        n = vec3_make(n.x, n.z, 0); /* the triangle lies in x–y */
        solid_add_plane(s, n, vec3_dot(n, centre) + apothem);
    }
    solid_add_plane(s, vec3_make(0, 0, 1), 10.0);
    solid_add_plane(s, vec3_make(0, 0, -1), 10.0);
}

/* Regular octahedron, edge 10 mm, standing on a vertex: |x| + |y| + |z| <= a, a = edge / √2. */
static void build_octahedron(gg_solid *s)
{
    double a = 10.0 / sqrt(2.0);
    for (int i = 0; i < 8; i++) {
        vec3 n = vec3_make(i & 1 ? -1 : 1, i & 2 ? -1 : 1, i & 4 ? -1 : 1);
        solid_add_plane(s, n, a);
    }
}

/* ------------------------------------------------------------------ models */

typedef struct gg_material {
    const char *name;
    double ior, dispersion; /* KHR_materials_ior, KHR_materials_dispersion (20 / V_d) */
} gg_material;

static const gg_material gg_diamond = {"diamond", 2.42, 0.36};
static const gg_material gg_bk7 = {"N-BK7", 1.5168, 20.0 / 64.17};
static const gg_material gg_sapphire = {"sapphire", 1.77, 0.28};
static const gg_material gg_beryl = {"beryl", 1.58, 0.3};
static const gg_material gg_glass = {"glass", 1.5, 0.0};

typedef struct gg_model {
    const char *name; /* file stem and node name */
    void (*build)(gg_solid *s);
    const gg_material *material;
    int expected_faces;
    bool glb; /* also write NAME.glb */
} gg_model;

static const gg_model gg_models[] = {
    {"brilliant", build_brilliant, &gg_diamond, 57, true},
    {"oval", build_oval, &gg_diamond, 57, false},
    {"princess", build_princess, &gg_diamond, 33, false},
    {"emerald", build_emerald, &gg_beryl, 57, false},
    {"prism", build_prism, &gg_bk7, 5, false},
    {"slab", build_slab, &gg_bk7, 6, false},
    {"cube", build_cube, &gg_glass, 6, false},
    {"octahedron", build_octahedron, &gg_sapphire, 8, false},
};

/* ------------------------------------------------------------- byte output */

typedef struct gg_bytes {
    unsigned char *data;
    size_t length, capacity;
} gg_bytes;

static void bytes_append(gg_bytes *b, const void *src, size_t size)
{
    if (size > b->capacity - b->length) {
        size_t cap = b->capacity ? b->capacity : 4096;
        while (size > cap - b->length)
            cap *= 2;
        unsigned char *p = realloc(b->data, cap);
        if (!p) {
            fprintf(stderr, "gemgen: out of memory\n");
            exit(1);
        }
        b->data = p;
        b->capacity = cap;
    }
    memcpy(b->data + b->length, src, size);
    b->length += size;
}

/* glTF binary data is little-endian whatever the host. */
static void bytes_put_u32(gg_bytes *b, uint32_t v)
{
    unsigned char le[4] = {(unsigned char)v, (unsigned char)(v >> 8), (unsigned char)(v >> 16),
                           (unsigned char)(v >> 24)};
    bytes_append(b, le, 4);
}

static void bytes_put_f32(gg_bytes *b, float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    bytes_put_u32(b, u);
}

static void text_printf(gg_bytes *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void text_printf(gg_bytes *t, const char *fmt, ...)
{
    char line[1024];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= sizeof line) {
        fprintf(stderr, "gemgen: JSON fragment too long\n");
        exit(1);
    }
    bytes_append(t, line, (size_t)n);
}

static void text_base64(gg_bytes *t, const gg_bytes *bin)
{
    static const char abc[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    for (size_t i = 0; i < bin->length; i += 3) {
        size_t left = bin->length - i;
        uint32_t v = (uint32_t)bin->data[i] << 16;
        if (left > 1)
            v |= (uint32_t)bin->data[i + 1] << 8;
        if (left > 2)
            v |= bin->data[i + 2];
        char q[4] = {abc[(v >> 18) & 63], abc[(v >> 12) & 63], left > 1 ? abc[(v >> 6) & 63] : '=',
                     left > 2 ? abc[v & 63] : '='};
        bytes_append(t, q, 4);
    }
}

/* ---------------------------------------------------------------- meshes */

/* Where one triangle mesh lies in the buffer: positions, normals, then uint32 indices. */
typedef struct gg_mesh {
    size_t offset[3], size_bytes[3];
    int vertex_count, index_count;
    float lo[3], hi[3];
} gg_mesh;

static void mesh_begin(gg_mesh *m, const gg_bytes *bin, int part)
{
    m->offset[part] = bin->length;
}

static void mesh_end(gg_mesh *m, const gg_bytes *bin, int part)
{
    m->size_bytes[part] = bin->length - m->offset[part];
}

static void mesh_put_position(gg_mesh *m, gg_bytes *bin, vec3 p_mm)
{
    float f[3] = {(float)(p_mm.x * GG_METRES_PER_MM), (float)(p_mm.y * GG_METRES_PER_MM),
                  (float)(p_mm.z * GG_METRES_PER_MM)};
    for (int i = 0; i < 3; i++) {
        bytes_put_f32(bin, f[i]);
        m->lo[i] = m->vertex_count ? fminf(m->lo[i], f[i]) : f[i];
        m->hi[i] = m->vertex_count ? fmaxf(m->hi[i], f[i]) : f[i];
    }
    m->vertex_count++;
}

/* Every face gets its own corners (flat normals), fanned into counter-clockwise triangles. */
static void mesh_put_solid(gg_mesh *m, gg_bytes *bin, const gg_solid *s, double y_shift_mm)
{
    vec3 shift = vec3_make(0, y_shift_mm, 0);
    *m = (gg_mesh){0};
    mesh_begin(m, bin, 0);
    for (int i = 0; i < s->face_index_count; i++)
        mesh_put_position(m, bin, vec3_add(s->vertices[s->face_vertices[i]], shift));
    mesh_end(m, bin, 0);
    mesh_begin(m, bin, 1);
    for (int f = 0; f < s->face_count; f++)
        for (int i = 0; i < s->face_size[f]; i++) {
            vec3 n = s->planes[s->face_plane[f]].n;
            bytes_put_f32(bin, (float)n.x);
            bytes_put_f32(bin, (float)n.y);
            bytes_put_f32(bin, (float)n.z);
        }
    mesh_end(m, bin, 1);
    mesh_begin(m, bin, 2);
    for (int f = 0; f < s->face_count; f++)
        for (int i = 1; i + 1 < s->face_size[f]; i++) {
            bytes_put_u32(bin, (uint32_t)s->face_first[f]);
            bytes_put_u32(bin, (uint32_t)(s->face_first[f] + i));
            bytes_put_u32(bin, (uint32_t)(s->face_first[f] + i + 1));
            m->index_count += 3;
        }
    mesh_end(m, bin, 2);
}

/* The receiver: a horizontal square facing +Y, centred under the solid. */
static void mesh_put_receiver(gg_mesh *m, gg_bytes *bin, double y_mm, double half_mm)
{
    static const double corner[4][2] = {{-1, -1}, {-1, 1}, {1, 1}, {1, -1}}; /* CCW from +Y */
    static const uint32_t tri[6] = {0, 1, 2, 0, 2, 3};
    *m = (gg_mesh){0};
    mesh_begin(m, bin, 0);
    for (int i = 0; i < 4; i++)
        mesh_put_position(m, bin, vec3_make(corner[i][0] * half_mm, y_mm, corner[i][1] * half_mm));
    mesh_end(m, bin, 0);
    mesh_begin(m, bin, 1);
    for (int i = 0; i < 4; i++) {
        bytes_put_f32(bin, 0.0f);
        bytes_put_f32(bin, 1.0f);
        bytes_put_f32(bin, 0.0f);
    }
    mesh_end(m, bin, 1);
    mesh_begin(m, bin, 2);
    for (int i = 0; i < 6; i++)
        bytes_put_u32(bin, tri[i]);
    m->index_count = 6;
    mesh_end(m, bin, 2);
}

/* ----------------------------------------------------------------- scenes */

typedef struct gg_scene {
    const gg_model *model;
    gg_solid *solid;
    gg_bytes bin;
    gg_mesh gem, receiver;
    double size_m;               /* largest extent of the bounding box */
    double thickness_m;          /* KHR_materials_volume thicknessFactor: smallest extent */
    double sun_rotation[4];      /* x, y, z, w */
    double camera_rotation[4];
    double camera_translation[3];
} gg_scene;

/* The unit quaternion (x, y, z, w) of the rotation whose matrix has columns x, y, z
 * (Shepperd's method: divide by the largest of the four candidates). */
static void quat_from_basis(vec3 x, vec3 y, vec3 z, double q[4])
{
    double m[3][3] = {{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}};
    double t = m[0][0] + m[1][1] + m[2][2];
    if (t > 0) {
        double s = 2.0 * sqrt(t + 1.0);
        q[0] = (m[2][1] - m[1][2]) / s, q[1] = (m[0][2] - m[2][0]) / s;
        q[2] = (m[1][0] - m[0][1]) / s, q[3] = 0.25 * s;
    } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
        double s = 2.0 * sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]);
        q[0] = 0.25 * s, q[1] = (m[0][1] + m[1][0]) / s;
        q[2] = (m[0][2] + m[2][0]) / s, q[3] = (m[2][1] - m[1][2]) / s;
    } else if (m[1][1] > m[2][2]) {
        double s = 2.0 * sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]);
        q[0] = (m[0][1] + m[1][0]) / s, q[1] = 0.25 * s;
        q[2] = (m[1][2] + m[2][1]) / s, q[3] = (m[0][2] - m[2][0]) / s;
    } else {
        double s = 2.0 * sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]);
        q[0] = (m[0][2] + m[2][0]) / s, q[1] = (m[1][2] + m[2][1]) / s;
        q[2] = 0.25 * s, q[3] = (m[1][0] - m[0][1]) / s;
    }
}

/* A rotation taking the local −Z (where glTF lights and cameras point) to `forward`, with
 * local +Y as close to world +Y as it can be. `forward` must not be vertical. */
static void quat_look(vec3 forward, double q[4])
{
    vec3 z = vec3_normalize(vec3_neg(forward));
    vec3 x = vec3_normalize(vec3_cross(vec3_make(0, 1, 0), z));
    quat_from_basis(x, vec3_cross(z, x), z, q);
}

static void scene_place(gg_scene *sc)
{
    /* Sunlight travels down at 30° from the vertical, towards +x. */
    quat_look(vec3_make(sin(deg(30)), -cos(deg(30)), 0), sc->sun_rotation);
    /* The camera looks from +z, 50° above the horizon, at the gem's foot. */
    double dist_m = 4.0 * fmax(10.0 * GG_METRES_PER_MM, sc->size_m);
    vec3 eye = vec3_scale(vec3_make(0, sin(deg(50)), cos(deg(50))), dist_m);
    quat_look(vec3_neg(eye), sc->camera_rotation);
    sc->camera_translation[0] = eye.x;
    sc->camera_translation[1] = eye.y;
    sc->camera_translation[2] = eye.z;
}

static void json_header(gg_bytes *t, const gg_scene *sc)
{
    text_printf(t, "{\n  \"asset\": {\"version\": \"2.0\", \"generator\": \"caustics gemgen\"},\n");
    text_printf(t, "  \"extensionsUsed\": [\"KHR_lights_punctual\", \"KHR_materials_ior\", "
                   "\"KHR_materials_transmission\", \"KHR_materials_volume\"%s],\n",
                sc->model->material->dispersion > 0 ? ", \"KHR_materials_dispersion\"" : "");
    text_printf(t, "  \"extensions\": {\"KHR_lights_punctual\": {\"lights\": [{\"name\": \"sun\", "
                   "\"type\": \"directional\", \"color\": [1, 1, 1], \"intensity\": 1}]}},\n");
    text_printf(t, "  \"scene\": 0,\n  \"scenes\": [{\"name\": \"%s\", \"nodes\": [0, 1, 2, 3]}],\n",
                sc->model->name);
}

static void json_nodes(gg_bytes *t, const gg_scene *sc)
{
    const double *q = sc->sun_rotation, *c = sc->camera_rotation, *p = sc->camera_translation;
    text_printf(t, "  \"nodes\": [\n    {\"name\": \"%s\", \"mesh\": 0},\n", sc->model->name);
    text_printf(t, "    {\"name\": \"receiver\", \"mesh\": 1, "
                   "\"extras\": {\"caustics_receiver\": true}},\n");
    text_printf(t, "    {\"name\": \"sun\", \"rotation\": [%.17g, %.17g, %.17g, %.17g], "
                   "\"extensions\": {\"KHR_lights_punctual\": {\"light\": 0}}},\n",
                q[0], q[1], q[2], q[3]);
    text_printf(t, "    {\"name\": \"camera\", \"camera\": 0, \"translation\": [%.17g, %.17g, %.17g], "
                   "\"rotation\": [%.17g, %.17g, %.17g, %.17g]}\n  ],\n",
                p[0], p[1], p[2], c[0], c[1], c[2], c[3]);
    text_printf(t, "  \"cameras\": [{\"name\": \"camera\", \"type\": \"perspective\", "
                   "\"perspective\": {\"yfov\": 0.6, \"znear\": 0.001, \"zfar\": 10}}],\n");
}

static void json_materials(gg_bytes *t, const gg_scene *sc)
{
    const gg_material *m = sc->model->material;
    text_printf(t, "  \"meshes\": [\n    {\"name\": \"%s\", \"primitives\": [{\"attributes\": "
                   "{\"POSITION\": 0, \"NORMAL\": 1}, \"indices\": 2, \"material\": 0, \"mode\": 4}]},\n",
                sc->model->name);
    text_printf(t, "    {\"name\": \"receiver\", \"primitives\": [{\"attributes\": "
                   "{\"POSITION\": 3, \"NORMAL\": 4}, \"indices\": 5, \"material\": 1, \"mode\": 4}]}\n  ],\n");
    text_printf(t, "  \"materials\": [\n    {\"name\": \"%s\", \"pbrMetallicRoughness\": "
                   "{\"baseColorFactor\": [1, 1, 1, 1], \"metallicFactor\": 0, \"roughnessFactor\": 0},\n",
                m->name);
    text_printf(t, "     \"extensions\": {\"KHR_materials_ior\": {\"ior\": %.15g}, ", m->ior);
    if (m->dispersion > 0)
        text_printf(t, "\"KHR_materials_dispersion\": {\"dispersion\": %.15g}, ", m->dispersion);
    text_printf(t, "\"KHR_materials_transmission\": {\"transmissionFactor\": 1}, "
                   "\"KHR_materials_volume\": {\"thicknessFactor\": %.9g}}},\n",
                sc->thickness_m);
    text_printf(t, "    {\"name\": \"receiver\", \"pbrMetallicRoughness\": {\"baseColorFactor\": "
                   "[0.8, 0.8, 0.8, 1], \"metallicFactor\": 0, \"roughnessFactor\": 1}}\n  ],\n");
}

static void json_views(gg_bytes *t, const gg_mesh *meshes[2])
{
    static const int target[3] = {34962, 34962, 34963}; /* ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER */
    text_printf(t, "  \"bufferViews\": [\n");
    for (int k = 0; k < 6; k++) {
        const gg_mesh *m = meshes[k / 3];
        text_printf(t, "    {\"buffer\": 0, \"byteOffset\": %zu, \"byteLength\": %zu, \"target\": %d}%s\n",
                    m->offset[k % 3], m->size_bytes[k % 3], target[k % 3], k < 5 ? "," : "");
    }
    text_printf(t, "  ],\n");
}

static void json_accessors(gg_bytes *t, const gg_mesh *meshes[2])
{
    text_printf(t, "  \"accessors\": [\n");
    for (int k = 0; k < 2; k++) {
        const gg_mesh *m = meshes[k];
        int v = 3 * k;
        text_printf(t, "    {\"bufferView\": %d, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC3\", "
                       "\"min\": [%.9g, %.9g, %.9g], \"max\": [%.9g, %.9g, %.9g]},\n",
                    v, m->vertex_count, m->lo[0], m->lo[1], m->lo[2], m->hi[0], m->hi[1], m->hi[2]);
        text_printf(t, "    {\"bufferView\": %d, \"componentType\": 5126, \"count\": %d, \"type\": \"VEC3\"},\n",
                    v + 1, m->vertex_count);
        text_printf(t, "    {\"bufferView\": %d, \"componentType\": 5125, \"count\": %d, \"type\": \"SCALAR\"}%s\n",
                    v + 2, m->index_count, k == 0 ? "," : "");
    }
    text_printf(t, "  ],\n");
}

/* The whole JSON document; the buffer is a base64 data URI unless `embed` is false (GLB). */
static void json_document(gg_bytes *t, const gg_scene *sc, bool embed)
{
    const gg_mesh *meshes[2] = {&sc->gem, &sc->receiver};
    json_header(t, sc);
    json_nodes(t, sc);
    json_materials(t, sc);
    json_views(t, meshes);
    json_accessors(t, meshes);
    text_printf(t, "  \"buffers\": [{\"byteLength\": %zu", sc->bin.length);
    if (embed) {
        text_printf(t, ", \"uri\": \"data:application/octet-stream;base64,");
        text_base64(t, &sc->bin);
        text_printf(t, "\"");
    }
    text_printf(t, "}]\n}\n");
}

/* ----------------------------------------------------------------- files */

static cx_status write_file(const char *path, const gg_bytes *parts[], int part_count, cx_diag *d)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return diag_fail(d, CX_RUNTIME, "%s: %s", path, strerror(errno));
    bool ok = true;
    for (int i = 0; i < part_count; i++)
        ok = ok && fwrite(parts[i]->data, 1, parts[i]->length, f) == parts[i]->length;
    ok = fclose(f) == 0 && ok;
    return ok ? CX_OK : diag_fail(d, CX_RUNTIME, "%s: write failed", path);
}

static cx_status write_gltf(const char *path, const gg_scene *sc, cx_diag *d)
{
    gg_bytes json = {0};
    json_document(&json, sc, true);
    const gg_bytes *parts[1] = {&json};
    cx_status st = write_file(path, parts, 1, d);
    free(json.data);
    return st;
}

/* GLB: 12-byte header, a JSON chunk padded with spaces, a BIN chunk padded with zeros,
 * every chunk a multiple of 4 bytes (glTF 2.0 §4.4). */
static cx_status write_glb(const char *path, const gg_scene *sc, cx_diag *d)
{
    gg_bytes json = {0}, head = {0}, bin_head = {0}, bin = {0};
    json_document(&json, sc, false);
    while (json.length % 4)
        bytes_append(&json, " ", 1);
    bytes_append(&bin, sc->bin.data, sc->bin.length);
    while (bin.length % 4)
        bytes_append(&bin, "", 1);
    bytes_put_u32(&head, 0x46546C67u); /* "glTF" */
    bytes_put_u32(&head, 2);
    bytes_put_u32(&head, (uint32_t)(12 + 8 + json.length + 8 + bin.length));
    bytes_put_u32(&head, (uint32_t)json.length);
    bytes_put_u32(&head, 0x4E4F534Au); /* "JSON" */
    bytes_put_u32(&bin_head, (uint32_t)bin.length);
    bytes_put_u32(&bin_head, 0x004E4942u); /* "BIN\0" */
    const gg_bytes *parts[4] = {&head, &json, &bin_head, &bin};
    cx_status st = write_file(path, parts, 4, d);
    free(json.data), free(head.data), free(bin_head.data), free(bin.data);
    return st;
}

/* Builds one model's solid and checks it against its design before anything is written. */
static cx_status model_build(const gg_model *m, gg_solid *s, cx_diag *d)
{
    *s = (gg_solid){0};
    m->build(s);
    solid_build(s, GG_MAX_EXTENT_MM);
    if (s->face_count != s->plane_count)
        return diag_fail(d, CX_RUNTIME, "%s: %d of %d facet planes form faces", m->name,
                         s->face_count, s->plane_count);
    if (s->face_count != m->expected_faces)
        return diag_fail(d, CX_RUNTIME, "%s: %d faces, the design has %d", m->name, s->face_count,
                         m->expected_faces);
    if (!solid_is_closed(s))
        return diag_fail(d, CX_RUNTIME, "%s: the faces do not close up", m->name);
    /* Slivers mean two corners of the design nearly coincide: a design error. */
    if (solid_shortest_edge(s) < GG_MIN_EDGE_MM)
        return diag_fail(d, CX_RUNTIME, "%s: an edge of %.3g mm (< %g mm)", m->name,
                         solid_shortest_edge(s), GG_MIN_EDGE_MM);
    return CX_OK;
}

static cx_status model_write(const gg_model *m, const char *dir, cx_diag *d)
{
    gg_solid *s = calloc(1, sizeof *s);
    if (!s)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    gg_scene sc = {.model = m, .solid = s};
    cx_status st = model_build(m, s, d);
    if (st == CX_OK) {
        mesh_put_solid(&sc.gem, &sc.bin, s, -s->lo.y);
        mesh_put_receiver(&sc.receiver, &sc.bin, -GG_RECEIVER_DROP_MM, 0.5 * GG_RECEIVER_SIDE_MM);
        vec3 ext = vec3_sub(s->hi, s->lo);
        sc.size_m = fmax(ext.x, fmax(ext.y, ext.z)) * GG_METRES_PER_MM;
        sc.thickness_m = fmin(ext.x, fmin(ext.y, ext.z)) * GG_METRES_PER_MM;
        scene_place(&sc);
        char path[4096];
        snprintf(path, sizeof path, "%s/%s.gltf", dir, m->name);
        st = write_gltf(path, &sc, d);
        if (st == CX_OK && m->glb) {
            snprintf(path, sizeof path, "%s/%s.glb", dir, m->name);
            st = write_glb(path, &sc, d);
        }
        if (st == CX_OK)
            printf("%-11s %3d faces %4d vertices %4d triangles  shortest edge %.3f mm  %s\n",
                   m->name, s->face_count, s->vertex_count, sc.gem.index_count / 3,
                   solid_shortest_edge(s), m->material->name);
    }
    free(sc.bin.data);
    free(s);
    return st;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: gemgen OUTDIR\n"
               "Writes the glTF 2.0 models (brilliant.gltf and .glb, oval, princess, emerald,\n"
               "prism, slab, cube, octahedron) into OUTDIR and prints each one's face count.\n");
}

int main(int argc, char **argv)
{
    if (argc == 2 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        usage(stdout);
        return 0;
    }
    if (argc != 2 || argv[1][0] == '-') {
        usage(stderr);
        return CX_INPUT;
    }
    cx_diag d = {0};
    if (mkdir(argv[1], 0777) != 0 && errno != EEXIST) {
        diag_fail(&d, CX_RUNTIME, "%s: %s", argv[1], strerror(errno));
        diag_print(&d);
        return d.status;
    }
    for (size_t i = 0; i < sizeof gg_models / sizeof gg_models[0]; i++)
        if (model_write(&gg_models[i], argv[1], &d) != CX_OK) {
            diag_print(&d);
            return d.status;
        }
    return 0;
}
