/* Beams in and through a convex caster: entry, the pieces a beam is cut into by the faces it
 * reaches, Fresnel splits with polarisation, exit beams (DESIGN §4, paper §3).
 *
 * A beam is cut in its cross-section plane (perpendicular to its direction), where areas are
 * the flux-carrying areas: its polygon and the faces it heads to are projected there and
 * clipped. The pieces of one beam tile its cross-section as the faces tile the caster's far
 * side, so a flood fill from any face that receives part of it finds them all with one clip
 * each: from the face where the last beam along the same path left (another wavelength
 * sample's), or else where the beam's centroid leaves. The pieces are then put in the order
 * of their faces, so nothing depends on that choice. The recursion is depth first, with the
 * path and the polygons on stacks. */
#include <math.h>
#include <string.h>

#include "trace/trace_internal.h"

/* A beam travelling inside: its polygon lies on `face`; its cross-section, counter-clockwise
 * in the basis (e1, e2) of the plane perpendicular to dir (e1 × e2 = dir), is the `count`
 * points at trace_scratch.pts[pt_count] when it is traced (propagate), with that polygon's
 * area, its ∫ attenuation (`whole`, the area when nothing absorbs) and the path length
 * travelled inside up to `face` across it. */
typedef struct inner_beam {
    int face, hits;
    int count;
    double area, whole;
    trace_affine path;
    uint64_t key; /* hash of the path so far (path_key) */
    vec3 dir, e1, e2;
    vec3 s_axis; /* perpendicular to dir, of any length (fresnel_split) */
    double flux;
    optics_stokes pol; /* normalised, S0 = 1, in the frame (s_axis, dir × s_axis, dir) */
} inner_beam;

/* The Fresnel split of a beam at one interface. */
typedef struct split {
    double flux_r, flux_t;
    optics_stokes pol_r, pol_t;
    vec3 s_axis;
    bool tir;
    double cos_t;
} split;

static void propagate(trace_tracer *tr, const inner_beam *b);

/* ---- small geometry ------------------------------------------------------------------ */

/* The hash of a path inside, extended by the face of its next event (FNV-1a over the faces:
 * inside, every event but the first is a reflection). Never 0, the seed cache's empty key. */
static uint64_t path_key(uint64_t key, int face)
{
    key = trace_fnv1a(key, (uint32_t)face);
    return key ? key : 1;
}

/* An orthonormal basis (e1, e2) of the plane perpendicular to the unit vector d, with
 * e1 × e2 = d: the branchless construction of Duff et al., "Building an Orthonormal Basis,
 * Revisited" (JCGT 6(1), 2017), one division and no square root, stable for every d. */
static void cross_section_basis(vec3 d, vec3 *e1, vec3 *e2)
{
    double sign = copysign(1.0, d.z), a = -1.0 / (sign + d.z), b = d.x * d.y * a;
    *e1 = vec3_make(1.0 + sign * d.x * d.x * a, sign * b, -sign * d.x);
    *e2 = vec3_make(b, sign + d.y * d.y * a, -d.y);
}

/* Snell's law in vector form: d refracted at a surface whose unit normal n faces the
 * incoming side (n·d < 0), index ratio eta = n1 / n2, cos_t from the Fresnel solution. */
static vec3 refract_dir(vec3 d, vec3 n, double eta, double cos_t)
{
    double cos_i = -vec3_dot(n, d);
    return vec3_normalize(vec3_add(vec3_scale(d, eta), vec3_scale(n, eta * cos_i - cos_t)));
}

/* The mirror image of d keeps its length for a unit n, so it is not normalised again. */
static vec3 reflect_dir(vec3 d, vec3 n)
{
    return vec3_madd(d, n, -2.0 * vec3_dot(d, n));
}

/* ---- Fresnel with polarisation -------------------------------------------------------- */

optics_stokes trace_stokes_turn(optics_stokes in, double c, double s)
{
    double inv = 1.0 / (c * c + s * s), c2 = (c * c - s * s) * inv, s2 = 2.0 * c * s * inv;
    return (optics_stokes){
        {in.s[0], c2 * in.s[1] + s2 * in.s[2], -s2 * in.s[1] + c2 * in.s[2], in.s[3]}};
}

/* The Stokes vector scaled to S0 = 1 (unpolarised when it carries nothing). */
static optics_stokes normalized_stokes(optics_stokes v)
{
    if (!(v.s[0] > 0.0))
        return optics_stokes_unpolarized(1.0);
    double inv = 1.0 / v.s[0];
    return (optics_stokes){{1.0, v.s[1] * inv, v.s[2] * inv, v.s[3] * inv}};
}

/* Splits flux at an interface with unit normal `normal` (either side), travelling along d,
 * into *out (every field set). The Stokes vector is first turned into the interface's frame
 * s = normal × d; at normal incidence every frame is one, so the beam's own is kept (no 0/0). */
static void fresnel_split(const trace_tracer *tr, double flux, optics_stokes pol, vec3 s_axis,
                          vec3 d, vec3 normal, double n1, double n2, split *out)
{
    double cos_i = fabs(vec3_dot(normal, d));
    optics_fresnel f = optics_fresnel_dielectric(cos_i, n1, n2);
    out->tir = f.tir;
    out->cos_t = f.cos_t;
    out->s_axis = s_axis;
    if (!tr->polarized) {
        double r = f.tir ? 1.0 : 0.5 * (f.r_s + f.r_p);
        out->flux_r = flux * r;
        out->flux_t = f.tir ? 0.0 : flux - out->flux_r;
        out->pol_r = out->pol_t = optics_stokes_unpolarized(1.0);
        return;
    }
    /* The s axes are not normalised: the turn depends only on the angle between them, and
     * every s axis is perpendicular to the direction it goes with. */
    vec3 s_new = vec3_cross(normal, d);
    if (vec3_dot(s_new, s_new) > 1e-18) {
        pol =
            trace_stokes_turn(pol, vec3_dot(s_new, s_axis), vec3_dot(s_new, vec3_cross(d, s_axis)));
        out->s_axis = s_new;
    }
    optics_stokes sr, st;
    optics_fresnel_stokes(&f, pol, &sr, &st);
    double r = f.tir ? 1.0 : sr.s[0] > 0.0 ? (sr.s[0] < 1.0 ? sr.s[0] : 1.0) : 0.0;
    out->flux_r = flux * r;
    out->flux_t = f.tir ? 0.0 : flux - out->flux_r;
    /* Under TIR the reflection keeps S0 = 1, so it needs no rescaling. */
    out->pol_r = f.tir ? sr : normalized_stokes(sr);
    out->pol_t = normalized_stokes(st); /* unpolarised when nothing is transmitted */
}

