/* Polyhedron build: welding, merging coplanar triangles, closedness, convexity, orientation,
 * and the same result at every scale and offset. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "scene/scene.h"

/* A cube [0,1]³ as 12 triangles with per-face (duplicated) vertices, like exporters write. */
static int cube_soup(vec3 *pos, int *idx, double scale, vec3 offset, bool inside_out)
{
    static const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                    {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    int n = 0;
    for (int f = 0; f < 6; f++) {
        for (int k = 0; k < 4; k++) {
            int c = quads[f][k];
            pos[4 * f + k] = vec3_add(offset, vec3_make((c & 1) * scale, ((c >> 1) & 1) * scale,
                                                        ((c >> 2) & 1) * scale));
        }
        int b = 4 * f;
        int tri[6] = {b, b + 1, b + 2, b, b + 2, b + 3};
        if (inside_out) {
            int t = tri[1];
            tri[1] = tri[2];
            tri[2] = t;
            t = tri[4];
            tri[4] = tri[5];
            tri[5] = t;
        }
        memcpy(idx + 6 * f, tri, sizeof tri);
        n += 2;
    }
    return n;
}

static void check_unit_cube(const scene_polyhedron *p, double scale, vec3 offset)
{
    CHECK(p->face_count == 6);
    CHECK(p->vertex_count == 8);
    CHECK(p->closed);
    CHECK(p->convex);
    vec3 centre = vec3_add(offset, vec3_make(scale / 2, scale / 2, scale / 2));
    for (int f = 0; f < p->face_count; f++) {
        CHECK(p->face_vertex_count[f] == 4);
        /* outward: the centre is behind every face, by half the side */
        scene_plane pl = p->face_planes[f];
        /* positions far from the origin carry that magnitude's rounding */
        double far = fabs(offset.x) + fabs(offset.y) + fabs(offset.z);
        CHECK_NEAR(vec3_dot(pl.normal, centre) - pl.d, -scale / 2, 1e-9 * scale + 4e-16 * far);
        /* counter-clockwise seen from outside: Newell normal of the loop along the plane normal */
        const int *fv = p->face_vertices + p->face_first[f];
        vec3 e1 = vec3_sub(p->vertices[fv[1]], p->vertices[fv[0]]);
        vec3 e2 = vec3_sub(p->vertices[fv[2]], p->vertices[fv[1]]);
        CHECK(vec3_dot(vec3_cross(e1, e2), pl.normal) > 0);
    }
}

static void test_cube(void)
{
    vec3 pos[24];
    int idx[36];
    const double scales[] = {1e-4, 1.0, 1e4};
    const vec3 offsets[] = {{0, 0, 0}, {1e6, -1e6, 1e6}};
    for (int s = 0; s < 3; s++)
        for (int o = 0; o < 2; o++)
            for (int flip = 0; flip < 2; flip++) {
                int t = cube_soup(pos, idx, scales[s], offsets[o], flip);
                scene_polyhedron p;
                cx_diag d = {0};
                CHECK(scene_polyhedron_build(&p, pos, 24, idx, t, "cube", &d) == CX_OK);
                check_unit_cube(&p, scales[s], offsets[o]);
                scene_polyhedron_free(&p);
            }
}

/* Float rounding in exported positions still welds, and the faces stay merged. */
static void test_jitter(void)
{
    vec3 pos[24];
    int idx[36];
    int t = cube_soup(pos, idx, 0.01, vec3_make(0.3, 0.2, 0.1), false);
    srand(7);
    for (int i = 0; i < 24; i++)
        pos[i] = vec3_make((float)pos[i].x, (float)pos[i].y, (float)pos[i].z);
    scene_polyhedron p;
    cx_diag d = {0};
    CHECK(scene_polyhedron_build(&p, pos, 24, idx, t, "cube", &d) == CX_OK);
    CHECK(p.face_count == 6 && p.closed && p.convex);
    scene_polyhedron_free(&p);
}

static void test_open(void)
{
    vec3 pos[24];
    int idx[36];
    int t = cube_soup(pos, idx, 1.0, vec3_make(0, 0, 0), false);
    scene_polyhedron p;
    cx_diag d = {0};
    CHECK(scene_polyhedron_build(&p, pos, 24, idx, t - 1, "open cube", &d) == CX_OK);
    CHECK(!p.closed);
    CHECK(!p.convex);
    scene_polyhedron_free(&p);
}

/* A cube with one corner pushed in: closed, but a reflex edge makes it non-convex. */
static void test_dent(void)
{
    /* 8 shared vertices, 12 triangles; vertex 7 (1,1,1) moved to the centre. */
    vec3 v[8];
    for (int c = 0; c < 8; c++)
        v[c] = vec3_make(c & 1, (c >> 1) & 1, (c >> 2) & 1);
    v[7] = vec3_make(0.5, 0.5, 0.5);
    static const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                    {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    int idx[36];
    for (int f = 0; f < 6; f++) {
        int tri[6] = {quads[f][0], quads[f][2], quads[f][1], quads[f][0], quads[f][3], quads[f][2]};
        memcpy(idx + 6 * f, tri, sizeof tri);
    }
    scene_polyhedron p;
    cx_diag d = {0};
    CHECK(scene_polyhedron_build(&p, v, 8, idx, 12, "dented cube", &d) == CX_OK);
    CHECK(p.closed);
    CHECK(!p.convex);
    scene_polyhedron_free(&p);
}

static void test_bad(void)
{
    vec3 pos[24];
    int idx[36];
    int t = cube_soup(pos, idx, 1.0, vec3_make(0, 0, 0), false);
    scene_polyhedron p;
    cx_diag d = {0};
    pos[5].y = NAN;
    CHECK(scene_polyhedron_build(&p, pos, 24, idx, t, "nan cube", &d) == CX_INPUT);
    CHECK(strstr(d.message, "not finite") != NULL);
    cube_soup(pos, idx, 1.0, vec3_make(0, 0, 0), false);
    idx[4] = 99;
    d = (cx_diag){0};
    CHECK(scene_polyhedron_build(&p, pos, 24, idx, t, "bad index", &d) == CX_INPUT);
    for (int i = 0; i < 24; i++)
        pos[i] = vec3_make(1, 2, 3);
    cube_soup((vec3[24]){{0}}, idx, 1.0, vec3_make(0, 0, 0), false);
    d = (cx_diag){0};
    CHECK(scene_polyhedron_build(&p, pos, 24, idx, t, "point", &d) == CX_INPUT);
}

/* Two triangles back to back: every edge shared twice, but nothing enclosed. */
static void test_flat_sheet(void)
{
    vec3 pos[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    int idx[6] = {0, 1, 2, 0, 2, 1};
    scene_polyhedron p;
    cx_diag d = {0};
    CHECK(scene_polyhedron_build(&p, pos, 3, idx, 2, "sheet", &d) == CX_OK);
    CHECK(!p.closed);
    scene_polyhedron_free(&p);
}

int main(void)
{
    test_flat_sheet();
    test_cube();
    test_jitter();
    test_open();
    test_dent();
    test_bad();
    return check_finish();
}
