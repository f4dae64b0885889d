/* The parallel run, on one thread too: the casters' faces go to worker threads one at a time,
 * each to the first worker free (an atomic counter), which traces the face's (caster, sample,
 * face) pairs in sample order. The first worker, the calling thread, traces into the run's own
 * result and scratch; each other worker has a result and scratch of its own (kept in the run's
 * scratch between runs), whose beams are appended to the run's, in whatever order they were
 * traced: trace_build_batches sorts the beams by caster, path and sample, which no two beams
 * share, so the beams, paths and batches are the same on any number of threads, whichever
 * worker traced what. Taking faces as they come keeps every worker busy to the end,
 * also when other work (a CPU device's rendering, a display server) takes a core for part of
 * the run. On casters of many faces the workers take runs of faces: one atomic step per face,
 * on a counter the cores pass back and forth, would cost more than the faces' few beams. */
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "trace/trace_internal.h"

/* A worker takes runs of faces such that there are at least this many runs per worker. */
#define TRACE_RUNS_PER_WORKER 64

/* The faces of all casters, numbered in caster order, which the workers take. */
typedef struct face_queue {
    long faces;
    long run;                /* faces taken at a time */
    long *caster_face_first; /* [caster_count + 1]: number of caster c's first face */
    atomic_long next;        /* the next face to take */
    trace_shared_budget budget; /* with more than one worker */
} face_queue;

/* On cache lines of its own, like its result: the tracer's sums change at every beam. */
typedef struct worker {
    _Alignas(TRACE_CACHE_LINE) trace_tracer tr;
    vec3 light;
    double e;
    face_queue *queue;
    pthread_t id;
    bool reports; /* the calling thread's worker: reports progress */
} worker;

/* A worker takes a caster's face with all its samples at a time, in sample order: the beams
 * of the later samples take the paths of the first, and find in the worker's seed cache where
 * those left (trace_beam.c), as they do on one thread. */
static void *work(void *arg)
{
    worker *w = arg;
    face_queue *q = w->queue;
    int c = -1, samples = w->tr.desc->samples->count;
    for (;;) {
        long first = atomic_fetch_add(&q->next, q->run);
        long end = first + q->run < q->faces ? first + q->run : q->faces;
        for (long u = first; u < end && w->tr.status == CX_OK; u++) {
            while (u >= q->caster_face_first[c + 1])
                c++;
            if (c != w->tr.caster && !trace_begin_caster(&w->tr, c))
                return NULL;
            int f = (int)(u - q->caster_face_first[c]);
            for (int k = 0; k < samples && w->tr.status == CX_OK; k++)
                trace_pair(&w->tr, k, f, w->light, w->e);
        }
        if (w->reports)
            trace_report(&w->tr, (double)end / (double)q->faces);
        if (end >= q->faces || w->tr.status != CX_OK)
            return NULL;
    }
}

/* A worker's tracer: tr's settings, with the budget shared among several workers (q->budget),
 * and result r: the run's own (tr's, for the first worker) or the worker's. Together the
 * workers then keep at most what one thread would, and each other one's unpublished beams
 * (fewer than TRACE_PUBLISH_BEAMS); once they reach the budget, the run is redone in order
 * (trace_parallel). */
static bool prepare(trace_tracer *tr, worker *w, trace_result *r, face_queue *q, int threads)
{
    if (!r->scratch && !(r->scratch = calloc(1, sizeof *r->scratch)))
        return false;
    if (r != tr->r) /* the run's own was emptied by trace_pass */
        trace_reset_result(r);
    trace_scratch *s = r->scratch;
    if (!trace_grow((void **)&s->path, &s->path_capacity, tr->depth + 2L, sizeof *s->path))
        return false;
    w->tr = *tr;
    w->tr.r = r, w->tr.s = s, w->tr.st = &r->stats;
    w->tr.caster = -1; /* no caster set up yet */
    w->tr.shared = threads > 1 ? &q->budget : NULL;
    w->tr.published_beams = w->tr.published_bytes = 0;
    w->tr.incident = w->tr.exit = w->tr.on_plane = w->tr.absorbed = w->tr.cutoff =
        (trace_sum){0};
    return true;
}