/* ---- exit beams ----------------------------------------------------------------------- */

static bool reaches_plane(const trace_tracer *tr, const trace_vtx *v, int n, vec3 dir)
{
    double nd = vec3_dot(tr->plane.normal, dir);
    if (!(fabs(nd) > 1e-12))
        return false;
    double tol = 1e-12 * tr->scale, inv = 1.0 / nd;
    for (int i = 0; i < n; i++) {
        vec3 w = vec3_add(v[i].p, tr->origin);
        if ((tr->plane.d - vec3_dot(tr->plane.normal, w)) * inv < -tol)
            return false;
    }
    return true;
}

/* Writes the polygon in world coordinates after r->vertices[vertex_count]; far from the origin
 * neighbouring vertices may round to one point, which then becomes one vertex (the edge of
 * the later one survives). Returns the vertex count. */
static int world_polygon(trace_tracer *tr, const trace_vtx *v, int n)
{
    vec3 *out = tr->r->vertices + tr->r->vertex_count;
    int32_t *lab = tr->s->labels + tr->r->vertex_count;
    int m = 0;
    for (int i = 0; i < n; i++) {
        vec3 w = vec3_add(v[i].p, tr->origin);
        if (m > 0 && w.x == out[m - 1].x && w.y == out[m - 1].y && w.z == out[m - 1].z)
            m--;
        out[m] = w;
        lab[m++] = v[i].label;
    }
    while (m >= 2 && out[m - 1].x == out[0].x && out[m - 1].y == out[0].y &&
           out[m - 1].z == out[0].z)
        m--;
    return m;
}

/* Counts flux that is not traced further, under the cause that `counter` counts. */
static void cut(trace_tracer *tr, double flux, long *counter)
{
    trace_stats *st = tr->st;
    trace_sum_add(&tr->cutoff, flux);
    (*counter)++;
    double *part = counter == &st->cut_by_depth    ? &st->depth_flux
                   : counter == &st->cut_by_flux   ? &st->dim_flux
                   : counter == &st->cut_by_budget ? &st->budget_flux
                                                   : &st->sliver_flux;
    *part += flux;
}

static bool reserve_exit(trace_tracer *tr, int n, int event_count)
{
    trace_result *r = tr->r;
    trace_scratch *s = tr->s;
    if (!trace_grow((void **)&r->beams, &r->beam_capacity, (long)r->beam_count + 1,
                    sizeof *r->beams) ||
        !trace_grow((void **)&r->vertices, &r->vertex_capacity, (long)r->vertex_count + n,
                    sizeof *r->vertices) ||
        !trace_grow((void **)&s->labels, &s->label_capacity, (long)r->vertex_count + n,
                    sizeof *s->labels) ||
        !trace_grow((void **)&r->events, &r->event_capacity, (long)r->event_count + event_count,
                    sizeof *r->events))
        return trace_out_of_memory(tr);
    return true;
}

/* Appends an exit beam with the current path (events 0 .. event_count − 1). */
static bool emit_beam(trace_tracer *tr, const trace_vtx *v, int n, vec3 dir, double flux,
                      optics_stokes pol, double mean_path, int event_count)
{
    trace_result *r = tr->r;
    if (!reserve_exit(tr, n, event_count))
        return false;
    int m = world_polygon(tr, v, n);
    if (m < 3) { /* narrower than the world coordinates resolve */
        cut(tr, flux, &tr->st->cut_by_sliver);
        return true;
    }
    bool reaches = reaches_plane(tr, v, n, dir);
    trace_sum_add(&tr->exit, flux);
    if (reaches)
        trace_sum_add(&tr->on_plane, flux);
    else
        tr->st->missed_plane++;
    if (!reaches && tr->desc->plane_only)
        return true;
    trace_beam *b = &r->beams[r->beam_count++];
    *b = (trace_beam){.sample = tr->sample,
                      .caster = tr->caster,
                      .batch = -1,
                      .vertex_first = r->vertex_count,
                      .vertex_count = m,
                      .event_first = r->event_count,
                      .event_count = event_count,
                      .dir = dir,
                      .flux = flux,
                      .optical_path = mean_path};
    for (int i = 0; i < 4; i++)
        b->stokes[i] = i == 0 ? flux : pol.s[i] * flux;
    r->vertex_count += m;
    memcpy(r->events + r->event_count, tr->s->path, sizeof *r->events * (size_t)event_count);
    r->event_count += event_count;
    b->reaches_plane = reaches;
    return true;
}

static bool too_small(const trace_tracer *tr, double flux)
{
    return !(flux > 0.0) || flux < tr->flux_cut;
}
/* The budget counts this worker's beams and bytes, and in a parallel run what the others have
 * published (trace_shared_budget), to which this one adds its own now and then. */
static bool budget_spent(trace_tracer *tr)
{
    long beams = tr->r->beam_count, bytes = trace_kept_bytes(tr->r);
    trace_shared_budget *sh = tr->shared;
    if (sh) {
        if (beams - tr->published_beams >= TRACE_PUBLISH_BEAMS) {
            atomic_fetch_add_explicit(&sh->beams, beams - tr->published_beams,
                                      memory_order_relaxed);
            atomic_fetch_add_explicit(&sh->bytes, bytes - tr->published_bytes,
                                      memory_order_relaxed);
            tr->published_beams = beams, tr->published_bytes = bytes;
        }
        beams += atomic_load_explicit(&sh->beams, memory_order_relaxed) - tr->published_beams;
        bytes += atomic_load_explicit(&sh->bytes, memory_order_relaxed) - tr->published_bytes;
    }
    return beams >= tr->max_beams || bytes >= tr->max_bytes;
}

