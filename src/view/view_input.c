/* Mouse, keys, drops and script actions. Each only changes settings and marks the work the
 * next frame needs (DESIGN §9): camera → redraw; exposure, overlays → redraw; integration
 * mode, direct light → re-integrate; light, gem, N, depth, dispersion, polarisation →
 * re-trace and re-integrate. However many events arrive, a frame does each at most once. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include <GLFW/glfw3.h>

#include "view/view_internal.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define DRAG_DEGREES_PER_PIXEL 0.3
#define MIN_PITCH (2.0 * DEG)
#define MAX_PITCH (89.0 * DEG)
#define MAX_ZENITH (85.0 * DEG)
#define GEM_STEP (5.0 * DEG)
#define EXPOSURE_STEP 0.5
#define DISPERSION_STEP 1.25
#define MAX_DEPTH 64

static double clamp(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

void view_reset(view_app *app)
{
    app->camera = view_camera_make(&app->world.scene);
    app->set.gem_angle = 0.0;
    view_world_light_angles(&app->world, &app->set.light_azimuth, &app->set.light_zenith);
    app->need_trace = app->need_plane = app->need_mesh = app->need_draw = true;
    app->need_exposure = true;
}

static void orbit(view_app *app, double yaw_deg, double pitch_deg)
{
    app->camera.yaw += yaw_deg * DEG;
    app->camera.pitch = clamp(app->camera.pitch + pitch_deg * DEG, MIN_PITCH, MAX_PITCH);
    app->set.top = false;
    app->need_draw = true;
}

/* Moves the target in the view plane by fractions of the visible height. */
static void pan(view_app *app, double fx, double fy)
{
    view_camera *c = &app->camera;
    vec3 eye = view_camera_eye(c);
    vec3 f = vec3_normalize(vec3_sub(c->target, eye));
    vec3 right = vec3_normalize(vec3_cross(f, c->up)), up = vec3_cross(right, f);
    double height = 2.0 * c->distance * tan(0.5 * c->yfov);
    c->target = vec3_madd(c->target, right, -fx * height);
    c->target = vec3_madd(c->target, up, fy * height);
    app->need_draw = true;
}

static void zoom(view_app *app, double steps)
{
    view_camera *c = &app->camera;
    c->distance = clamp(c->distance * pow(0.9, steps), 0.2 * c->size, 1000.0 * c->size);
    app->need_draw = true;
}

static void move_light(view_app *app, double azimuth_deg, double zenith_deg)
{
    app->set.light_azimuth += azimuth_deg * DEG;
    app->set.light_zenith = clamp(app->set.light_zenith + zenith_deg * DEG, 0.0, MAX_ZENITH);
    app->need_trace = true;
}

static void set_message(view_app *app, bool error, const char *text)
{
    snprintf(app->message, sizeof app->message, "%s", text);
    app->message_error = error;
    app->need_draw = true;
}

static bool is_gltf(const char *path)
{
    const char *dot = strrchr(path, '.');
    return dot && (strcasecmp(dot, ".gltf") == 0 || strcasecmp(dot, ".glb") == 0);
}

void view_drop(view_app *app, const char *path)
{
    cx_diag d = {0};
    if (!is_gltf(path)) {
        diag_fail(&d, CX_INPUT, "%s: not a .gltf or .glb file", path);
    } else {
        view_take_ahead(app); /* the trace running ahead reads the world: it ends first */
        view_world_load(&app->world, &app->desc, path, &d);
    }
    if (d.status != CX_OK) {
        diag_print(&d); /* the current scene stays */
        set_message(app, true, d.message);
        return;
    }
    char text[1100];
    snprintf(text, sizeof text, "loaded %s", app->world.scene.path);
    set_message(app, false, text);
    view_reset(app);
}

