/* Storage of the tracer: growable arrays, freeing, path strings. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>

#include "trace/trace_internal.h"

bool trace_grow_slow(void **p, int *cap, long need, size_t size)
{
    if (need <= *cap)
        return true;
    if (need > INT_MAX / 2 || (size_t)need > SIZE_MAX / 2 / size)
        return false;
    long n = *cap > 0 ? *cap : 64;
    while (n < need)
        n *= 2;
    void *q = realloc(*p, (size_t)n * size);
    if (!q)
        return false;
    *p = q;
    *cap = (int)n;
    return true;
}

static void scratch_free(trace_scratch *s)
{
    if (!s)
        return;
    for (int k = 0; k < s->worker_count; k++)
        trace_result_free(&s->workers[k].r);
    free(s->workers);
    free(s->pieces);
    free(s->plane_d);
    free(s->face_centre);
    free(s->radial);
    free(s->seed_keys);
    free(s->seed_faces);
    free(s->neighbour);
    free(s->edge_out);
    free(s->edge_offset);
    free(s->edges);
    free(s->edge_start);
    free(s->stamp);
    free(s->vstamp);
    free(s->queue);
    free(s->face_radius);
    free(s->pts);
    free(s->vtx);
    free(s->clip_a);
    free(s->clip_b);
    free(s->proj);
    free(s->face_xy);
    free(s->local);
    free(s->path);
    free(s->labels);
    free(s->order);
    free(s->hash);
    free(s->keys);
    free(s->keys_tmp);
    free(s->merged);
    free(s->match);
    free(s->merged_angle);
    free(s);
}

void trace_result_free(trace_result *r)
{
    if (!r)
        return;
    free(r->beams);
    free(r->vertices);
    free(r->events);
    free(r->batches);
    free(r->batch_vertices);
    scratch_free(r->scratch);
    *r = (trace_result){0};
}

const char *trace_path_string(const trace_result *r, const trace_beam *b, char *buf, int size)
{
    if (size <= 0)
        return buf;
    buf[0] = '\0';
    int used = 0;
    for (int i = 0; i < b->event_count && used < size - 1; i++) {
        const trace_event *e = &r->events[b->event_first + i];
        int w = snprintf(buf + used, (size_t)(size - used), "%s%c%d", i ? " " : "", (char)e->kind,
                         (int)e->face);
        if (w < 0)
            break;
        used += w;
    }
    return buf;
}