/* ---- inside ---------------------------------------------------------------------------- */

/* Lifts a cross-section polygon onto face g's plane along d (caster-local space). */
static bool lift_piece(trace_tracer *tr, const trace_piece *pc, vec3 e1, vec3 e2, vec3 d,
                       int *first)
{
    trace_scratch *s = tr->s;
    if (!trace_grow((void **)&s->vtx, &s->vtx_capacity, (long)s->vtx_count + pc->count,
                    sizeof *s->vtx))
        return trace_out_of_memory(tr);
    /* x e1 + y e2 + (a0 + a1 x + a2 y) d, the distance to the plane being affine. */
    vec3 o = vec3_scale(d, pc->lift[0]);
    vec3 u = vec3_madd(e1, d, pc->lift[1]), v = vec3_madd(e2, d, pc->lift[2]);
    *first = s->vtx_count;
    const trace_pt2 *w = s->pts + pc->first;
    trace_vtx *out = s->vtx + s->vtx_count;
    for (int i = 0; i < pc->count; i++)
        out[i] = (trace_vtx){vec3_madd(vec3_madd(o, u, w[i].x), v, w[i].y), w[i].label};
    s->vtx_count += pc->count;
    return true;
}

/* The counter that the reflected part of a piece met at event k is cut by, or NULL when it is
 * traced on. */
static long *reflection_cut(const trace_tracer *tr, int k, double flux_r)
{
    return k >= tr->depth          ? &tr->st->cut_by_depth
           : too_small(tr, flux_r) ? &tr->st->cut_by_flux
                                   : NULL;
}

/* The cross-section of the beam that piece pc (in the basis e1, e2 of beam b) reflects into,
 * written at pts[pt_count], in the mirror images of that basis: with R the mirror in face g,
 * e1' = R e2 and e2' = R e1 make a basis for R d with e1' × e2' = R d, and a point X of g
 * (n·X = offset) has X·R e = (R X)·e = X·e − 2 offset (n·e). So the new coordinates are the
 * old ones swapped and shifted, and no point has to be lifted into space and projected back.
 * The swap turns the polygon clockwise: it is reversed, which moves each edge label to the
 * other end of its edge (as beam_cross_section). The path length, c + gx x + gy y in the old
 * coordinates, becomes an affine function of the new ones the same way. */
static bool mirror_cross_section(trace_tracer *tr, const inner_beam *b, const trace_piece *pc,
                                 inner_beam *rb)
{
    trace_scratch *s = tr->s;
    if (!trace_grow((void **)&s->pts, &s->pt_capacity, (long)s->pt_count + pc->count,
                    sizeof *s->pts))
        return trace_out_of_memory(tr);
    vec3 n = tr->poly->face_planes[pc->face].normal;
    double twice = 2.0 * s->plane_d[pc->face];
    double shift_x = twice * vec3_dot(n, b->e2), shift_y = twice * vec3_dot(n, b->e1);
    const trace_pt2 *v = s->pts + pc->first;
    trace_pt2 *out = s->pts + s->pt_count;
    int m = pc->count;
    for (int k = 0; k < m; k++) {
        const trace_pt2 *p = &v[m - 1 - k];
        out[k] = (trace_pt2){p->y - shift_x, p->x - shift_y,
                             (k < m - 1 ? p - 1 : v + m - 1)->label};
    }
    trace_affine l = pc->path;
    rb->path = (trace_affine){l.c + l.gx * shift_y + l.gy * shift_x, l.gy, l.gx};
    rb->e1 = reflect_dir(b->e2, n);
    rb->e2 = reflect_dir(b->e1, n);
    rb->count = m;
    rb->area = pc->area; /* a mirror image: the same polygon, the same path lengths */
    rb->whole = pc->post;
    return true;
}

/* The reflected part of a piece goes on, unless cut. */
static void reflect_on(trace_tracer *tr, const inner_beam *b, const trace_piece *pc,
                       const split *sp)
{
    int k = b->hits + 1;
    if (!(sp->flux_r > 0.0))
        return;
    long *counter = reflection_cut(tr, k, sp->flux_r);
    if (counter) {
        cut(tr, sp->flux_r, counter);
    } else {
        tr->s->path[k] = (trace_event){pc->face, 'R'};
        vec3 ng = tr->poly->face_planes[pc->face].normal;
        /* Set field by field: mirror_cross_section sets the rest, and nothing is zeroed first. */
        inner_beam rb;
        rb.face = pc->face;
        rb.hits = k;
        rb.key = path_key(b->key, pc->face);
        rb.dir = reflect_dir(b->dir, ng);
        rb.s_axis = sp->s_axis;
        rb.flux = sp->flux_r;
        rb.pol = sp->pol_r;
        if (mirror_cross_section(tr, b, pc, &rb))
            propagate(tr, &rb);
    }
}

/* The area-weighted mean path length across a piece, formed when first needed. */
static double piece_mean_path(const trace_tracer *tr, const trace_piece *pc)
{
    double mean = pc->mean_path;
    if (isnan(mean))
        trace_polygon_transmitted(tr->s->pts + pc->first, pc->count, 0.0, pc->path, &mean);
    return mean;
}

