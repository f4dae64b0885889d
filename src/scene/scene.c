/* Scene assembly: glTF document → casters, light, plane, cameras. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/gltf_doc.h"
#include "scene/scene.h"

#define RECEIVER_PLANAR_REL 1e-6

scene_light scene_make_default_light(void)
{
    const double a = 30.0 * M_PI / 180.0;
    return (scene_light){
        .name = "default sun",
        .type = SCENE_LIGHT_DIRECTIONAL,
        .direction = {sin(a), -cos(a), 0.0},
        .color = {1.0, 1.0, 1.0},
        .intensity = 1.0,
        .is_default = true,
    };
}

static bool material_transmits(const gltf_doc_material *m)
{
    return m->transmission > 0.0 || m->has_volume || m->has_ior || m->has_dispersion;
}

static scene_material make_material(const gltf_doc_material *m)
{
    scene_material o = {0};
    memcpy(o.name, m->name, sizeof o.name);
    o.ior = m->ior;
    o.dispersion = m->dispersion;
    o.transmission = m->transmission;
    o.thickness = m->thickness;
    o.attenuation_distance = m->attenuation_distance;
    memcpy(o.attenuation_color, m->attenuation_color, sizeof o.attenuation_color);
    o.has_ior = m->has_ior;
    o.has_dispersion = m->has_dispersion;
    o.has_volume = m->has_volume;
    o.has_transmission = m->has_transmission;
    return o;
}

static cx_status check_material(const scene *s, const gltf_doc_material *m, int index, cx_diag *d)
{
    if (m->ior < 1.0 || m->ior > 10.0)
        return diag_fail(d, CX_INPUT, "%s: materials[%d]: ior %g is outside [1, 10]", s->path,
                         index, m->ior);
    if (m->dispersion < 0.0 || m->dispersion > 100.0)
        return diag_fail(d, CX_INPUT, "%s: materials[%d]: dispersion %g is outside [0, 100]",
                         s->path, index, m->dispersion);
    if (!(m->attenuation_distance > 0.0))
        return diag_fail(d, CX_INPUT, "%s: materials[%d]: attenuationDistance must be > 0",
                         s->path, index);
    for (int k = 0; k < 3; k++)
        if (m->attenuation_color[k] < 0.0 || m->attenuation_color[k] > 1.0)
            return diag_fail(d, CX_INPUT, "%s: materials[%d]: attenuationColor outside [0, 1]",
                             s->path, index);
    return CX_OK;
}

static vec3 *doc_positions(const gltf_doc_primitive *p)
{
    vec3 *v = malloc(sizeof *v * (size_t)p->position_count);
    if (v)
        for (int i = 0; i < p->position_count; i++)
            v[i] = vec3_make(p->positions[3 * i], p->positions[3 * i + 1], p->positions[3 * i + 2]);
    return v;
}

/* The receiver's plane: area-weighted normal of its triangles, every vertex on it. */
static cx_status receiver_plane(const scene *s, const gltf_doc_primitive *p, scene_plane *out,
                                cx_diag *d)
{
    vec3 *v = doc_positions(p);
    if (!v)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    vec3 n = {0, 0, 0}, lo = v[0], hi = v[0];
    for (int t = 0; t < p->triangle_count; t++) {
        vec3 a = v[p->indices[3 * t]], b = v[p->indices[3 * t + 1]], c = v[p->indices[3 * t + 2]];
        n = vec3_add(n, vec3_cross(vec3_sub(b, a), vec3_sub(c, a)));
    }
    for (int i = 0; i < p->position_count; i++) {
        lo = vec3_min(lo, v[i]);
        hi = vec3_max(hi, v[i]);
    }
    cx_status st = CX_OK;
    double len = vec3_length(n), size = vec3_length(vec3_sub(hi, lo));
    if (!(len > 0.0)) {
        st = diag_fail(d, CX_INPUT, "%s: receiver '%s' has no area", s->path, p->name);
    } else {
        n = vec3_scale(n, 1.0 / len);
        double dist = vec3_dot(n, v[0]);
        for (int i = 0; i < p->position_count && st == CX_OK; i++)
            if (fabs(vec3_dot(n, v[i]) - dist) > RECEIVER_PLANAR_REL * size)
                st = diag_fail(d, CX_INPUT, "%s: receiver '%s' is not planar", s->path, p->name);
        *out = (scene_plane){n, dist};
    }
    free(v);
    return st;
}

