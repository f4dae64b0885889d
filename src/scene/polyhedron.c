/* Polyhedron build: triangle soup → welded, merged, checked polygon faces.
 *
 * Exporters split meshes per face and write floats, so positions are welded with a tolerance
 * relative to the object's size, coplanar neighbouring triangles are merged into one polygon
 * face (a brilliant's table is one face), and closedness / convexity are checked on the
 * result. Tolerances are relative so the same gem at 1e-4 m and 1e4 m builds the same faces. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene.h"

/* Welding distance and coplanarity, relative to the bounding-box diagonal. Float exports carry
 * ~6e-8 relative rounding; facets of real cuts differ by degrees. */
#define WELD_REL 1e-6
#define PLANE_DIST_REL 2e-6
#define PLANE_COS_MIN (1.0 - 2e-6)
#define CONVEX_REL 1e-5

typedef struct edge_use {
    int64_t key; /* min(a,b) · V + max(a,b) */
    int tri, a, b;
} edge_use;

static int find_root(int *parent, int i)
{
    while (parent[i] != i) {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    return i;
}

static void join(int *parent, int a, int b)
{
    a = find_root(parent, a);
    b = find_root(parent, b);
    if (a != b)
        parent[a < b ? b : a] = a < b ? a : b;
}

/* ---- welding: a hash grid with cells of twice the tolerance ----------------------------- */

static uint64_t cell_hash(int64_t x, int64_t y, int64_t z)
{
    uint64_t h = (uint64_t)x * 0x9E3779B97F4A7C15ull ^ (uint64_t)y * 0xC2B2AE3D27D4EB4Full ^
                 (uint64_t)z * 0x165667B19E3779F9ull;
    return h ^ (h >> 29);
}

/* weld[i] = representative of position i; returns the number of representatives or −1 on OOM. */
static int weld_positions(const vec3 *p, int n, vec3 origin, double tol, int *weld)
{
    size_t cap = 1;
    while (cap < (size_t)n * 2)
        cap <<= 1;
    int *table = malloc(cap * sizeof *table);
    if (!table)
        return -1;
    memset(table, 0xff, cap * sizeof *table);
    double inv = 1.0 / (2.0 * tol);
    int reps = 0;
    for (int i = 0; i < n; i++) {
        vec3 q = vec3_scale(vec3_sub(p[i], origin), inv);
        int64_t cx = (int64_t)floor(q.x), cy = (int64_t)floor(q.y), cz = (int64_t)floor(q.z);
        weld[i] = -1;
        for (int dz = -1; dz <= 1 && weld[i] < 0; dz++)
            for (int dy = -1; dy <= 1 && weld[i] < 0; dy++)
                for (int dx = -1; dx <= 1 && weld[i] < 0; dx++) {
                    uint64_t h = cell_hash(cx + dx, cy + dy, cz + dz) & (cap - 1);
                    for (; table[h] >= 0; h = (h + 1) & (cap - 1)) {
                        vec3 r = p[table[h]];
                        if (vec3_length(vec3_sub(r, p[i])) <= tol) {
                            weld[i] = table[h];
                            break;
                        }
                    }
                }
        if (weld[i] < 0) {
            weld[i] = i;
            uint64_t h = cell_hash(cx, cy, cz) & (cap - 1);
            while (table[h] >= 0)
                h = (h + 1) & (cap - 1);
            table[h] = i;
            reps++;
        }
    }
    free(table);
    return reps;
}

static int compare_edge(const void *pa, const void *pb)
{
    const edge_use *a = pa, *b = pb;
    return a->key < b->key ? -1 : a->key > b->key ? 1 : a->tri - b->tri;
}

typedef struct build {
    const vec3 *pos;
    int tri_count;
    int *tri;        /* welded vertex indices, 3 per kept triangle */
    vec3 *normal;    /* unit normal per triangle */
    double *offset;  /* plane offset per triangle */
    double size;
    edge_use *edges; /* 3 per triangle, sorted by key */
    int *group;      /* union-find over triangles: faces */
    bool closed;
} build;

/* Triangles whose welded corners coincide or whose area vanishes carry no surface. */
static int keep_triangles(build *b, const int *indices, int triangle_count, const int *weld)
{
    int kept = 0;
    for (int t = 0; t < triangle_count; t++) {
        int v0 = weld[indices[3 * t]], v1 = weld[indices[3 * t + 1]], v2 = weld[indices[3 * t + 2]];
        if (v0 == v1 || v1 == v2 || v0 == v2)
            continue;
        vec3 n = vec3_cross(vec3_sub(b->pos[v1], b->pos[v0]), vec3_sub(b->pos[v2], b->pos[v0]));
        double len = vec3_length(n);
        if (!(len > 1e-14 * b->size * b->size))
            continue;
        b->tri[3 * kept] = v0;
        b->tri[3 * kept + 1] = v1;
        b->tri[3 * kept + 2] = v2;
        b->normal[kept] = vec3_scale(n, 1.0 / len);
        b->offset[kept] = vec3_dot(b->normal[kept], b->pos[v0]);
        kept++;
    }
    return kept;
}

/* Triangle t1's corners lie on triangle t0's plane and their normals agree. */
static bool coplanar(const build *b, int t0, int t1)
{
    double dist = 0.0;
    for (int k = 0; k < 3; k++)
        dist = fmax(dist, fabs(vec3_dot(b->normal[t0], b->pos[b->tri[3 * t1 + k]]) -
                               b->offset[t0]));
    return vec3_dot(b->normal[t0], b->normal[t1]) >= PLANE_COS_MIN &&
           dist <= PLANE_DIST_REL * b->size;
}

/* Closed: every undirected edge used exactly twice, in opposite directions. */
static void link_edges(build *b, int vertex_span)
{
    for (int t = 0; t < b->tri_count; t++)
        for (int k = 0; k < 3; k++) {
            int a = b->tri[3 * t + k], c = b->tri[3 * t + (k + 1) % 3];
            int lo = a < c ? a : c, hi = a < c ? c : a;
            b->edges[3 * t + k] = (edge_use){(int64_t)lo * vertex_span + hi, t, a, c};
        }
    int n = 3 * b->tri_count;
    qsort(b->edges, (size_t)n, sizeof *b->edges, compare_edge);
    b->closed = n > 0;
    for (int i = 0; i < n;) {
        int j = i;
        while (j < n && b->edges[j].key == b->edges[i].key)
            j++;
        if (j - i != 2 || b->edges[i].a != b->edges[i + 1].b) {
            b->closed = false;
        } else {
            /* Each face's triangles must lie on its first triangle's plane: comparing only
             * neighbours would chain a finely tessellated curved surface (a 10⁶-triangle
             * sphere's polar caps) into one non-planar, non-simple face. */
            int t0 = b->edges[i].tri, t1 = b->edges[i + 1].tri;
            int r0 = find_root(b->group, t0), r1 = find_root(b->group, t1);
            if (coplanar(b, t0, t1) && coplanar(b, r0, t1) && coplanar(b, r1, t0) &&
                coplanar(b, r0, r1))
                join(b->group, t0, t1);
        }
        i = j;
    }
}

/* ---- faces: the boundary loop of each group of merged triangles ------------------------- */

typedef struct loop_edge {
    int face, a, b;
} loop_edge;

static int compare_loop_edge(const void *pa, const void *pb)
{
    const loop_edge *x = pa, *y = pb;
    if (x->face != y->face)
        return x->face - y->face;
    return x->a - y->a;
}

/* Directed edges of each face that no triangle of the same face covers from the other side. */
static int boundary_edges(const build *b, loop_edge *out)
{
    int n = 3 * b->tri_count, count = 0;
    for (int i = 0; i < n;) {
        int j = i;
        while (j < n && b->edges[j].key == b->edges[i].key)
            j++;
        for (int k = i; k < j; k++) {
            int f = b->group[b->edges[k].tri];
            bool interior = false;
            for (int l = i; l < j; l++)
                interior = interior || (l != k && b->group[b->edges[l].tri] == f &&
                                        b->edges[l].a == b->edges[k].b);
            if (!interior)
                out[count++] = (loop_edge){f, b->edges[k].a, b->edges[k].b};
        }
        i = j;
    }
    qsort(out, (size_t)count, sizeof *out, compare_loop_edge);
    return count;
}

static int find_loop_edge(const loop_edge *e, int first, int last, int a)
{
    while (first < last) {
        int mid = first + (last - first) / 2;
        if (e[mid].a < a)
            first = mid + 1;
        else
            last = mid;
    }
    return first;
}

/* Follows the loop of one face (edges e[first..last)); false when the face is not one simple
 * polygon (a hole, a pinch). Writes the loop's vertices to out. */
static bool trace_loop(const loop_edge *e, int first, int last, int *out, int *out_count)
{
    int count = 0, v = e[first].a;
    do {
        int k = find_loop_edge(e, first, last, v);
        if (k >= last || e[k].a != v || count >= last - first)
            return false;
        if (k + 1 < last && e[k + 1].a == v)
            return false; /* two ways on: a pinched face */
        out[count++] = v;
        v = e[k].b;
    } while (v != e[first].a);
    *out_count = count;
    return count == last - first && count >= 3;
}

/* Newell's normal: exact for planar polygons, a least-squares fit for nearly planar ones. */
static scene_plane face_plane(const vec3 *pos, const int *loop, int n)
{
    vec3 normal = {0, 0, 0}, centre = {0, 0, 0};
    for (int i = 0; i < n; i++) {
        vec3 p = pos[loop[i]], q = pos[loop[(i + 1) % n]];
        normal.x += (p.y - q.y) * (p.z + q.z);
        normal.y += (p.z - q.z) * (p.x + q.x);
        normal.z += (p.x - q.x) * (p.y + q.y);
        centre = vec3_add(centre, p);
    }
    normal = vec3_normalize(normal);
    return (scene_plane){normal, vec3_dot(normal, vec3_scale(centre, 1.0 / n))};
}

static void reverse_ints(int *v, int n)
{
    for (int i = 0, j = n - 1; i < j; i++, j--) {
        int t = v[i];
        v[i] = v[j];
        v[j] = t;
    }
}

static double signed_volume(const scene_polyhedron *p)
{
    double vol = 0.0;
    vec3 o = p->bounds_min;
    for (int f = 0; f < p->face_count; f++) {
        const int *fv = p->face_vertices + p->face_first[f];
        vec3 a = vec3_sub(p->vertices[fv[0]], o);
        for (int i = 1; i + 1 < p->face_vertex_count[f]; i++)
            vol += vec3_dot(a, vec3_cross(vec3_sub(p->vertices[fv[i]], o),
                                          vec3_sub(p->vertices[fv[i + 1]], o)));
    }
    return vol / 6.0;
}

/* Convex: every vertex on or behind every face plane. Exact check up to 1e8 pairs; beyond it
 * (huge meshes), the local test at every vertex of each face's neighbourhood is what we can
 * afford, done as a strided sample of all vertices against all planes. */
static bool check_convex(const scene_polyhedron *p, double size)
{
    double tol = CONVEX_REL * size;
    long pairs = (long)p->face_count * p->vertex_count;
    int stride = pairs > 100000000L ? (int)(pairs / 100000000L) + 1 : 1;
    for (int f = 0; f < p->face_count; f++) {
        scene_plane pl = p->face_planes[f];
        for (int v = f % stride; v < p->vertex_count; v += stride)
            if (vec3_dot(pl.normal, p->vertices[v]) - pl.d > tol)
                return false;
    }
    return true;
}

/* Local convexity: across every edge between two faces, the far corner of the neighbouring
 * triangle lies behind this face's plane. Cheap, and catches every reflex edge. */
static bool check_edges_convex(const build *b, const int *face_of_group,
                               const scene_polyhedron *p, double tol)
{
    int n = 3 * b->tri_count;
    for (int i = 0; i + 1 < n; i++) {
        if (b->edges[i].key != b->edges[i + 1].key)
            continue;
        int t0 = b->edges[i].tri, t1 = b->edges[i + 1].tri;
        int f0 = face_of_group[b->group[t0]], f1 = face_of_group[b->group[t1]];
        if (f0 == f1 || f0 < 0 || f1 < 0)
            continue;
        for (int k = 0; k < 3; k++) {
            if (vec3_dot(p->face_planes[f0].normal, b->pos[b->tri[3 * t1 + k]]) -
                    p->face_planes[f0].d > tol ||
                vec3_dot(p->face_planes[f1].normal, b->pos[b->tri[3 * t0 + k]]) -
                    p->face_planes[f1].d > tol)
                return false;
        }
    }
    return true;
}

static cx_status alloc_faces(scene_polyhedron *p, int faces, int loop_vertices)
{
    p->face_first = malloc(sizeof(int) * (size_t)(faces + 1));
    p->face_vertex_count = malloc(sizeof(int) * (size_t)(faces + 1));
    p->face_planes = malloc(sizeof(scene_plane) * (size_t)(faces + 1));
    p->face_vertices = malloc(sizeof(int) * (size_t)(loop_vertices + 1));
    return p->face_first && p->face_vertex_count && p->face_planes && p->face_vertices
               ? CX_OK
               : CX_RUNTIME;
}

/* Faces from the boundary loops; vertices renumbered to those the faces use. */
static cx_status make_faces(build *b, scene_polyhedron *p, int *face_of_group, bool *simple)
{
    loop_edge *e = malloc(sizeof *e * (size_t)(3 * b->tri_count));
    cx_status st = e ? CX_OK : CX_RUNTIME;
    int ne = st == CX_OK ? boundary_edges(b, e) : 0;
    int groups = 0;
    for (int i = 0; i < ne; i++)
        groups += i == 0 || e[i].face != e[i - 1].face;
    if (st == CX_OK)
        st = alloc_faces(p, groups, ne);
    *simple = true;
    p->face_count = 0;
    int used = 0;
    for (int i = 0; st == CX_OK && i < ne;) {
        int j = i;
        while (j < ne && e[j].face == e[i].face)
            j++;
        int *loop = p->face_vertices + used, count = 0;
        if (trace_loop(e, i, j, loop, &count)) {
            int f = p->face_count++;
            face_of_group[e[i].face] = f;
            p->face_first[f] = used;
            p->face_vertex_count[f] = count;
            p->face_planes[f] = face_plane(b->pos, loop, count);
            used += count;
        } else {
            *simple = false;
        }
        i = j;
    }
    free(e);
    return st;
}

static cx_status compact_vertices(scene_polyhedron *p, const vec3 *pos, int position_count)
{
    int *map = malloc(sizeof(int) * (size_t)position_count);
    int total = p->face_count ? p->face_first[p->face_count - 1] +
                                    p->face_vertex_count[p->face_count - 1]
                              : 0;
    if (!map)
        return CX_RUNTIME;
    memset(map, 0xff, sizeof(int) * (size_t)position_count);
    p->vertex_count = 0;
    for (int i = 0; i < total; i++)
        if (map[p->face_vertices[i]] < 0)
            map[p->face_vertices[i]] = p->vertex_count++;
    p->vertices = malloc(sizeof(vec3) * (size_t)(p->vertex_count + 1));
    if (!p->vertices) {
        free(map);
        return CX_RUNTIME;
    }
    for (int v = 0; v < position_count; v++)
        if (map[v] >= 0)
            p->vertices[map[v]] = pos[v];
    for (int i = 0; i < total; i++)
        p->face_vertices[i] = map[p->face_vertices[i]];
    free(map);
    return CX_OK;
}

/* Outward orientation: a mesh wound inside-out (negative volume) is turned over. */
static void orient_outward(scene_polyhedron *p)
{
    if (signed_volume(p) >= 0.0)
        return;
    for (int f = 0; f < p->face_count; f++) {
        reverse_ints(p->face_vertices + p->face_first[f], p->face_vertex_count[f]);
        p->face_planes[f].normal = vec3_neg(p->face_planes[f].normal);
        p->face_planes[f].d = -p->face_planes[f].d;
    }
}

cx_status scene_polyhedron_build(scene_polyhedron *p, const vec3 *positions, int position_count,
                                 const int *indices, int triangle_count, const char *what,
                                 cx_diag *d)
{
    *p = (scene_polyhedron){.source_triangle_count = triangle_count};
    if (position_count <= 0 || triangle_count <= 0)
        return diag_fail(d, CX_INPUT, "%s has no triangles", what);
    vec3 lo = positions[0], hi = positions[0];
    for (int i = 0; i < position_count; i++) {
        if (!vec3_is_finite(positions[i]))
            return diag_fail(d, CX_INPUT, "%s: vertex %d is not finite", what, i);
        lo = vec3_min(lo, positions[i]);
        hi = vec3_max(hi, positions[i]);
    }
    for (int i = 0; i < 3 * triangle_count; i++)
        if (indices[i] < 0 || indices[i] >= position_count)
            return diag_fail(d, CX_INPUT, "%s: index %d out of range", what, indices[i]);
    double size = vec3_length(vec3_sub(hi, lo));
    if (!(size > 0.0) || !isfinite(size))
        return diag_fail(d, CX_INPUT, "%s has no extent (all vertices coincide)", what);

    build b = {.pos = positions, .size = size};
    int *weld = malloc(sizeof(int) * (size_t)position_count);
    b.tri = malloc(sizeof(int) * 3 * (size_t)triangle_count);
    b.normal = malloc(sizeof(vec3) * (size_t)triangle_count);
    b.offset = malloc(sizeof(double) * (size_t)triangle_count);
    b.edges = malloc(sizeof(edge_use) * 3 * (size_t)triangle_count);
    b.group = malloc(sizeof(int) * (size_t)triangle_count);
    int *face_of_group = malloc(sizeof(int) * (size_t)triangle_count);
    cx_status st = CX_OK;
    if (!weld || !b.tri || !b.normal || !b.offset || !b.edges || !b.group || !face_of_group ||
        weld_positions(positions, position_count, lo, WELD_REL * size, weld) < 0) {
        st = diag_fail(d, CX_RUNTIME, "%s: out of memory building the polyhedron", what);
        goto done;
    }
    b.tri_count = keep_triangles(&b, indices, triangle_count, weld);
    if (b.tri_count == 0) {
        st = diag_fail(d, CX_INPUT, "%s: every triangle is degenerate", what);
        goto done;
    }
    for (int t = 0; t < b.tri_count; t++)
        b.group[t] = t;
    link_edges(&b, position_count);
    for (int t = 0; t < b.tri_count; t++) {
        b.group[t] = find_root(b.group, t);
        face_of_group[t] = -1;
    }
    bool simple = true;
    if (make_faces(&b, p, face_of_group, &simple) != CX_OK ||
        compact_vertices(p, positions, position_count) != CX_OK) {
        st = diag_fail(d, CX_RUNTIME, "%s: out of memory building the polyhedron", what);
        goto done;
    }
    p->bounds_min = lo;
    p->bounds_max = hi;
    /* A closed surface must also enclose something: a flat double-sided sheet is not a solid. */
    p->closed = b.closed && simple && p->face_count >= 4 &&
                fabs(signed_volume(p)) > 1e-12 * size * size * size;
    if (p->closed)
        orient_outward(p);
    p->convex = p->closed && check_edges_convex(&b, face_of_group, p, CONVEX_REL * size) &&
                check_convex(p, size);
done:
    free(weld);
    free(b.tri);
    free(b.normal);
    free(b.offset);
    free(b.edges);
    free(b.group);
    free(face_of_group);
    if (st != CX_OK)
        scene_polyhedron_free(p);
    return st;
}

void scene_polyhedron_free(scene_polyhedron *p)
{
    free(p->vertices);
    free(p->face_first);
    free(p->face_vertex_count);
    free(p->face_vertices);
    free(p->face_planes);
    *p = (scene_polyhedron){0};
}