/* One piece on face g: Fresnel split, the exit beam, and the reflected beam traced on. */
static void hit_face(trace_tracer *tr, const inner_beam *b, const trace_piece *pc, double flux)
{
    int k = b->hits + 1; /* this interaction's event index */
    long *counter = too_small(tr, flux) ? &tr->st->cut_by_flux
                    : budget_spent(tr)  ? &tr->st->cut_by_budget
                                        : NULL;
    if (counter) {
        cut(tr, flux, counter);
        return;
    }
    vec3 ng = tr->poly->face_planes[pc->face].normal;
    split sp;
    fresnel_split(tr, flux, b->pol, b->s_axis, b->dir, ng, tr->n_in, 1.0, &sp);
    /* The piece is lifted onto the face only for the exit beam. */
    bool emit = !sp.tir && !too_small(tr, sp.flux_t);
    int first = tr->s->vtx_count;
    if (emit && !lift_piece(tr, pc, b->e1, b->e2, b->dir, &first))
        return;
    if (!sp.tir) {
        tr->s->path[k] = (trace_event){pc->face, 'T'};
        if (!emit)
            cut(tr, sp.flux_t, &tr->st->cut_by_flux);
        else
            emit_beam(tr, tr->s->vtx + first, pc->count,
                      refract_dir(b->dir, vec3_neg(ng), tr->n_in, sp.cos_t), sp.flux_t, sp.pol_t,
                      piece_mean_path(tr, pc), k + 1);
    }
    tr->s->vtx_count = first;
    if (tr->status == CX_OK)
        reflect_on(tr, b, pc, &sp);
}

/* The beam polygon in cross-section coordinates, reversed so it runs counter-clockwise
 * (seen along −d its face is seen from inside). Reversing moves each edge label to the
 * other end of its edge. */
static void beam_cross_section(const trace_vtx *v, int m, vec3 e1, vec3 e2, trace_pt2 *out)
{
    for (int k = 0; k < m; k++) {
        const trace_vtx *p = &v[m - 1 - k];
        out[k] = (trace_pt2){vec3_dot(p->p, e1), vec3_dot(p->p, e2),
                             (k < m - 1 ? p - 1 : v + m - 1)->label};
    }
}

/* Plain comparisons: fmin/fmax are library calls here and this is the hot loop. */
static inline double min2(double a, double b)
{
    return a < b ? a : b;
}
static inline double max2(double a, double b)
{
    return a > b ? a : b;
}

/* The polygon's bounding box and the mean of its vertices, in one pass. */
static void bounds2(const trace_pt2 *p, int n, double lo[2], double hi[2], double mean[2])
{
    lo[0] = hi[0] = mean[0] = p[0].x;
    lo[1] = hi[1] = mean[1] = p[0].y;
    for (int i = 1; i < n; i++) {
        lo[0] = min2(lo[0], p[i].x), hi[0] = max2(hi[0], p[i].x);
        lo[1] = min2(lo[1], p[i].y), hi[1] = max2(hi[1], p[i].y);
        mean[0] += p[i].x, mean[1] += p[i].y;
    }
    mean[0] /= n, mean[1] /= n;
}

/* Face g projected onto the current cross-section into s->face_xy, its first vertex repeated
 * at the end, and its bounding box; each caster vertex is projected once per beam. Returns
 * the face's vertex count. */
static int project_face(trace_tracer *tr, int g, double lo[2], double hi[2])
{
    trace_scratch *s = tr->s;
    const scene_polyhedron *p = tr->poly;
    const int *idx = p->face_vertices + p->face_first[g];
    int k = p->face_vertex_count[g];
    double *out = s->face_xy;
    lo[0] = lo[1] = INFINITY, hi[0] = hi[1] = -INFINITY;
    for (int j = 0; j < k; j++) {
        int v = idx[j];
        double *q = s->proj + 2 * v;
        if (s->vstamp[v] != s->stamp_now) {
            s->vstamp[v] = s->stamp_now;
            q[0] = vec3_dot(s->local[v], tr->e1);
            q[1] = vec3_dot(s->local[v], tr->e2);
        }
        out[2 * j] = q[0], out[2 * j + 1] = q[1];
        lo[0] = min2(lo[0], q[0]), hi[0] = max2(hi[0], q[0]);
        lo[1] = min2(lo[1], q[1]), hi[1] = max2(hi[1], q[1]);
    }
    out[2 * k] = out[0], out[2 * k + 1] = out[1];
    return k;
}

/* Clips the beam's cross-section P (count m, at pts[p_first]) by face g's projection;
 * returns the piece's vertex count, written at pts[pt_count] (0: no overlap), and in *whole
 * whether the piece is P itself, not written: no edge of the face cut it. */
static int clip_by_face(trace_tracer *tr, int p_first, int m, int g, int event, const double lo[2],
                        const double hi[2], bool *whole)
{
    trace_scratch *s = tr->s;
    double flo[2], fhi[2];
    int k = project_face(tr, g, flo, fhi);
    if (flo[0] >= hi[0] || fhi[0] <= lo[0] || flo[1] >= hi[1] || fhi[1] <= lo[1])
        return 0;
    /* Ping-pong between the clip buffers, starting from the beam itself, which stays intact. */
    const trace_pt2 *a = s->pts + p_first;
    trace_pt2 *c = s->clip_a, *spare = s->clip_b;
    int n = m;
    double tol = 1e-12 * max2(hi[0] - lo[0], hi[1] - lo[1]);
    double cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]);
    double hx = 0.5 * (hi[0] - lo[0]), hy = 0.5 * (hi[1] - lo[1]);
    const double *f = s->face_xy;
    *whole = false;
    for (int j = 0; j < k && n > 0; j++) {
        const double *p0 = f + 2 * j, *p1 = p0 + 2;
        /* A line with the beam's whole bounding box on its inner side keeps the polygon (what
         * the clip would find vertex by vertex): the box's lowest side value is its centre's
         * less the half-extents weighted by the line's direction. */
        double dx = p1[0] - p0[0], dy = p1[1] - p0[1];
        if (dx * (cy - p0[1]) - dy * (cx - p0[0]) - fabs(dy) * hx - fabs(dx) * hy >= 0.0)
            continue;
        int kept =
            trace_clip_halfplane(a, n, p0[0], p0[1], p1[0], p1[1], TRACE_LABEL(event, j), tol, c);
        if (kept < 0)
            continue;
        n = kept;
        a = c;
        c = spare;
        spare = (trace_pt2 *)a;
    }
    /* Uncut, a reflected beam's P is the piece, cleaned when it was cut (an entering beam's,
     * a face's outline seen along the beam, is cleaned below like any cut piece). */
    if (a == s->pts + p_first && event > 1) {
        *whole = true;
        return m;
    }
    n = trace_polygon_clean(a, n, tol, s->pts + s->pt_count);
    return n < 3 ? 0 : n;
}

