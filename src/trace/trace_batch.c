/* Batches (DESIGN §4.4): exit beams of one caster with one path signature in consecutive
 * wavelength samples, with matched vertices.
 *
 * Each polygon edge carries the label of the constraint that made it (an edge of the entry
 * face, or an edge of a face met later along the path). All polygons of a batch lie on the
 * same exit face and are counter-clockwise there, so their labels come in the same cyclic
 * order; the batch's label cycle is the union of the samples' cycles, merged at their common
 * labels and by edge angle in between. A polygon lacking a label gets a zero-length edge
 * there: its matched vertex repeats the vertex where the next present edge starts. So every
 * matched polygon is its beam's own polygon with some vertices repeated, nothing invented. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "common/blend_convex.h"
#include "trace/trace_internal.h"

/* Edge directions are compared by a pseudo-angle: a monotone map of the angle onto [0, 4)
 * (the "diamond angle"), exact for ordering and free of atan2. */
static const double full_turn = 4.0;

static double pseudo_angle(double x, double y)
{
    double l1 = fabs(x) + fabs(y);
    if (!(l1 > 0.0))
        return 0.0;
    double t = y / l1; /* sin-like in [−1, 1] */
    return x >= 0.0 ? (y >= 0.0 ? t : 4.0 + t) : 2.0 - t;
}

/* FNV-1a over the caster and the events: a fast first key for the sort. */
static uint64_t signature_hash(const trace_result *r, const trace_beam *b)
{
    uint64_t h = 1469598103934665603ull;
    h = trace_fnv1a(h, (uint32_t)b->caster);
    for (int i = 0; i < b->event_count; i++) {
        const trace_event *e = &r->events[b->event_first + i];
        h = trace_fnv1a(trace_fnv1a(h, (uint32_t)e->face), (uint32_t)e->kind);
    }
    return h;
}

static int compare_signature(const trace_result *r, const trace_beam *a, const trace_beam *b)
{
    if (a->caster != b->caster)
        return a->caster < b->caster ? -1 : 1;
    if (a->event_count != b->event_count)
        return a->event_count < b->event_count ? -1 : 1;
    for (int i = 0; i < a->event_count; i++) {
        const trace_event *x = &r->events[a->event_first + i], *y = &r->events[b->event_first + i];
        if (x->face != y->face)
            return x->face < y->face ? -1 : 1;
        if (x->kind != y->kind)
            return x->kind < y->kind ? -1 : 1;
    }
    return 0;
}

static int compare_beams(const trace_result *r, const uint64_t *hash, int32_t i, int32_t j)
{
    if (hash[i] != hash[j])
        return hash[i] < hash[j] ? -1 : 1;
    int c = compare_signature(r, &r->beams[i], &r->beams[j]);
    if (c != 0)
        return c;
    if (r->beams[i].sample != r->beams[j].sample)
        return r->beams[i].sample < r->beams[j].sample ? -1 : 1;
    return (i > j) - (i < j);
}

/* Sorts the beam indices 0..n−1 into a by compare_beams. A stable radix sort (4 passes of 8
 * bits) of key = the hash's high half << 32 | index orders them by that half, reading the keys
 * in sequence; each run it leaves equal, a few beams long (one path's samples), is then put in
 * order by the full comparison. */
static void sort_beams(const trace_result *r, const uint64_t *hash, uint64_t *key, uint64_t *tmp,
                       int32_t *a, int n)
{
    for (int i = 0; i < n; i++)
        key[i] = (hash[i] & 0xffffffff00000000ull) | (uint32_t)i;
    for (int shift = 32; shift < 64 && n > 1; shift += 8) {
        int count[257] = {0};
        for (int i = 0; i < n; i++)
            count[((key[i] >> shift) & 0xff) + 1]++;
        if (count[((key[0] >> shift) & 0xff) + 1] == n)
            continue; /* every key has this digit */
        for (int d = 0; d < 256; d++)
            count[d + 1] += count[d];
        for (int i = 0; i < n; i++)
            tmp[count[(key[i] >> shift) & 0xff]++] = key[i];
        uint64_t *t = key;
        key = tmp;
        tmp = t;
    }
    for (int i = 0; i < n; i++)
        a[i] = (int32_t)(uint32_t)key[i];
    for (int i = 1; i < n; i++) {
        int32_t x = a[i];
        int k = i;
        while (k > 0 && hash[a[k - 1]] >> 32 == hash[x] >> 32 &&
               compare_beams(r, hash, a[k - 1], x) > 0) {
            a[k] = a[k - 1];
            k--;
        }
        a[k] = x;
    }
}