static cx_status add_caster(scene *s, const gltf_doc *doc, const gltf_doc_primitive *p, cx_diag *d)
{
    if (s->caster_count >= SCENE_MAX_CASTERS)
        return diag_fail(d, CX_INPUT, "%s: more than %d casters", s->path, SCENE_MAX_CASTERS);
    vec3 *v = doc_positions(p);
    if (!v)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    scene_caster *c = &s->casters[s->caster_count];
    *c = (scene_caster){.node = p->node, .mesh = p->mesh};
    memcpy(c->name, p->name, sizeof c->name);
    c->material = make_material(&doc->materials[p->material]);
    char what[1200];
    snprintf(what, sizeof what, "%.1023s: mesh '%s' (meshes[%d])", s->path, p->name, p->mesh);
    cx_status st = scene_polyhedron_build(&c->poly, v, p->position_count, p->indices,
                                          p->triangle_count, what, d);
    free(v);
    if (st != CX_OK)
        return st;
    if (!c->poly.closed) {
        /* Open meshes are never casters; say so now if others are, or in the error if not. */
        if (s->caster_count > 0)
            diag_warn("%s is transparent but not closed: not a caster", what);
        else if (!s->open_mesh_note[0])
            snprintf(s->open_mesh_note, sizeof s->open_mesh_note, "mesh '%s' (meshes[%d])",
                     p->name, p->mesh);
        scene_polyhedron_free(&c->poly);
        return CX_OK;
    }
    if (s->open_mesh_note[0]) {
        diag_warn("%s: %s is transparent but not closed: not a caster", s->path, s->open_mesh_note);
        s->open_mesh_note[0] = '\0';
    }
    s->caster_count++;
    return CX_OK;
}

static cx_status take_primitives(scene *s, const gltf_doc *doc, cx_diag *d)
{
    int open_transparent = 0;
    bool have_receiver = false;
    for (int i = 0; i < doc->primitive_count; i++) {
        const gltf_doc_primitive *p = &doc->primitives[i];
        if (p->receiver) {
            if (have_receiver) {
                diag_warn("%s: more than one receiver; using the first", s->path);
                continue;
            }
            if (receiver_plane(s, p, &s->plane, d) != CX_OK)
                return d->status;
            have_receiver = true;
            s->plane_source = SCENE_PLANE_RECEIVER;
            continue;
        }
        if (p->material < 0 || !material_transmits(&doc->materials[p->material])) {
            s->ignored_primitive_count++;
            continue;
        }
        if (check_material(s, &doc->materials[p->material], p->material, d) != CX_OK)
            return d->status;
        int before = s->caster_count;
        if (add_caster(s, doc, p, d) != CX_OK)
            return d->status;
        open_transparent += s->caster_count == before;
    }
    if (s->caster_count == 0 && open_transparent)
        return diag_fail(d, CX_INPUT, "%s: no caster: %s is transparent but not closed%s",
                         s->path, s->open_mesh_note,
                         open_transparent > 1 ? ", nor are the other transparent meshes" : "");
    if (s->caster_count == 0)
        return diag_fail(d, CX_INPUT,
                         "%s: no caster: no closed mesh with a transparent material "
                         "(KHR_materials_transmission, _volume, _ior or _dispersion)",
                         s->path);
    s->ignored_primitive_count += doc->skipped_primitive_count;
    return CX_OK;
}