/* The geometry shared by the pieces of one beam, besides the beam's own (its basis, count,
 * area and ∫ attenuation). */
typedef struct level {
    const inner_beam *b;
    int p_first; /* the beam's cross-section in pts */
    double lo[2], hi[2];
    double covered;  /* Σ of the pieces' pre integrals */
    double start[3]; /* distance along d to the start face's plane: [0] − x [1] − y [2] */
} level;

/* The level of beam b, cut in its cross-section basis; its polygon is at pts[p_first]. */
static level make_level(const trace_tracer *tr, const inner_beam *b, int p_first)
{
    vec3 nf = tr->poly->face_planes[b->face].normal;
    double inv_nfd = 1.0 / vec3_dot(nf, b->dir);
    return (level){.b = b,
                   .p_first = p_first,
                   .start = {tr->s->plane_d[b->face] * inv_nfd, vec3_dot(nf, b->e1) * inv_nfd,
                             vec3_dot(nf, b->e2) * inv_nfd}};
}

/* Distance along d from face f's plane to face g's plane across the piece, added to the
 * path length; then the attenuation integrals before and after the segment. */
static void piece_integrals(trace_tracer *tr, const level *lv, trace_piece *pc)
{
    trace_scratch *s = tr->s;
    vec3 ng = tr->poly->face_planes[pc->face].normal;
    double inv_ngd = 1.0 / vec3_dot(ng, lv->b->dir);
    pc->lift[0] = s->plane_d[pc->face] * inv_ngd;
    pc->lift[1] = -vec3_dot(ng, lv->b->e1) * inv_ngd;
    pc->lift[2] = -vec3_dot(ng, lv->b->e2) * inv_ngd;
    /* The distance is affine across the cross-section: t0 + x tx + y ty. */
    double t0 = pc->lift[0] - lv->start[0];
    double tx = lv->start[1] + pc->lift[1];
    double ty = lv->start[2] + pc->lift[2];
    const trace_pt2 *p = s->pts + pc->first;
    trace_affine start = lv->b->path;
    pc->path = (trace_affine){start.c + t0, start.gx + tx, start.gy + ty};
    /* Without absorption both integrals are the area: one fan sum less, and post == pre
     * exactly, so no flux is booked as absorbed. */
    bool clear = !(tr->kappa > 0.0);
    pc->pre = clear ? pc->area : trace_polygon_transmitted(p, pc->count, tr->kappa, start, NULL);
    /* A clear caster needs the mean path only where the piece leaves (piece_mean_path). */
    pc->mean_path = NAN;
    pc->post = clear ? pc->pre
                     : trace_polygon_transmitted(p, pc->count, tr->kappa, pc->path, &pc->mean_path);
}

/* The clip buffers for a beam of m vertices (the pieces' room is made as each is cut). */
static bool reserve_level(trace_tracer *tr, int m)
{
    trace_scratch *s = tr->s;
    long clip = (long)m + tr->max_face_vertices + 2;
    if (clip > s->clip_capacity) {
        int cap_b = s->clip_capacity;
        if (!trace_grow((void **)&s->clip_a, &s->clip_capacity, clip, sizeof *s->clip_a) ||
            !trace_grow((void **)&s->clip_b, &cap_b, s->clip_capacity, sizeof *s->clip_b))
            return trace_out_of_memory(tr);
    }
    return true;
}

/* Face g can receive part of the beam: it faces along d and its bounding circle meets the
 * beam's bounding box. */
static bool front_candidate(const trace_tracer *tr, const level *lv, int g)
{
    const trace_scratch *s = tr->s;
    if (g == lv->b->face || !(vec3_dot(tr->poly->face_planes[g].normal, lv->b->dir) > 0.0))
        return false;
    double cx = vec3_dot(s->face_centre[g], lv->b->e1), cy = vec3_dot(s->face_centre[g], lv->b->e2);
    double r = s->face_radius[g];
    return !(cx + r <= lv->lo[0] || cx - r >= lv->hi[0] || cy + r <= lv->lo[1] ||
             cy - r >= lv->hi[1]);
}

/* Clips the beam by face g and records the piece; returns its vertex count (0: none). The
 * room for it is made first: a piece has at most the beam's vertices and the face's, and
 * room for a piece per face of the caster would take a caster of 10⁶ faces gigabytes. */
static int add_piece(trace_tracer *tr, level *lv, int g)
{
    trace_scratch *s = tr->s;
    if (!trace_grow((void **)&s->pts, &s->pt_capacity,
                    (long)s->pt_count + lv->b->count + tr->max_face_vertices + 1, sizeof *s->pts) ||
        !trace_grow((void **)&s->pieces, &s->piece_capacity, (long)s->piece_count + 1,
                    sizeof *s->pieces)) {
        trace_out_of_memory(tr);
        return 0;
    }
    bool whole;
    int n = clip_by_face(tr, lv->p_first, lv->b->count, g, lv->b->hits + 1, lv->lo, lv->hi, &whole);
    if (n == 0)
        return 0;
    /* A whole beam's piece is its polygon, with its area: the share it takes is then exactly
     * all. */
    int first = whole ? lv->p_first : s->pt_count;
    double area = whole ? lv->b->area : trace_polygon_area(s->pts + first, n);
    if (!(area > 0.0))
        return 0;
    /* Field by field: piece_integrals sets the rest. */
    trace_piece *pc = &s->pieces[s->piece_count++];
    pc->face = g;
    pc->first = first;
    pc->count = n;
    pc->area = area;
    pc->sliver = area <= 1e-15 * lv->b->area;
    if (!whole)
        s->pt_count += n;
    piece_integrals(tr, lv, pc);
    return n;
}

/* The face through which the ray from c (inside, caster-local) along d leaves the convex
 * caster: the smallest t = (d_g − n_g·c) / (n_g·d) over the faces it heads to, compared by
 * cross-multiplication. -1 when there is none (a degenerate caster). */