static int find_label(const int32_t *l, int n, int32_t label)
{
    for (int i = 0; i < n; i++)
        if (l[i] == label)
            return i;
    return -1;
}

/* A right-handed frame (u, w, n) of the plane with unit normal n. */
static void plane_frame(vec3 n, vec3 *u, vec3 *w)
{
    vec3 a = fabs(n.x) < 0.6 ? vec3_make(1, 0, 0) : vec3_make(0, 1, 0);
    *u = vec3_normalize(vec3_sub(a, vec3_scale(n, vec3_dot(a, n))));
    *w = vec3_cross(n, *u);
}

/* In-plane frame of a polygon's plane, from its Newell normal (outward for our polygons). */
static void polygon_frame(const vec3 *v, int n, vec3 *u, vec3 *w)
{
    vec3 nn = {0, 0, 0}; /* the first and last terms of the fan are exactly zero */
    for (int i = 1; i + 1 < n; i++)
        nn = vec3_add(nn, vec3_cross(vec3_sub(v[i], v[0]), vec3_sub(v[i + 1], v[0])));
    plane_frame(vec3_normalize(nn), u, w);
}

/* The in-plane frame of the batch's first beam, in which edge angles are compared. */
static void batch_frame(const trace_result *r, int first, vec3 *u, vec3 *w)
{
    const trace_beam *b0 = &r->beams[first];
    polygon_frame(r->vertices + b0->vertex_first, b0->vertex_count, u, w);
}

/* Offset of pseudo-angle a from base, in [0, 4). */
static double angle_from(double a, double base)
{
    double t = a - base;
    return t < 0.0 ? t + full_turn : t;
}

typedef struct cycle {
    int32_t *label;
    double *angle;
    int count;
} cycle;

/* The union of two label cycles ordered by edge angle alone (no common label, or orders
 * that disagree); insertion sort, the cycles are short. */
static void merge_by_angle(const cycle *m, const cycle *b, cycle *out)
{
    out->count = 0;
    for (int pass = 0; pass < 2; pass++) {
        const cycle *c = pass == 0 ? m : b;
        for (int i = 0; i < c->count; i++) {
            if (pass == 1 && find_label(m->label, m->count, c->label[i]) >= 0)
                continue;
            int k = out->count++;
            while (k > 0 && out->angle[k - 1] > c->angle[i]) {
                out->label[k] = out->label[k - 1];
                out->angle[k] = out->angle[k - 1];
                k--;
            }
            out->label[k] = c->label[i];
            out->angle[k] = c->angle[i];
        }
    }
}

static void push_entry(cycle *out, int32_t label, double angle)
{
    out->label[out->count] = label;
    out->angle[out->count++] = angle;
}

/* Merges the gap after common label c: m entries [mi, mj), b entries [bi, bj) (cyclic
 * offsets from the starts m0, b0), each ordered by its angle from its own polygon's c. */
static void merge_gap(const cycle *m, int m0, int mi, int mj, double mc, const cycle *b, int b0,
                      int bi, int bj, double bc, cycle *out)
{
    while (mi < mj || bi < bj) {
        int km = (m0 + mi) % m->count, kb = (b0 + bi) % b->count;
        bool take_m =
            bi >= bj || (mi < mj && angle_from(m->angle[km], mc) <= angle_from(b->angle[kb], bc));
        if (take_m)
            push_entry(out, m->label[km], m->angle[km]), mi++;
        else
            push_entry(out, b->label[kb], b->angle[kb]), bi++;
    }
}

/* out = m ∪ b as one cycle; false when their common labels come in different orders. */
static bool merge_at_common(const cycle *m, const cycle *b, int m0, int b0, cycle *out)
{
    out->count = 0;
    int pm = 0, pb = 0;
    while (pm < m->count) {
        int km = (m0 + pm) % m->count, kb = (b0 + pb) % b->count;
        if (pb >= b->count || b->label[kb] != m->label[km])
            return false;
        double mc = m->angle[km], bc = b->angle[kb];
        push_entry(out, b->label[kb], b->angle[kb]);
        int mi = ++pm, bi = ++pb;
        while (pm < m->count && find_label(b->label, b->count, m->label[(m0 + pm) % m->count]) < 0)
            pm++;
        while (pb < b->count && find_label(m->label, m->count, b->label[(b0 + pb) % b->count]) < 0)
            pb++;
        if ((pm == m->count) != (pb == b->count))
            return false;
        merge_gap(m, m0, mi, pm, mc, b, b0, bi, pb, bc, out);
    }
    return pb == b->count;
}