static scene_light make_light(const gltf_doc_light *l)
{
    scene_light o = {.type = l->type == GLTF_LIGHT_DIRECTIONAL ? SCENE_LIGHT_DIRECTIONAL
                             : l->type == GLTF_LIGHT_POINT     ? SCENE_LIGHT_POINT
                                                               : SCENE_LIGHT_SPOT};
    memcpy(o.name, l->name, sizeof o.name);
    /* glTF lights shine along their node's local −Z. */
    o.direction = vec3_normalize(vec3_make(-l->world[8], -l->world[9], -l->world[10]));
    o.position = vec3_make(l->world[12], l->world[13], l->world[14]);
    memcpy(o.color, l->color, sizeof o.color);
    o.intensity = l->intensity;
    o.range = l->range;
    o.inner_cone = l->inner_cone;
    o.outer_cone = l->outer_cone;
    return o;
}

static cx_status take_lights(scene *s, const gltf_doc *doc, cx_diag *d)
{
    s->light_count = doc->light_count ? doc->light_count : 1;
    s->lights = calloc((size_t)s->light_count, sizeof *s->lights);
    if (!s->lights)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    if (doc->light_count == 0) {
        s->lights[0] = scene_make_default_light();
        return CX_OK;
    }
    /* Light 0 is the one used: the first directional light if there is one. */
    int first = 0;
    for (int i = doc->light_count - 1; i >= 0; i--)
        if (doc->lights[i].type == GLTF_LIGHT_DIRECTIONAL)
            first = i;
    for (int i = 0, k = 1; i < doc->light_count; i++) {
        scene_light l = make_light(&doc->lights[i]);
        if (vec3_length(l.direction) == 0.0 && l.type != SCENE_LIGHT_POINT)
            return diag_fail(d, CX_INPUT, "%s: light '%s' has a degenerate node transform",
                             s->path, l.name);
        s->lights[i == first ? 0 : k++] = l;
    }
    if (doc->light_count > 1)
        diag_warn("%s: %d lights; only '%s' is used", s->path, doc->light_count, s->lights[0].name);
    return CX_OK;
}

static cx_status take_cameras(scene *s, const gltf_doc *doc, cx_diag *d)
{
    s->camera_count = doc->camera_count;
    s->cameras = calloc((size_t)(doc->camera_count + 1), sizeof *s->cameras);
    if (!s->cameras)
        return diag_fail(d, CX_RUNTIME, "out of memory");
    for (int i = 0; i < doc->camera_count; i++) {
        const gltf_doc_camera *c = &doc->cameras[i];
        scene_camera *o = &s->cameras[i];
        memcpy(o->name, c->name, sizeof o->name);
        o->perspective = c->perspective;
        o->yfov = c->yfov;
        o->aspect_ratio = c->aspect_ratio;
        o->znear = c->znear;
        o->zfar = c->zfar;
        o->xmag = c->xmag;
        o->ymag = c->ymag;
        memcpy(o->world_from_camera, c->world, sizeof o->world_from_camera);
    }
    return CX_OK;
}

double scene_lowest_point(const scene *s, vec3 up)
{
    double lo = INFINITY;
    for (int c = 0; c < s->caster_count; c++)
        for (int v = 0; v < s->casters[c].poly.vertex_count; v++)
            lo = fmin(lo, vec3_dot(up, s->casters[c].poly.vertices[v]));
    return lo;
}

/* A receiver's normal faces the casters, so "above the plane" means n·x > d. */
static void orient_plane(scene *s)
{
    vec3 c = {0, 0, 0};
    for (int i = 0; i < s->caster_count; i++)
        c = vec3_add(c, vec3_scale(vec3_add(s->casters[i].poly.bounds_min,
                                            s->casters[i].poly.bounds_max), 0.5 / s->caster_count));
    if (vec3_dot(s->plane.normal, c) < s->plane.d) {
        s->plane.normal = vec3_neg(s->plane.normal);
        s->plane.d = -s->plane.d;
    }
}

static cx_status assemble(scene *out, gltf_doc *doc_in, cx_diag *d);

