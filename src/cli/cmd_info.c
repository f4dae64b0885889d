/* caustics info: what the program made of a scene file. */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "io/json.h"

static const char *light_type_name(scene_light_type t)
{
    return t == SCENE_LIGHT_DIRECTIONAL ? "directional" : t == SCENE_LIGHT_POINT ? "point" : "spot";
}

static const char *plane_source_name(scene_plane_source s)
{
    return s == SCENE_PLANE_RECEIVER ? "receiver" : s == SCENE_PLANE_OPTION ? "option"
                                                                             : "lowest-point";
}

static void print_usage(FILE *out)
{
    fprintf(out, "usage: caustics info [SCENE] [--json] [OPTIONS]\n\n"
                 "Loads SCENE (default %s) and prints its casters (faces, closedness,\n"
                 "convexity, material and n at the Fraunhofer F, d, C lines), the light, the\n"
                 "receiving plane and the cameras.\n\n"
                 "  --json               one JSON object on stdout\n%s",
            CLI_DEFAULT_SCENE, cli_scene_options_help());
}

static void json_caster(json_writer *w, const cli_scene_opts *o, const scene_caster *c)
{
    optics_ior_model m = cli_caster_ior(o, c);
    json_object_begin(w);
    json_kv_string(w, "name", c->name);
    json_kv_int(w, "faces", c->poly.face_count);
    json_kv_int(w, "vertices", c->poly.vertex_count);
    json_kv_int(w, "triangles", c->poly.source_triangle_count);
    json_kv_bool(w, "closed", c->poly.closed);
    json_kv_bool(w, "convex", c->poly.convex);
    double lo[3] = {c->poly.bounds_min.x, c->poly.bounds_min.y, c->poly.bounds_min.z};
    double hi[3] = {c->poly.bounds_max.x, c->poly.bounds_max.y, c->poly.bounds_max.z};
    json_kv_vec(w, "bounds_min", lo, 3);
    json_kv_vec(w, "bounds_max", hi, 3);
    json_key(w, "material");
    json_object_begin(w);
    json_kv_string(w, "name", c->material.name);
    json_kv_string(w, "model", m.name);
    json_kv_number(w, "ior", c->material.ior);
    json_kv_number(w, "dispersion", c->material.dispersion);
    json_kv_number(w, "n_F", optics_ior(&m, OPTICS_LAMBDA_F_NM));
    json_kv_number(w, "n_d", optics_ior(&m, OPTICS_LAMBDA_D_NM));
    json_kv_number(w, "n_C", optics_ior(&m, OPTICS_LAMBDA_C_NM));
    json_kv_number(w, "abbe", optics_abbe_number(&m));
    json_kv_number(w, "transmission", c->material.transmission);
    json_kv_number(w, "thickness", c->material.thickness);
    json_kv_number(w, "attenuation_distance", c->material.attenuation_distance);
    json_kv_vec(w, "attenuation_color", c->material.attenuation_color, 3);
    json_object_end(w);
    json_object_end(w);
}

static void json_light(json_writer *w, const scene_light *l)
{
    json_object_begin(w);
    json_kv_string(w, "name", l->name);
    json_kv_string(w, "type", light_type_name(l->type));
    double dir[3] = {l->direction.x, l->direction.y, l->direction.z};
    double pos[3] = {l->position.x, l->position.y, l->position.z};
    json_kv_vec(w, "direction", dir, 3);
    if (l->type != SCENE_LIGHT_DIRECTIONAL)
        json_kv_vec(w, "position", pos, 3);
    json_kv_vec(w, "color", l->color, 3);
    json_kv_number(w, "intensity", l->intensity);
    json_kv_bool(w, "default", l->is_default);
    json_object_end(w);
}