/* True when sub's labels occur in big in the same cyclic order. */
static bool keeps_order(const cycle *big, const cycle *sub)
{
    int start = find_label(big->label, big->count, sub->label[0]), last = 0;
    for (int i = 1; i < sub->count; i++) {
        int at = find_label(big->label, big->count, sub->label[i]);
        int offset = (at - start + big->count) % big->count;
        if (at < 0 || offset <= last)
            return false;
        last = offset;
    }
    return start >= 0;
}

/* The offset j with b->label[i] = m->label[(j + i) mod count] for every i, when b's labels are
 * m's turned (the usual case: neighbouring samples' polygons have the same edges); else -1. */
static int rotation_of(const int32_t *m, const int32_t *b, int count)
{
    int j = find_label(m, count, b[0]);
    if (j < 0)
        return -1;
    for (int i = 1, k = j + 1; i < count; i++, k++) {
        if (k == count)
            k = 0;
        if (m[k] != b[i])
            return -1;
    }
    return j;
}

/* out = m ∪ b, keeping both cyclic orders; false when no such cycle was found (the labels
 * of two samples disagree about the order of their edges). */
static bool merge_cycles(const cycle *m, const cycle *b, cycle *out)
{
    bool merged = false;
    for (int i = 0; i < b->count && !merged; i++) {
        int j = find_label(m->label, m->count, b->label[i]);
        if (j >= 0) {
            if (!merge_at_common(m, b, j, i, out))
                merge_by_angle(m, b, out);
            merged = true;
        }
    }
    if (!merged)
        merge_by_angle(m, b, out);
    return keeps_order(out, m) && keeps_order(out, b);
}

/* The label cycle of one beam, its edge angles not yet set (beam_angles). */
static void beam_labels(const int32_t *labels, const trace_beam *b, cycle *out)
{
    out->count = b->vertex_count;
    memcpy(out->label, labels + b->vertex_first, sizeof *out->label * (size_t)b->vertex_count);
}

/* The edge angles of beam b's cycle in the plane frame (u, w). */
static void beam_angles(const trace_result *r, const trace_beam *b, vec3 u, vec3 w, cycle *out)
{
    const vec3 *v = r->vertices + b->vertex_first;
    int n = b->vertex_count;
    for (int i = 0; i < n; i++) {
        vec3 e = vec3_sub(v[i + 1 < n ? i + 1 : 0], v[i]);
        out->angle[i] = pseudo_angle(vec3_dot(e, u), vec3_dot(e, w));
    }
}

/* For each label of the batch cycle, the beam's vertex that starts it, or where it lacks the
 * label, the vertex that starts the next edge it has (a zero-length edge). */
static void match_vertices(const int32_t *beam_labels, int n, const cycle *m, int32_t *match)
{
    int turn = n == m->count ? rotation_of(beam_labels, m->label, n) : -1;
    if (turn >= 0) { /* the beam has every label, in the cycle's order: no repeats */
        for (int k = 0; k < n; k++)
            match[k] = turn + k < n ? turn + k : turn + k - n;
        return;
    }
    int any = -1;
    for (int k = 0; k < m->count; k++) {
        match[k] = find_label(beam_labels, n, m->label[k]);
        if (match[k] >= 0)
            any = k;
    }
    int carry = match[any];
    for (int step = 1; step < m->count; step++) {
        int k = (any - step + m->count) % m->count;
        if (match[k] >= 0)
            carry = match[k];
        else
            match[k] = carry;
    }
}


/* The matched polygons of a batch in 2-D, into flat: on the receiving plane when every beam
 * reaches it (that is where the GPU blends them), else on the exit face. (pu, pw) is the
 * plane_frame of the plane's normal. */