cx_status scene_load(const char *path, const scene_load_desc *desc, scene *out, cx_diag *d)
{
    (void)desc;
    *out = (scene){0};
    snprintf(out->path, sizeof out->path, "%s", path);
    gltf_doc doc;
    if (gltf_doc_load(path, &doc, d) != CX_OK)
        return d->status;
    return assemble(out, &doc, d);
}

cx_status scene_load_memory(const void *bytes, size_t size, const char *name,
                            const scene_load_desc *desc, scene *out, cx_diag *d)
{
    (void)desc;
    *out = (scene){0};
    snprintf(out->path, sizeof out->path, "%s", name);
    gltf_doc doc;
    if (gltf_doc_load_memory(bytes, size, name, &doc, d) != CX_OK)
        return d->status;
    return assemble(out, &doc, d);
}

/* Takes the document apart into the scene; frees the document. */
static cx_status assemble(scene *out, gltf_doc *doc_in, cx_diag *d)
{
    gltf_doc doc = *doc_in;
    out->casters = calloc((size_t)(doc.primitive_count + 1), sizeof *out->casters);
    cx_status st = out->casters ? CX_OK : diag_fail(d, CX_RUNTIME, "out of memory");
    if (st == CX_OK)
        st = take_primitives(out, &doc, d);
    if (st == CX_OK)
        st = take_lights(out, &doc, d);
    if (st == CX_OK)
        st = take_cameras(out, &doc, d);
    gltf_doc_free(&doc);
    if (st != CX_OK) {
        scene_free(out);
        return st;
    }
    if (out->plane_source == SCENE_PLANE_RECEIVER) {
        orient_plane(out);
    } else {
        out->plane = (scene_plane){{0, 1, 0}, scene_lowest_point(out, vec3_make(0, 1, 0))};
        out->plane_source = SCENE_PLANE_LOWEST_POINT;
    }
    return CX_OK;
}

void scene_free(scene *s)
{
    for (int i = 0; i < s->caster_count; i++)
        scene_polyhedron_free(&s->casters[i].poly);
    free(s->casters);
    free(s->lights);
    free(s->cameras);
    *s = (scene){0};
}

cx_status scene_set_light_direction(scene *s, vec3 direction, cx_diag *d)
{
    double len = vec3_length(direction);
    if (!(len > 0.0) || !isfinite(len))
        return diag_fail(d, CX_INPUT, "light direction (%g, %g, %g) has no direction",
                         direction.x, direction.y, direction.z);
    scene_light *l = &s->lights[0];
    if (l->type != SCENE_LIGHT_DIRECTIONAL)
        diag_warn("the light direction turns light '%s' into a directional light", l->name);
    l->type = SCENE_LIGHT_DIRECTIONAL;
    l->direction = vec3_scale(direction, 1.0 / len);
    return CX_OK;
}

cx_status scene_set_plane(scene *s, vec3 normal, double dist, cx_diag *d)
{
    double len = vec3_length(normal);
    if (!(len > 0.0) || !isfinite(len) || !isfinite(dist))
        return diag_fail(d, CX_INPUT, "plane normal (%g, %g, %g) has no direction", normal.x,
                         normal.y, normal.z);
    if (s->plane_source == SCENE_PLANE_RECEIVER)
        diag_warn("%s: --plane overrides the file's receiver", s->path);
    s->plane = (scene_plane){vec3_scale(normal, 1.0 / len), dist / len};
    s->plane_source = SCENE_PLANE_OPTION;
    return CX_OK;
}

void scene_plane_basis(const scene_plane *plane, vec3 *u, vec3 *v)
{
    vec3 n = plane->normal;
    vec3 a = fabs(n.x) > 0.9 ? vec3_make(0, 0, 1) : vec3_make(1, 0, 0);
    *u = vec3_normalize(vec3_madd(a, n, -vec3_dot(a, n)));
    *v = vec3_cross(*u, n);
}