static void cycle_mode(view_app *app)
{
    app->set.integrate = app->set.integrate == GPU_INTEGRATE_ANALYTIC   ? GPU_INTEGRATE_DISCRETE
                         : app->set.integrate == GPU_INTEGRATE_DISCRETE ? GPU_INTEGRATE_BLEND
                                                                        : GPU_INTEGRATE_ANALYTIC;
    app->need_plane = true;
}

static void step_int(int *value, int step, int lo, int hi, bool *need)
{
    int next = *value + step;
    next = next < lo ? lo : next > hi ? hi : next;
    *need = *need || next != *value;
    *value = next;
}

static void screenshot_key(view_app *app)
{
    snprintf(app->screenshot_path, sizeof app->screenshot_path, "caustics-view-%03d.png",
             app->screenshot_count++);
    app->want_screenshot = true;
}

/* Keys that change what is traced. */
static bool trace_key(view_app *app, int key)
{
    view_settings *s = &app->set;
    switch (key) {
    case GLFW_KEY_LEFT: s->gem_angle -= GEM_STEP; app->need_trace = app->need_mesh = true; return true;
    case GLFW_KEY_RIGHT: s->gem_angle += GEM_STEP; app->need_trace = app->need_mesh = true; return true;
    case GLFW_KEY_EQUAL: step_int(&s->wavelengths, 1, 1, VIEW_MAX_WAVELENGTHS, &app->need_trace); return true;
    case GLFW_KEY_MINUS: step_int(&s->wavelengths, -1, 1, VIEW_MAX_WAVELENGTHS, &app->need_trace); return true;
    case GLFW_KEY_RIGHT_BRACKET: step_int(&s->depth, 1, 1, MAX_DEPTH, &app->need_trace); return true;
    case GLFW_KEY_LEFT_BRACKET: step_int(&s->depth, -1, 1, MAX_DEPTH, &app->need_trace); return true;
    case GLFW_KEY_PERIOD: s->dispersion_scale *= DISPERSION_STEP; app->need_trace = true; return true;
    case GLFW_KEY_COMMA: s->dispersion_scale /= DISPERSION_STEP; app->need_trace = true; return true;
    case GLFW_KEY_P: s->polarization_off = !s->polarization_off; app->need_trace = true; return true;
    default: return false;
    }
}

/* Keys that only change the picture or the integration. */
static bool view_only_key(view_app *app, int key)
{
    view_settings *s = &app->set;
    switch (key) {
    case GLFW_KEY_H: case GLFW_KEY_F1: s->help = !s->help; break;
    case GLFW_KEY_UP: s->exposure_ev += EXPOSURE_STEP; break;
    case GLFW_KEY_DOWN: s->exposure_ev -= EXPOSURE_STEP; break;
    case GLFW_KEY_G: s->gem_off = !s->gem_off; break;
    case GLFW_KEY_O: s->overlay_off = !s->overlay_off; break;
    case GLFW_KEY_T: s->top = !s->top; break;
    case GLFW_KEY_C: app->camera = view_camera_make(&app->world.scene); s->top = false; break;
    case GLFW_KEY_M: cycle_mode(app); break;
    case GLFW_KEY_D: s->direct_off = !s->direct_off; app->need_plane = app->need_exposure = true; break;
    case GLFW_KEY_A: s->exposure_ev = 0.0; app->need_exposure = true; break;
    default: return false;
    }
    app->need_draw = true;
    return true;
}

void view_key(view_app *app, int key, int mods)
{
    (void)mods;
    if (trace_key(app, key) || view_only_key(app, key))
        return;
    if (key == GLFW_KEY_S) {
        screenshot_key(app);
    } else if (key == GLFW_KEY_R) {
        char path[sizeof app->world.scene.path];
        snprintf(path, sizeof path, "%s", app->world.scene.path);
        view_drop(app, path);
    } else if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) {
        app->quit = true;
    }
}