static int exit_face(const trace_tracer *tr, vec3 c, vec3 d, int skip)
{
    const scene_polyhedron *p = tr->poly;
    int best = -1;
    double best_num = 0.0, best_den = 1.0;
    for (int g = 0; g < p->face_count; g++) {
        double den = vec3_dot(p->face_planes[g].normal, d);
        if (g == skip || !(den > 0.0))
            continue;
        double num = tr->s->plane_d[g] - vec3_dot(p->face_planes[g].normal, c);
        if (best < 0 || num * best_den < best_num * den) {
            best = g;
            best_num = num, best_den = den;
        }
    }
    return best;
}

/* The same face found by walking over the surface, which visits a few faces where the scan
 * above visits all (on the brilliant it takes 10 % fewer instructions of the whole trace, and
 * far more on casters with many faces): from face g the walk steps across the
 * edge that leads most along d (g facing away from d) or that the ray's point on g's plane
 * lies farthest beyond; it ends on the face whose polygon holds that point. Walks on convex
 * polyhedra end in practice; one that has not after `steps` returns -1 (the caller scans). */
static int exit_face_walk(const trace_tracer *tr, vec3 c, vec3 d, int g, int steps)
{
    const scene_polyhedron *p = tr->poly;
    double tol = 1e-9 * tr->scale;
    for (int step = 0; step < steps; step++) {
        vec3 n = p->face_planes[g].normal;
        double den = vec3_dot(n, d);
        const vec3 *outs = tr->s->edge_out + p->face_first[g];
        const double *offsets = tr->s->edge_offset + p->face_first[g];
        int k = p->face_vertex_count[g], best = -1;
        double best_s;
        if (den > 0.0) {
            /* How far the ray's point x = c + d num / den on g's plane lies beyond edge j,
             * times den: (den c + num d) · out_j − den offset_j, no division on the walk's
             * chain of dependent steps and one dot product per edge. */
            double num = tr->s->plane_d[g] - vec3_dot(n, c);
            vec3 q = vec3_madd(vec3_scale(c, den), d, num);
            best_s = tol * den;
            for (int j = 0; j < k; j++) {
                double s = vec3_dot(q, outs[j]) - offsets[j] * den;
                if (s > best_s)
                    best_s = s, best = j;
            }
        } else {
            best_s = -INFINITY;
            for (int j = 0; j < k; j++) {
                double s = vec3_dot(outs[j], d);
                if (s > best_s)
                    best_s = s, best = j;
            }
        }
        if (best < 0)
            return g;
        g = tr->s->neighbour[p->face_first[g] + best];
        if (g < 0)
            return -1;
    }
    return -1;
}

/* ---- where the walks start ---------------------------------------------------------------- */

/* A walk from a face across the caster takes steps in proportion to the square root of the
 * face count: about 4.5 on the brilliant, hundreds on a mesh of 10⁶ triangles. A cube map of
 * directions u from the caster's centre holds the face where the ray along u leaves; a
 * beam's walk starts at the face of the direction to where its ray leaves the sphere around
 * the caster, which on a round caster is next to the face it leaves by. The map has about
 * one cell per face (at least 24), built by walks from the neighbouring cell's face, a few
 * steps each. */

/* The cell of direction u (any length): side 0..5 for +x, −x, +y, −y, +z, −z, then the
 * other two components (y, z for x; z, x for y; x, y for z) over the largest one. */
static long radial_cell(vec3 u, int m)
{
    double ax = fabs(u.x), ay = fabs(u.y), az = fabs(u.z), big, a, b;
    int side;
    if (ax >= ay && ax >= az)
        side = u.x < 0.0, big = ax, a = u.y, b = u.z;
    else if (ay >= az)
        side = 2 + (u.y < 0.0), big = ay, a = u.z, b = u.x;
    else
        side = 4 + (u.z < 0.0), big = az, a = u.x, b = u.y;
    if (!(big > 0.0))
        return 0;
    int i = (int)((a / big + 1.0) * 0.5 * m), j = (int)((b / big + 1.0) * 0.5 * m);
    i = i < 0 ? 0 : i >= m ? m - 1 : i;
    j = j < 0 ? 0 : j >= m ? m - 1 : j;
    return ((long)side * m + i) * m + j;
}

/* The direction through the centre of a cell (radial_cell's inverse). */
static vec3 radial_direction(long cell, int m)
{
    int side = (int)(cell / ((long)m * m)), i = (int)(cell / m % m), j = (int)(cell % m);
    double a = (i + 0.5) * 2.0 / m - 1.0, b = (j + 0.5) * 2.0 / m - 1.0;
    double one = side % 2 ? -1.0 : 1.0;
    vec3 u = side < 2   ? vec3_make(one, a, b)
             : side < 4 ? vec3_make(b, one, a)
                        : vec3_make(a, b, one);
    return vec3_normalize(u);
}

bool trace_build_radial(trace_tracer *tr)
{
    trace_scratch *s = tr->s;
    const scene_polyhedron *p = tr->poly;
    int m = (int)ceil(sqrt(p->face_count / 6.0));
    long cells = 6L * m * m;
    if (!trace_grow((void **)&s->radial, &s->radial_capacity, cells, sizeof *s->radial))
        return trace_out_of_memory(tr);
    vec3 c = vec3_make(0, 0, 0);
    for (int v = 0; v < p->vertex_count; v++)
        c = vec3_add(c, s->local[v]);
    c = vec3_scale(c, 1.0 / p->vertex_count);
    double r2 = 0.0;
    for (int v = 0; v < p->vertex_count; v++) {
        vec3 e = vec3_sub(s->local[v], c);
        r2 = fmax(r2, vec3_dot(e, e));
    }
    s->radial_centre = c;
    s->radial_radius = sqrt(r2);
    s->radial_side = m;
    int steps = 64 + 4 * (int)sqrt((double)p->face_count), last = 0;
    for (long cell = 0; cell < cells; cell++) {
        /* from the cell before in the row, or the row before's first, or the last one */
        int start = cell % m > 0                   ? s->radial[cell - 1]
                    : cell % ((long)m * m) >= m ? s->radial[cell - m]
                                                  : last;
        vec3 u = radial_direction(cell, m);
        int g = exit_face_walk(tr, c, u, start, steps);
        if (g < 0)
            g = exit_face(tr, c, u, -1);
        s->radial[cell] = last = g >= 0 ? g : start;
    }
    return true;
}