static void add_sum(trace_sum *to, const trace_sum *from)
{
    trace_sum_add(to, from->sum);
    trace_sum_add(to, from->comp);
}

/* Adds a worker's energy sums to tr's, and its counts unless it counted into tr's stats (the
 * first worker, tracing into the run's result). */
static void add_counts(trace_tracer *tr, const trace_tracer *w)
{
    add_sum(&tr->incident, &w->incident);
    add_sum(&tr->exit, &w->exit);
    add_sum(&tr->on_plane, &w->on_plane);
    add_sum(&tr->absorbed, &w->absorbed);
    add_sum(&tr->cutoff, &w->cutoff);
    if (w->st == tr->st)
        return;
    trace_stats *a = tr->st;
    const trace_stats *b = w->st;
    a->cut_by_depth += b->cut_by_depth;
    a->cut_by_flux += b->cut_by_flux;
    a->cut_by_budget += b->cut_by_budget;
    a->budget_flux += b->budget_flux;
    a->depth_flux += b->depth_flux;
    a->dim_flux += b->dim_flux;
    a->sliver_flux += b->sliver_flux;
    a->cut_by_sliver += b->cut_by_sliver;
    a->missed_plane += b->missed_plane;
    a->flood_fallbacks += b->flood_fallbacks;
    a->uncovered_flux += b->uncovered_flux;
}

/* Appends a worker's beams with their polygons, labels and paths to tr's result: its
 * polygons and paths in one piece each, after tr's. */
static bool append_beams(trace_tracer *tr, const trace_result *from)
{
    trace_result *r = tr->r;
    if (from->beam_count == 0) /* its storage may never have been allocated */
        return true;
    if (!trace_grow((void **)&r->beams, &r->beam_capacity, (long)r->beam_count + from->beam_count,
                    sizeof *r->beams) ||
        !trace_grow((void **)&r->vertices, &r->vertex_capacity,
                    (long)r->vertex_count + from->vertex_count, sizeof *r->vertices) ||
        !trace_grow((void **)&tr->s->labels, &tr->s->label_capacity,
                    (long)r->vertex_count + from->vertex_count, sizeof *tr->s->labels) ||
        !trace_grow((void **)&r->events, &r->event_capacity,
                    (long)r->event_count + from->event_count, sizeof *r->events))
        return trace_out_of_memory(tr);
    memcpy(r->vertices + r->vertex_count, from->vertices,
           sizeof *r->vertices * (size_t)from->vertex_count);
    memcpy(tr->s->labels + r->vertex_count, from->scratch->labels,
           sizeof *tr->s->labels * (size_t)from->vertex_count);
    memcpy(r->events + r->event_count, from->events, sizeof *r->events * (size_t)from->event_count);
    for (int i = 0; i < from->beam_count; i++) {
        trace_beam b = from->beams[i];
        b.vertex_first += r->vertex_count, b.event_first += r->event_count;
        r->beams[r->beam_count + i] = b;
    }
    r->beam_count += from->beam_count;
    r->vertex_count += from->vertex_count;
    r->event_count += from->event_count;
    return true;
}

/* The other workers' beams appended to the run's result, which the first worker traced into,
 * and every worker's sums and counts into tr's. The beams stay in the order the workers traced
 * them (face by face, sample by sample within a face) until trace_build_batches sorts them by
 * what they are. */
static void merge(trace_tracer *tr, const worker *w, int threads)
{
    for (int k = 1; k < threads && tr->status == CX_OK; k++)
        append_beams(tr, w[k].tr.r);
    for (int k = 0; k < threads; k++)
        add_counts(tr, &w[k].tr);
}