void view_apply(view_app *app, const view_action *a)
{
    switch (a->kind) {
    case VIEW_ACTION_ORBIT: orbit(app, a->a, a->b); break;
    case VIEW_ACTION_PAN: pan(app, a->a, a->b); break;
    case VIEW_ACTION_ZOOM: zoom(app, a->a); break;
    case VIEW_ACTION_LIGHT: move_light(app, a->a, a->b); break;
    case VIEW_ACTION_KEY: view_key(app, a->key, a->mods); break;
    case VIEW_ACTION_DROP: view_drop(app, a->path); break;
    case VIEW_ACTION_SCREENSHOT:
        snprintf(app->screenshot_path, sizeof app->screenshot_path, "%s", a->path);
        app->want_screenshot = true;
        break;
    case VIEW_ACTION_RESIZE:
        glfwSetWindowSize(app->window, (int)clamp(a->a, 1, 16384), (int)clamp(a->b, 1, 16384));
        app->need_swapchain = app->need_draw = true;
        break;
    case VIEW_ACTION_REDRAW: app->need_draw = true; break;
    case VIEW_ACTION_QUIT: app->quit = true; break;
    }
}

/* ---- GLFW callbacks ------------------------------------------------------------------- */

static view_app *app_of(GLFWwindow *w) { return glfwGetWindowUserPointer(w); }

static void on_key(GLFWwindow *w, int key, int scancode, int action, int mods)
{
    (void)scancode;
    if (action == GLFW_PRESS || action == GLFW_REPEAT)
        view_key(app_of(w), key, mods);
}

static void on_button(GLFWwindow *w, int button, int action, int mods)
{
    (void)mods;
    view_app *app = app_of(w);
    if (action == GLFW_PRESS) {
        app->drag_button = button;
        glfwGetCursorPos(w, &app->last_x, &app->last_y);
    } else if (button == app->drag_button) {
        app->drag_button = -1;
    }
}

static void on_cursor(GLFWwindow *w, double x, double y)
{
    view_app *app = app_of(w);
    double dx = x - app->last_x, dy = y - app->last_y;
    app->last_x = x, app->last_y = y;
    int height;
    glfwGetWindowSize(w, NULL, &height);
    height = height > 0 ? height : 1;
    if (app->drag_button == GLFW_MOUSE_BUTTON_LEFT)
        orbit(app, -dx * DRAG_DEGREES_PER_PIXEL, dy * DRAG_DEGREES_PER_PIXEL);
    else if (app->drag_button == GLFW_MOUSE_BUTTON_MIDDLE)
        pan(app, dx / height, dy / height);
    else if (app->drag_button == GLFW_MOUSE_BUTTON_RIGHT)
        move_light(app, dx * DRAG_DEGREES_PER_PIXEL, dy * DRAG_DEGREES_PER_PIXEL);
}

static void on_scroll(GLFWwindow *w, double dx, double dy)
{
    (void)dx;
    zoom(app_of(w), dy);
}

static void on_drop(GLFWwindow *w, int count, const char **paths)
{
    if (count > 0)
        view_drop(app_of(w), paths[0]); /* one scene at a time: the first file */
}

static void on_resize(GLFWwindow *w, int width, int height)
{
    (void)width, (void)height;
    view_app *app = app_of(w);
    app->need_swapchain = app->need_draw = true;
}

static void on_refresh(GLFWwindow *w) { app_of(w)->need_draw = true; }

void view_input_install(view_app *app)
{
    app->drag_button = -1;
    glfwSetWindowUserPointer(app->window, app);
    glfwSetKeyCallback(app->window, on_key);
    glfwSetMouseButtonCallback(app->window, on_button);
    glfwSetCursorPosCallback(app->window, on_cursor);
    glfwSetScrollCallback(app->window, on_scroll);
    glfwSetDropCallback(app->window, on_drop);
    glfwSetFramebufferSizeCallback(app->window, on_resize);
    glfwSetWindowRefreshCallback(app->window, on_refresh);
}
