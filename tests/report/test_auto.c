/* --wavelengths auto: the chosen N keeps the measured move between neighbouring samples'
 * polygons within the tolerance when traced at that N (an independent measurement by brute
 * force over every batch), halving the tolerance about doubles N, and a scene where nothing
 * depends on λ gets one sample. */
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "models.h"
#include "report/report.h"

typedef struct pair {
    double move, flux;
} pair;

static int by_move(const void *a, const void *b)
{
    double x = ((const pair *)a)->move, y = ((const pair *)b)->move;
    return (x > y) - (x < y);
}

static vec3 hit(const scene_plane *pl, vec3 p, vec3 dir)
{
    double t = (pl->d - vec3_dot(pl->normal, p)) / vec3_dot(pl->normal, dir);
    return vec3_madd(p, dir, t);
}

/* Flux-weighted 90 % quantile over neighbouring pairs of the largest vertex move, world units
 * (the move is measured in 3-D on the plane: the same length as in plane coordinates). */
static double measured_move(const scene *s, int n)
{
    optics_samples smp = {0};
    trace_result r = {0};
    cx_diag d = {0};
    CHECK(optics_samples_init(&smp, &(optics_samples_desc){.count = n}, &d) == CX_OK);
    CHECK(trace_run(&(trace_desc){.scene = s, .samples = &smp}, &r, &d) == CX_OK);
    pair *p = calloc((size_t)r.beam_count + 1, sizeof *p);
    long np = 0;
    double total = 0.0;
    for (int b = 0; b < r.batch_count; b++) {
        const trace_batch *bt = &r.batches[b];
        for (int k = 0; k + 1 < bt->sample_count; k++) {
            const trace_beam *b0 = &r.beams[bt->beam_first + k], *b1 = b0 + 1;
            if (!b0->reaches_plane || !b1->reaches_plane)
                continue;
            double m = 0.0;
            for (int i = 0; i < bt->vertex_count; i++) {
                long v0 = bt->vertex_first + (long)k * bt->vertex_count + i;
                vec3 a = hit(&s->plane, r.batch_vertices[v0], b0->dir);
                vec3 c = hit(&s->plane, r.batch_vertices[v0 + bt->vertex_count], b1->dir);
                m = fmax(m, vec3_length(vec3_sub(a, c)));
            }
            p[np++] = (pair){m, 0.5 * (b0->flux + b1->flux)};
            total += 0.5 * (b0->flux + b1->flux);
        }
    }
    qsort(p, (size_t)np, sizeof *p, by_move);
    double run = 0.0, q = 0.0;
    for (long k = 0; k < np && run < 0.9 * total; k++)
        run += p[k].flux, q = p[k].move;
    free(p);
    trace_result_free(&r);
    optics_samples_deinit(&smp);
    return q;
}

static void test_model(const char *dir, const char *name, double pixel)
{
    scene s;
    cx_diag d = {0};
    if (!check_load_model(dir, name, &s))
        return;
    report_auto_result a, b;
    report_auto_desc ad = {.scene = &s, .tolerance_px = 2.0, .pixel_size = pixel};
    CHECK(report_choose_wavelengths(&ad, &a, &d) == CX_OK);
    ad.tolerance_px = 1.0;
    CHECK(report_choose_wavelengths(&ad, &b, &d) == CX_OK);
    printf("%s: T=2 px -> N=%d, T=1 px -> N=%d (pilot move %.3g px)\n", name, a.wavelengths,
           b.wavelengths, a.pilot_move_px);
    CHECK(a.wavelengths > 2 && a.wavelengths < REPORT_AUTO_MAX_SAMPLES / 2);
    CHECK(b.wavelengths >= 2 * a.wavelengths - 1 && b.wavelengths <= 2 * a.wavelengths + 1);
    /* Traced at the choice, the move is within the tolerance (25 % for the 1/N law). */
    double move_px = measured_move(&s, a.wavelengths) / pixel;
    printf("%s: measured move at N=%d: %.3g px\n", name, a.wavelengths, move_px);
    CHECK(move_px <= 2.0 * 1.25);
    /* and one sample fewer would not have been enough by the same measure, within 25 %. */
    CHECK(measured_move(&s, a.wavelengths - 1) / pixel > 2.0 * 0.75);
    scene_free(&s);
}

static void test_no_dispersion(const char *dir)
{
    scene s;
    cx_diag d = {0};
    if (!check_load_model(dir, "cube.gltf", &s))
        return;
    report_auto_result a;
    CHECK(report_choose_wavelengths(&(report_auto_desc){.scene = &s}, &a, &d) == CX_OK);
    CHECK(a.wavelengths == 1);
    scene_free(&s);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "models";
    test_model(dir, "prism.gltf", 2e-3);
    test_model(dir, "brilliant.gltf", 2e-4);
    test_no_dispersion(dir);
    return check_finish();
}