static void flatten_batch(const trace_result *r, const trace_batch *tb, const scene_plane *plane,
                          vec3 pu, vec3 pw, double *flat)
{
    bool on_plane = true;
    for (int s = 0; s < tb->sample_count; s++)
        on_plane = on_plane && r->beams[tb->beam_first + s].reaches_plane;
    vec3 u = {0, 0, 0}, w = u;
    if (!on_plane)
        batch_frame(r, tb->beam_first, &u, &w);
    vec3 pn = plane->normal;
    for (int s = 0; s < tb->sample_count; s++) {
        const trace_beam *b = &r->beams[tb->beam_first + s];
        double inv = on_plane ? 1.0 / vec3_dot(pn, b->dir) : 0.0;
        for (int k = 0; k < tb->vertex_count; k++) {
            vec3 p = r->batch_vertices[tb->vertex_first + s * tb->vertex_count + k];
            double *out = flat + 2 * (s * tb->vertex_count + k);
            if (on_plane) {
                p = vec3_madd(p, b->dir, (plane->d - vec3_dot(pn, p)) * inv);
                out[0] = vec3_dot(p, pu), out[1] = vec3_dot(p, pw);
            } else {
                out[0] = vec3_dot(p, u), out[1] = vec3_dot(p, w);
            }
        }
    }
}

long trace_nonconvex_blends(const trace_result *r, const scene_plane *plane)
{
    long most = 0, count = 0;
    for (int i = 0; i < r->batch_count; i++) {
        long need = 2L * r->batches[i].sample_count * r->batches[i].vertex_count;
        most = need > most ? need : most;
    }
    double *flat = most > 0 ? malloc(sizeof *flat * (size_t)most) : NULL;
    if (most > 0 && !flat)
        return -1;
    vec3 pu, pw;
    plane_frame(plane->normal, &pu, &pw);
    for (int i = 0; i < r->batch_count; i++) {
        const trace_batch *tb = &r->batches[i];
        if (tb->sample_count < 2)
            continue;
        flatten_batch(r, tb, plane, pu, pw, flat);
        int m = tb->vertex_count;
        for (int s = 0; s + 1 < tb->sample_count; s++)
            count += !blend_convex(flat + 2 * s * m, flat + 2 * (s + 1) * m, m);
    }
    free(flat);
    return count;
}

typedef struct batcher {
    trace_result *r;
    trace_scratch *s;
    const int32_t *labels;
} batcher;

static bool reserve(batcher *bt, int count, long total)
{
    trace_scratch *s = bt->s;
    trace_result *r = bt->r;
    int cap_angle = s->merged_capacity;
    return trace_grow((void **)&s->merged, &s->merged_capacity, 3 * total, sizeof *s->merged) &&
           trace_grow((void **)&s->merged_angle, &cap_angle, s->merged_capacity,
                      sizeof *s->merged_angle) &&
           trace_grow((void **)&s->match, &s->match_capacity, total, sizeof *s->match) &&
           trace_grow((void **)&r->batches, &r->batch_capacity, (long)r->batch_count + 1,
                      sizeof *r->batches) &&
           trace_grow((void **)&r->batch_vertices, &r->batch_vertex_capacity,
                      (long)r->batch_vertex_count + (long)count * total,
                      sizeof *r->batch_vertices);
}

/* The union label cycle of beams [first, first + count), in cyc (storage at s->merged).
 * Stops before a beam whose order cannot be merged; returns how many beams it took. A beam
 * whose labels are the cycle's turned leaves it as that beam's own cycle (what merge_cycles
 * makes of it), so edge angles are only formed where two cycles really differ. */
static int batch_cycle(batcher *bt, int first, int count, long total, cycle *cyc)
{
    trace_scratch *s = bt->s;
    const trace_result *r = bt->r;
    cycle m = {s->merged, s->merged_angle, 0},
          tmp = {s->merged + total, s->merged_angle + total, 0};
    cycle b = {s->merged + 2 * total, s->merged_angle + 2 * total, 0};
    vec3 u = {0, 0, 0}, w = u;
    bool framed = false;
    int m_beam = first; /* m is this beam's cycle, angles unset; -1: m has its angles */
    beam_labels(bt->labels, &r->beams[first], &m);
    int taken = 1;
    for (; taken < count; taken++) {
        const trace_beam *nb = &r->beams[first + taken];
        beam_labels(bt->labels, nb, &b);
        if (m.count == b.count && rotation_of(m.label, b.label, b.count) >= 0) {
            cycle t = m;
            m = b, b = t;
            m_beam = first + taken;
            continue;
        }
        if (!framed)
            batch_frame(r, first, &u, &w), framed = true;
        if (m_beam >= 0)
            beam_angles(r, &r->beams[m_beam], u, w, &m), m_beam = -1;
        beam_angles(r, nb, u, w, &b);
        if (!merge_cycles(&m, &b, &tmp))
            break;
        cycle t = m;
        m = tmp, tmp = t;
    }
    *cyc = m;
    return taken;
}