/* The walk's start for a beam inside through c along d. */
static int radial_start(const trace_tracer *tr, vec3 c, vec3 d)
{
    const trace_scratch *s = tr->s;
    vec3 o = vec3_sub(c, s->radial_centre);
    double b = vec3_dot(o, d), r = s->radial_radius;
    double disc = b * b - (vec3_dot(o, o) - r * r);
    double t = -b + sqrt(disc > 0.0 ? disc : 0.0);
    return s->radial[radial_cell(vec3_madd(o, d, t), s->radial_side)];
}

/* Queues face g for the flood unless it has been queued or cannot receive part of the beam. */
static inline void flood_queue(trace_tracer *tr, const level *lv, int g, int *tail)
{
    trace_scratch *s = tr->s;
    if (g >= 0 && s->stamp[g] != s->stamp_now && front_candidate(tr, lv, g)) {
        s->stamp[g] = s->stamp_now;
        s->queue[(*tail)++] = g;
    }
}

/* The pieces tile the beam's cross-section like the faces tile the object's far side, so
 * from a face that receives part of the beam (seed) a flood fill across the face edges that
 * the pieces were cut by finds every piece, with one clip per piece. With every_edge, the
 * flood crosses every edge of every face it reaches that could receive part of the beam
 * (front_candidate), a piece there or not: so it also crosses where a piece was too thin to
 * keep, and still reaches each face that receives part of the beam, since those faces' parts
 * tile the beam's convex cross-section, without a clip by every face of the caster. */
static void flood_pieces(trace_tracer *tr, level *lv, int seed, bool every_edge)
{
    trace_scratch *s = tr->s;
    const scene_polyhedron *p = tr->poly;
    int head = 0, tail = 0, event = lv->b->hits + 1;
    s->queue[tail++] = seed;
    s->stamp[seed] = s->stamp_now;
    while (head < tail) {
        int g = s->queue[head++], n = add_piece(tr, lv, g);
        const int32_t *across = s->neighbour + p->face_first[g];
        if (every_edge) {
            for (int j = 0; j < p->face_vertex_count[g]; j++)
                flood_queue(tr, lv, across[j], &tail);
            continue;
        }
        const trace_pt2 *pc = n > 0 ? s->pts + s->pieces[s->piece_count - 1].first : NULL;
        for (int i = 0; i < n; i++)
            if ((pc[i].label >> 16) == event)
                flood_queue(tr, lv, across[pc[i].label & 0xffff], &tail);
    }
}

/* Puts the level's pieces in the order of their faces and sets lv->covered, the sum of their
 * pre integrals in that order: what the beam hands on then does not depend on where the flood
 * started. */
static inline void order_pieces(trace_tracer *tr, level *lv, int first_piece)
{
    trace_piece *p = tr->s->pieces;
    int end = tr->s->piece_count;
    if (end - first_piece <= 1) { /* most beams land on one face */
        lv->covered = end > first_piece ? p[first_piece].pre : 0.0;
        return;
    }
    for (int i = first_piece + 1; i < end; i++)
        for (int j = i; j > first_piece && p[j - 1].face > p[j].face; j--) {
            trace_piece t = p[j];
            p[j] = p[j - 1];
            p[j - 1] = t;
        }
    lv->covered = 0.0;
    for (int i = first_piece; i < end; i++)
        lv->covered += p[i].pre;
}

/* Cuts the beam's cross-section into pieces, one per face it reaches, in the order of their
 * faces. */
static int cut_pieces(trace_tracer *tr, level *lv)
{
    trace_scratch *s = tr->s;
    int first_piece = s->piece_count, first_pt = s->pt_count;
    const trace_pt2 *p = s->pts + lv->p_first;
    int m = lv->b->count;
    /* The centroid of the polygon on its face: the mean of the cross-section lifted there. */
    double mean[2];
    bounds2(p, m, lv->lo, lv->hi, mean);
    double cx = mean[0], cy = mean[1];
    vec3 c = vec3_madd(
        vec3_madd(vec3_scale(lv->b->dir, lv->start[0] - cx * lv->start[1] - cy * lv->start[2]),
                  lv->b->e1, cx),
        lv->b->e2, cy);
    int faces = tr->poly->face_count;
    int steps = 64 + 4 * (int)sqrt((double)faces);
    /* The flood starts where the last beam along this path left, if the cache holds it (a
     * face of this caster, unless two paths' hashes collided across runs): any face that
     * receives part of the beam will do. Should that face receive none of this one, the walk
     * finds a seed. */
    uint64_t key = lv->b->key;
    size_t slot = (size_t)((key * 0x9e3779b97f4a7c15ull) >> (64 - TRACE_SEED_BITS));
    bool cached = s->seed_keys[slot] == key && s->seed_faces[slot] < faces;
    int seed;
    for (;;) {
        if (cached) {
            seed = s->seed_faces[slot];
        } else {
            seed = exit_face_walk(tr, c, lv->b->dir, radial_start(tr, c, lv->b->dir), steps);
            if (seed < 0)
                seed = exit_face(tr, c, lv->b->dir, lv->b->face);
            if (seed >= 0) {
                s->seed_keys[slot] = key;
                s->seed_faces[slot] = seed;
            }
        }
        if (seed >= 0 && front_candidate(tr, lv, seed))
            flood_pieces(tr, lv, seed, false);
        order_pieces(tr, lv, first_piece);
        if (!cached || lv->covered >= (1.0 - 1e-6) * lv->b->whole)
            break;
        s->pt_count = first_pt;
        s->piece_count = first_piece;
        s->stamp_now++; /* unmarks the faces the flood visited */
        cached = false;
    }
    /* The flood fill left a real part of the beam uncovered (a piece it had to cross was too
     * thin to keep): the flood is redone across every edge, which reaches every face that
     * receives part of the beam; with no face past the centroid, every face gets its clip.
     * What stays uncovered is cracks: faces stored in float coordinates are planar to ~1e-8
     * of the object's size only, and a beam cut at one face can overhang the next by that
     * much (on a caster of many small faces, by more than 1e-6 of a beam). No clip covers
     * them, and their flux is counted (uncovered_flux). */
    if (!(lv->covered >= (1.0 - 1e-6) * lv->b->whole)) {
        s->pt_count = first_pt;
        s->piece_count = first_piece;
        s->stamp_now++;
        tr->st->flood_fallbacks++;
        if (seed >= 0 && front_candidate(tr, lv, seed))
            flood_pieces(tr, lv, seed, true);
        else
            for (int g = 0; g < tr->poly->face_count; g++)
                if (front_candidate(tr, lv, g))
                    add_piece(tr, lv, g);
        order_pieces(tr, lv, first_piece);
    }
    return s->piece_count - first_piece;
}