/* The results of the workers after the first: s->workers[0 .. threads − 2]. */
static bool reserve_workers(trace_scratch *s, int threads)
{
    int others = threads - 1;
    if (s->worker_count >= others)
        return true;
    trace_worker_result *more = aligned_alloc(TRACE_CACHE_LINE, sizeof *more * (size_t)others);
    if (!more)
        return false;
    for (int k = 0; k < others; k++)
        more[k] = k < s->worker_count ? s->workers[k] : (trace_worker_result){0};
    free(s->workers);
    s->workers = more;
    s->worker_count = others;
    return true;
}

/* Runs the workers, the calling thread as worker 0 (and as any that could not start). */
static void run(worker *w, int threads)
{
    bool started[TRACE_MAX_THREADS] = {false};
    for (int k = 1; k < threads; k++)
        started[k] = pthread_create(&w[k].id, NULL, work, &w[k]) == 0;
    work(&w[0]);
    for (int k = 1; k < threads; k++)
        if (started[k])
            pthread_join(w[k].id, NULL);
        else
            work(&w[k]);
}

/* Numbers the faces: caster c's face f is caster_face_first[c] + f. */
static bool make_queue(const trace_desc *desc, int threads, face_queue *q)
{
    const scene *sc = desc->scene;
    *q = (face_queue){0};
    q->caster_face_first = malloc((size_t)(sc->caster_count + 1) * sizeof *q->caster_face_first);
    if (!q->caster_face_first)
        return false;
    for (int c = 0; c < sc->caster_count; c++) {
        q->caster_face_first[c] = q->faces;
        q->faces += sc->casters[c].poly.face_count;
    }
    q->caster_face_first[sc->caster_count] = q->faces;
    q->run = q->faces / ((long)threads * TRACE_RUNS_PER_WORKER);
    q->run = q->run > 1 ? q->run : 1;
    atomic_init(&q->next, 0);
    atomic_init(&q->budget.beams, 0);
    atomic_init(&q->budget.bytes, 0);
    return true;
}

bool trace_parallel(trace_tracer *tr, int threads, vec3 light, double e, bool give_up)
{
    worker w[TRACE_MAX_THREADS];
    face_queue q;
    if (!make_queue(tr->desc, threads, &q) || !reserve_workers(tr->s, threads)) {
        free(q.caster_face_first);
        return trace_out_of_memory(tr);
    }
    for (int k = 0; k < threads; k++) {
        w[k].light = light, w[k].e = e, w[k].queue = &q, w[k].reports = k == 0;
        trace_result *r = k == 0 ? tr->r : &tr->s->workers[k - 1].r;
        if (!prepare(tr, &w[k], r, &q, threads)) {
            free(q.caster_face_first);
            return trace_out_of_memory(tr);
        }
    }
    run(w, threads);
    long beams = 0, bytes = 0;
    bool whole = true;
    for (int k = 0; k < threads; k++) {
        if (w[k].tr.status != CX_OK)
            tr->status = w[k].tr.status;
        beams += w[k].tr.r->beam_count;
        bytes += trace_kept_bytes(w[k].tr.r);
        whole = whole && w[k].tr.st->cut_by_budget == 0;
    }
    /* The workers counted their own beams and what the others had published against the
     * budget, never more than all kept: if together they kept less than the budget (the bytes
     * add up as the beams do), none cut any, and the run on one thread would have found the
     * budget unspent at every beam, and cut nothing either. A lone worker traced the pairs in
     * that run's order, with the whole budget. More beams than the budget holds means the run
     * in order cuts the ones past it: to know that is enough with give_up. */
    bool ok = tr->status == CX_OK &&
              (threads == 1 || (whole && beams < tr->max_beams && bytes < tr->max_bytes));
    if (ok)
        merge(tr, w, threads);
    if (!ok && give_up && tr->status == CX_OK && beams > tr->max_beams) {
        for (int k = 0; k < threads; k++)
            add_counts(tr, &w[k].tr);
        tr->st->cut_by_budget += tr->st->cut_by_budget == 0;
        ok = true;
    }
    free(q.caster_face_first);
    return ok && tr->status == CX_OK;
}

int trace_cpu_count(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > TRACE_MAX_THREADS ? TRACE_MAX_THREADS : (int)n;
}