/* One batch from beams [first, first + count), which share caster and path in consecutive
 * samples. Returns the number of beams it took (all of them unless two neighbours' edge
 * orders disagree: the run is then split there and both sides get virtual black ends), or
 * 0 when out of memory. */
static int build_batch(batcher *bt, int first, int count)
{
    trace_result *r = bt->r;
    trace_scratch *s = bt->s;
    long total = 0;
    for (int i = 0; i < count; i++)
        total += r->beams[first + i].vertex_count;
    if (!reserve(bt, count, total))
        return 0;
    cycle m;
    count = batch_cycle(bt, first, count, total, &m);
    trace_batch *tb = &r->batches[r->batch_count];
    *tb = (trace_batch){.sample_first = r->beams[first].sample,
                        .sample_count = count,
                        .vertex_count = m.count,
                        .vertex_first = r->batch_vertex_count,
                        .beam_first = first};
    for (int i = 0; i < count; i++) {
        trace_beam *b = &r->beams[first + i];
        match_vertices(bt->labels + b->vertex_first, b->vertex_count, &m, s->match);
        for (int k = 0; k < m.count; k++)
            r->batch_vertices[r->batch_vertex_count++] = r->vertices[b->vertex_first + s->match[k]];
        b->batch = r->batch_count;
    }
    r->batch_count++;
    return count;
}

/* Puts beam order[i] at position i for every i, in place: each cycle of the permutation is
 * followed once, each beam moved once. Uses order up (it ends as the identity). */
static void permute_beams(trace_beam *beams, int32_t *order, int n)
{
    for (int i = 0; i < n; i++) {
        if (order[i] == i)
            continue;
        trace_beam first = beams[i];
        for (int j = i;;) {
            int k = order[j];
            order[j] = j;
            if (k == i) {
                beams[j] = first;
                break;
            }
            beams[j] = beams[k];
            j = k;
        }
    }
}

static bool sort_into_groups(batcher *bt)
{
    trace_result *r = bt->r;
    trace_scratch *s = bt->s;
    /* order, hash and the keys share order_capacity: each grows to it from the old one */
    int n = r->beam_count, old = s->order_capacity, cap_hash = old, cap_keys = old,
        cap_keys_tmp = old;
    if (!trace_grow((void **)&s->order, &s->order_capacity, n, sizeof *s->order) ||
        !trace_grow((void **)&s->hash, &cap_hash, s->order_capacity, sizeof *s->hash) ||
        !trace_grow((void **)&s->keys, &cap_keys, s->order_capacity, sizeof *s->keys) ||
        !trace_grow((void **)&s->keys_tmp, &cap_keys_tmp, s->order_capacity,
                    sizeof *s->keys_tmp))
        return false;
    for (int i = 0; i < n; i++)
        s->hash[i] = signature_hash(r, &r->beams[i]);
    sort_beams(r, s->hash, s->keys, s->keys_tmp, s->order, n);
    permute_beams(r->beams, s->order, n);
    return true;
}

/* Beams batched between two calls of desc->progress. */
#define BATCH_REPORT_BEAMS 16384

static void batch_report(const trace_desc *desc, const trace_result *r, int done)
{
    if (desc->progress)
        desc->progress(desc->progress_user, TRACE_PROGRESS_BATCHING, r->stats.min_flux,
                       (double)done / (double)r->beam_count);
}

cx_status trace_build_batches(trace_result *r, const int32_t *labels, const trace_desc *desc,
                              cx_diag *d)
{
    batcher bt = {.r = r, .s = r->scratch, .labels = labels};
    if (r->beam_count == 0)
        return CX_OK;
    batch_report(desc, r, 0);
    if (!sort_into_groups(&bt))
        return diag_fail(d, CX_RUNTIME, "trace: out of memory sorting %d beams", r->beam_count);
    for (int i = 0, next = BATCH_REPORT_BEAMS; i < r->beam_count;) {
        if (i >= next) {
            batch_report(desc, r, i);
            next += BATCH_REPORT_BEAMS;
        }
        int j = i + 1;
        while (j < r->beam_count && r->beams[j].sample == r->beams[j - 1].sample + 1 &&
               compare_signature(r, &r->beams[j], &r->beams[i]) == 0)
            j++;
        int taken = build_batch(&bt, i, j - i);
        if (taken == 0)
            return diag_fail(d, CX_RUNTIME, "trace: out of memory building batches");
        if (taken < j - i)
            r->stats.batch_splits++;
        i += taken;
    }
    return CX_OK;
}