static void propagate(trace_tracer *tr, const inner_beam *b)
{
    trace_scratch *s = tr->s;
    if (tr->status != CX_OK)
        return;
    if (budget_spent(tr)) { /* nothing more can be kept: no need to cut the beam up */
        cut(tr, b->flux, &tr->st->cut_by_budget);
        return;
    }
    if (!reserve_level(tr, b->count))
        return;
    int pt_base = s->pt_count, piece_base = s->piece_count;
    tr->e1 = b->e1, tr->e2 = b->e2;
    tr->s->stamp_now++; /* new marks for the projected vertices and the flood fill */
    s->pt_count += b->count;
    level lv = make_level(tr, b, pt_base);
    int count = cut_pieces(tr, &lv);
    /* Shares of the parent's flux: exact coverage gives covered == whole; rounding (or a
     * coverage gap) is resolved towards handing on no more than the parent had. */
    double denom = fmax(lv.covered, b->whole), handed = 0.0;
    double share = denom > 0.0 ? b->flux / denom : 0.0; /* flux per unit of ∫ attenuation */
    for (int i = 0; i < count && denom > 0.0; i++) {
        /* hit_face reads the piece only before it traces the reflected beam, whose levels
         * may move the piece stack. */
        const trace_piece *pc = &s->pieces[piece_base + i];
        double in = pc->pre * share, out = pc->post * share;
        handed += in;
        trace_sum_add(&tr->absorbed, in - out);
        if (pc->sliver)
            cut(tr, out, &tr->st->cut_by_sliver);
        else
            hit_face(tr, b, pc, out);
    }
    trace_sum_add(&tr->cutoff, b->flux - handed);
    tr->st->uncovered_flux += b->flux - handed;
    s->pt_count = pt_base;
    s->piece_count = piece_base;
}

/* ---- entry ------------------------------------------------------------------------------ */

static bool push_face_polygon(trace_tracer *tr, int f, int *first)
{
    trace_scratch *s = tr->s;
    const scene_polyhedron *p = tr->poly;
    int k = p->face_vertex_count[f];
    if (!trace_grow((void **)&s->vtx, &s->vtx_capacity, (long)s->vtx_count + k, sizeof *s->vtx))
        return trace_out_of_memory(tr);
    *first = s->vtx_count;
    for (int j = 0; j < k; j++)
        s->vtx[s->vtx_count++] =
            (trace_vtx){s->local[p->face_vertices[p->face_first[f] + j]], TRACE_LABEL(0, j)};
    return true;
}

/* A lit face: the external reflection leaves at once; the refracted beam is traced. */
void trace_enter_face(trace_tracer *tr, int f, vec3 light, double flux)
{
    vec3 nf = tr->poly->face_planes[f].normal;
    vec3 s_axis;
    vec3 dummy;
    cross_section_basis(light, &s_axis, &dummy);
    split sp;
    fresnel_split(tr, flux, optics_stokes_unpolarized(1.0), s_axis, light, nf, 1.0, tr->n_in, &sp);
    int first;
    if (!push_face_polygon(tr, f, &first))
        return;
    int k = tr->poly->face_vertex_count[f];
    tr->s->path[0] = (trace_event){f, 'R'};
    if (too_small(tr, sp.flux_r))
        cut(tr, sp.flux_r, &tr->st->cut_by_flux);
    else if (budget_spent(tr))
        cut(tr, sp.flux_r, &tr->st->cut_by_budget);
    else if (!emit_beam(tr, tr->s->vtx + first, k, reflect_dir(light, nf), sp.flux_r, sp.pol_r, 0.0,
                        1))
        return;
    tr->s->path[0] = (trace_event){f, 'T'};
    inner_beam b = {.face = f,
                    .count = k,
                    .key = path_key(tr->s->seed_root, f),
                    .dir = refract_dir(light, nf, 1.0 / tr->n_in, sp.cos_t),
                    .s_axis = sp.s_axis,
                    .flux = sp.flux_t,
                    .pol = sp.pol_t};
    trace_scratch *s = tr->s;
    if (too_small(tr, sp.flux_t)) {
        cut(tr, sp.flux_t, &tr->st->cut_by_flux);
    } else if (trace_grow((void **)&s->pts, &s->pt_capacity, (long)s->pt_count + k,
                          sizeof *s->pts)) {
        cross_section_basis(b.dir, &b.e1, &b.e2);
        trace_pt2 *p = s->pts + s->pt_count;
        beam_cross_section(s->vtx + first, k, b.e1, b.e2, p);
        /* Without absorption the integral is the area, as for the pieces (piece_integrals). */
        b.area = trace_polygon_area(p, k);
        b.whole = tr->kappa > 0.0 ? trace_polygon_transmitted(p, k, tr->kappa, b.path, NULL)
                                  : b.area;
        propagate(tr, &b);
    } else {
        trace_out_of_memory(tr);
    }
    s->vtx_count = first;
}