static int print_json(const cli_scene_opts *o, const scene *s)
{
    json_writer w;
    json_init(&w, stdout);
    json_object_begin(&w);
    json_kv_string(&w, "scene", s->path);
    json_key(&w, "casters");
    json_array_begin(&w);
    for (int i = 0; i < s->caster_count; i++)
        json_caster(&w, o, &s->casters[i]);
    json_array_end(&w);
    json_key(&w, "light");
    json_light(&w, &s->lights[0]);
    json_key(&w, "lights");
    json_array_begin(&w);
    for (int i = 0; i < s->light_count; i++)
        json_light(&w, &s->lights[i]);
    json_array_end(&w);
    json_key(&w, "plane");
    json_object_begin(&w);
    double n[3] = {s->plane.normal.x, s->plane.normal.y, s->plane.normal.z};
    json_kv_vec(&w, "normal", n, 3);
    json_kv_number(&w, "d", s->plane.d);
    json_kv_string(&w, "source", plane_source_name(s->plane_source));
    json_object_end(&w);
    json_key(&w, "cameras");
    json_array_begin(&w);
    for (int i = 0; i < s->camera_count; i++) {
        const scene_camera *c = &s->cameras[i];
        json_object_begin(&w);
        json_kv_string(&w, "name", c->name);
        json_kv_string(&w, "type", c->perspective ? "perspective" : "orthographic");
        json_kv_vec(&w, "world_from_camera", c->world_from_camera, 16);
        json_object_end(&w);
    }
    json_array_end(&w);
    json_kv_int(&w, "ignored_primitives", s->ignored_primitive_count);
    json_object_end(&w);
    return json_finish(&w) ? 0 : 1;
}

static int print_text(const cli_scene_opts *o, const scene *s)
{
    printf("scene   %s\n", s->path);
    for (int i = 0; i < s->caster_count; i++) {
        const scene_caster *c = &s->casters[i];
        optics_ior_model m = cli_caster_ior(o, c);
        printf("caster  %s: %d faces, %d vertices (%d triangles), %s, %s\n", c->name,
               c->poly.face_count, c->poly.vertex_count, c->poly.source_triangle_count,
               c->poly.closed ? "closed" : "open", c->poly.convex ? "convex" : "not convex");
        printf("        material '%s' (%s): n_F %.5f  n_d %.5f  n_C %.5f  Abbe %.1f\n",
               c->material.name, m.name, optics_ior(&m, OPTICS_LAMBDA_F_NM),
               optics_ior(&m, OPTICS_LAMBDA_D_NM), optics_ior(&m, OPTICS_LAMBDA_C_NM),
               optics_abbe_number(&m));
    }
    const scene_light *l = &s->lights[0];
    printf("light   %s%s: %s, direction (%.4f, %.4f, %.4f), intensity %g\n", l->name,
           l->is_default ? "" : "", light_type_name(l->type), l->direction.x, l->direction.y,
           l->direction.z, l->intensity);
    printf("plane   normal (%.4f, %.4f, %.4f), d %g (%s)\n", s->plane.normal.x, s->plane.normal.y,
           s->plane.normal.z, s->plane.d, plane_source_name(s->plane_source));
    printf("cameras %d\n", s->camera_count);
    return fflush(stdout) == 0 ? 0 : 1;
}

int cli_info(int argc, char **argv)
{
    cli_scene_opts o = {0};
    cx_diag d = {0};
    bool json = false;
    for (int i = 1; i < argc; i++) {
        int r = cli_scene_option(&o, argc, argv, &i, &d);
        if (r < 0) {
            diag_print(&d);
            return d.status;
        }
        if (r > 0)
            continue;
        if (cli_is_help(argv[i])) {
            print_usage(stdout);
            return 0;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = true;
        } else {
            fprintf(stderr, "caustics: info: unknown argument '%s' (see caustics info --help)\n",
                    argv[i]);
            return 2;
        }
    }
    scene s;
    if (cli_load_scene(&o, &s, &d) != CX_OK) {
        diag_print(&d);
        return d.status;
    }
    int rc = json ? print_json(&o, &s) : print_text(&o, &s);
    scene_free(&s);
    return rc;
}
