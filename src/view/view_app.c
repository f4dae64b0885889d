/* The viewer's life: window, Vulkan, the frame loop, and tear-down in reverse order. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#if defined(__linux__) && defined(__has_include)
#if __has_include(<X11/Xlib.h>) && __has_include(<X11/extensions/Xrandr.h>) /* glfw3native.h's */
#define VIEW_HAVE_X11 1
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>
#include <sys/socket.h>
#endif
#endif

#include "io/image.h"
#include "view/view_internal.h"

static double clock_ms(clockid_t clock)
{
    struct timespec t;
    clock_gettime(clock, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

static double now_ms(void) { return clock_ms(CLOCK_MONOTONIC); }

/* CPU time of every thread of the process: the tracer's, the driver's. */
static double cpu_ms(void) { return clock_ms(CLOCK_PROCESS_CPUTIME_ID); }

static VkResult create_surface(VkInstance instance, void *user, VkSurfaceKHR *surface)
{
    return glfwCreateWindowSurface(instance, user, NULL, surface);
}

/* ---- start-up ------------------------------------------------------------------------- */

/* Mesa's X11 presentation for CPU devices (without MIT-SHM) writes each frame, width × height
 * × 4 bytes, into the X connection's socket and returns once the kernel holds it all. With the
 * usual send buffer (about 200 kB) the present waits for the server to read most of the frame;
 * one that holds a whole frame lets it return at once, and the server takes the frame in while
 * the next one renders. Best effort: the kernel caps it at net.core.wmem_max, and a GPU's
 * presentation does not go through the socket at all. */
static void fit_x11_send_buffer(int width, int height)
{
#ifdef VIEW_HAVE_X11
    Display *display = glfwGetX11Display();
    if (!display || width <= 0 || height <= 0)
        return;
    int fd = ConnectionNumber(display), want = width * height * 4 + (64 << 10), have = 0;
    socklen_t size = sizeof have;
    if (getsockopt(fd, SOL_SOCKET, SO_SNDBUF, &have, &size) == 0 && have < want)
        setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &want, sizeof want);
#else
    (void)width, (void)height;
#endif
}

static cx_status open_window(view_app *app, cx_diag *d)
{
    if (!glfwInit())
        return diag_fail(d, CX_RUNTIME, "view: cannot initialise GLFW (no display?)");
    if (!glfwVulkanSupported())
        return diag_fail(d, CX_RUNTIME, "view: GLFW finds no Vulkan loader");
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    int w = app->desc.width ? app->desc.width : VIEW_DEFAULT_WIDTH;
    int h = app->desc.height ? app->desc.height : VIEW_DEFAULT_HEIGHT;
    app->window = glfwCreateWindow(w, h, "caustics", NULL, NULL);
    if (!app->window)
        return diag_fail(d, CX_RUNTIME, "view: cannot open a %dx%d window", w, h);
    view_input_install(app);
    return CX_OK;
}

/* Threads for the trace. With a CPU device, the cores are busy while the next frame is traced:
 * lavapipe draws the previous frame, and a software-presenting X server takes the image in.
 * The trace takes half of the cores there; on 2 cores under Xvfb a second thread gains nothing
 * in the light-motion benchmark and often loses a millisecond. A GPU leaves every core to the
 * trace. */
static int view_trace_threads(const vk_context *ctx)
{
    int cores = trace_cpu_count();
    if (ctx->properties.deviceType != VK_PHYSICAL_DEVICE_TYPE_CPU)
        return cores;
    return cores / 2 > 1 ? cores / 2 : 1;
}

static cx_status open_vulkan(view_app *app, cx_diag *d)
{
    uint32_t count = 0;
    const char **extensions = glfwGetRequiredInstanceExtensions(&count);
    if (!extensions)
        return diag_fail(d, CX_RUNTIME, "view: the window system has no Vulkan surface");
    vk_context_desc vk = {.has_device_index = app->desc.has_device,
                          .device_index = app->desc.device,
                          .instance_extensions = extensions,
                          .instance_extension_count = count,
                          .create_surface = create_surface,
                          .surface_user = app->window};
    int size = app->desc.plane_size ? app->desc.plane_size : VIEW_DEFAULT_PLANE_SIZE;
    gpu_renderer_desc rd = {.width = size, .height = size};
    gpu_renderer_desc pd = {.width = size > 1 ? size / 2 : 1, .height = size > 1 ? size / 2 : 1,
                            .single_sample = true};
    if (vk_context_create(&vk, &app->ctx, d) != CX_OK ||
        gpu_renderer_create(&app->ctx, &rd, &app->plane, d) != CX_OK ||
        gpu_renderer_create(&app->ctx, &pd, &app->preview, d) != CX_OK)
        return d->status;
    app->trace_threads = view_trace_threads(&app->ctx);
    int fw, fh;
    glfwGetFramebufferSize(app->window, &fw, &fh);
    vk_swapchain_desc sd = {.width = fw, .height = fh, .vsync = app->desc.vsync};
    if (vk_swapchain_create(&app->ctx, &sd, &app->sc, d) != CX_OK)
        return d->status;
    app->has_swapchain = true;
    fit_x11_send_buffer((int)app->sc.extent.width, (int)app->sc.extent.height);
    if (view_gpu_create(&app->ctx, app->sc.format, app->sc.depth_format, &app->g, d) != CX_OK)
        return d->status;
    view_gpu_bind_plane(&app->ctx, &app->g, gpu_renderer_plane_view(&app->plane));
    app->bound = &app->plane;
    return CX_OK;
}

static void init_settings(view_app *app)
{
    const view_desc *v = &app->desc;
    app->set = (view_settings){.wavelengths = v->wavelengths ? v->wavelengths : 3,
                               .depth = v->depth ? v->depth : TRACE_DEFAULT_DEPTH,
                               .integrate = (gpu_integrate)v->integrate,
                               .dispersion_scale = 1.0,
                               .direct_off = v->direct_off,
                               .gem_off = v->gem_off,
                               .top = v->top,
                               .overlay_off = v->overlay_off};
}

static cx_status load_script(view_app *app, cx_diag *d)
{
    app->scripted = app->desc.frames > 0 || app->desc.script || app->desc.bench;
    if (app->desc.bench)
        return view_bench_script(&app->script, d);
    if (app->desc.script)
        return view_script_load(app->desc.script, &app->script, d);
    return CX_OK;
}

/* ---- one frame ------------------------------------------------------------------------ */

/* The last frame's view GPU time, when the wait had a frame to wait for. */
static void keep_gpu_ms(view_app *app, double ms)
{
    if (ms > 0.0)
        app->view_gpu_ms = ms;
}

/* The exposure and highlight roll-off of `caustics render` (io_tonemap_scale on the plane
 * image): one read-back when a scene loads or the direct light is switched, not per frame.
 * It leaves the plane image in the read-back layout, so the plane is rendered again. */
static cx_status auto_exposure(view_app *app, const gpu_frame_desc *f, cx_diag *d)
{
    gpu_image img = {0};
    gpu_frame_stats st;
    cx_status s = gpu_render_frame(&app->plane, f, &img, &st, d);
    if (s == CX_OK) {
        io_tonemap auto_map = {.auto_exposure = true};
        app->exposure_scale = io_tonemap_scale(img.width, img.height, img.rgb, &auto_map,
                                               &app->exposure_white);
    }
    gpu_image_free(&img);
    app->need_exposure = false;
    app->need_plane = true;
    return s;
}

/* Interactive and benchmark frames: they show a preview while the light or the gem moves,
 * and trace the moving light ahead (view_ahead.c). Other scripted runs trace and render in
 * full in the frame that asked, so their screenshots are comparable. */
static bool motion_frames(const view_app *app) { return !app->scripted || app->desc.bench; }

static void trace_failed(view_app *app, const cx_diag *d)
{
    snprintf(app->message, sizeof app->message, "%s", d->message);
    app->message_error = true;
    diag_print(d);
}

/* Whether the light's direction is all that changed since the latest trace, which succeeded:
 * then the new direction can be traced ahead. */
static bool light_only(const view_app *app)
{
    const view_settings *a = &app->set, *b = &app->traced;
    return motion_frames(app) && app->world.trace_ok && app->world.has_samples &&
           app->world.scene.light_count > 0 && !app->need_mesh &&
           a->wavelengths == b->wavelengths && a->depth == b->depth &&
           a->dispersion_scale == b->dispersion_scale &&
           a->polarization_off == b->polarization_off && a->gem_angle == b->gem_angle;
}

bool view_take_ahead(view_app *app)
{
    cx_diag d = {0};
    if (!view_ahead_take(&app->ahead, &app->world, &d))
        return false;
    if (!app->world.trace_ok)
        trace_failed(app, &d);
    app->need_plane = true;
    return true;
}

/* The trace that ran ahead, if any, becomes the world's: its caustic is this frame's. */
static void take_ahead(view_app *app, view_timing *t)
{
    if (!view_take_ahead(app))
        return;
    t->retraced = true;
    t->trace_ms = app->world.trace_ms;
}

static bool start_ahead(view_app *app)
{
    cx_diag d = {0};
    vec3 direction = view_world_light_direction(&app->world, &app->set);
    if (view_ahead_start(&app->ahead, &app->world, &app->set, direction, app->trace_threads,
                         &d) != CX_OK)
        return false; /* traced in this frame instead */
    app->traced = app->set;
    app->need_trace = false;
    return true;
}

/* Re-trace and re-integrate, each at most once, whatever this frame's events asked. */
static cx_status update_caustic(view_app *app, view_timing *t, cx_diag *d)
{
    bool ahead = false;
    if (app->need_trace && light_only(app)) {
        take_ahead(app, t);
        ahead = start_ahead(app);
    }
    if (app->need_trace) {
        take_ahead(app, t); /* the world may change now */
        view_world_pose(&app->world, &app->set);
        cx_diag trace_d = {0};
        if (view_world_trace(&app->world, &app->set, app->trace_threads, &trace_d) != CX_OK)
            trace_failed(app, &trace_d);
        app->traced = app->set;
        t->retraced = true;
        t->trace_ms = app->world.trace_ms;
        app->need_trace = false;
        app->need_plane = true;
    } else if (!ahead) {
        take_ahead(app, t); /* the light has stopped: its last direction */
    }
    if (app->need_mesh || app->need_plane || app->need_exposure) /* frames may still sample */
        keep_gpu_ms(app, view_gpu_wait(&app->ctx, &app->g));
    if (app->need_mesh && view_gpu_mesh(&app->ctx, &app->g, &app->world.scene, d) != CX_OK)
        return d->status;
    app->need_mesh = false;
    static const trace_result empty;
    gpu_frame_desc f = {.scene = &app->world.scene,
                        .trace = app->world.trace_ok ? &app->world.trace : &empty,
                        .samples = &app->world.samples,
                        .integrate = app->set.integrate,
                        .direct_off = app->set.direct_off};
    if (app->need_exposure && auto_exposure(app, &f, d) != CX_OK)
        return d->status;
    if (!app->need_plane)
        return CX_OK;
    /* While the light or the gem moves, a half-size single-sample preview keeps the frame rate;
     * the full image follows once motion has stopped for VIEW_REFINE_S. Scripted runs other
     * than the benchmark always render in full, so screenshots are comparable. The preview
     * keeps the frame's integration mode: a discrete preview renders about 3 times faster on
     * lavapipe, but breaks every spectral streak into its samples exactly while the user
     * watches the rainbow move. */
    bool preview = t->retraced && motion_frames(app);
    gpu_renderer *target = preview ? &app->preview : &app->plane;
    if (app->bound != target) { /* the view has finished sampling: waited for above */
        view_gpu_bind_plane(&app->ctx, &app->g, gpu_renderer_plane_view(target));
        app->bound = target;
    }
    app->refine_pending = preview;
    app->preview_s = now_ms() * 1e-3;
    double t0 = now_ms();
    if (gpu_render_plane(target, &f, &app->plane_stats, d) != CX_OK)
        return d->status;
    t->plane_ms = now_ms() - t0;
    t->plane_gpu_ms = app->plane_stats.gpu_ms;
    t->reintegrated = app->plane_valid = true;
    app->need_plane = false;
    app->need_draw = true;
    return CX_OK;
}

static void fill_frame(const view_app *app, view_frame *fr)
{
    const scene *s = &app->world.scene;
    const double *e = app->plane_stats.extent;
    double aspect = (double)app->sc.extent.width / (double)app->sc.extent.height;
    vec3 u, v, n = s->plane.normal, eye = view_camera_eye(&app->camera);
    scene_plane_basis(&s->plane, &u, &v);
    double depth = 20.0 * app->camera.size;
    if (app->set.top) {
        view_camera_top_matrix(&s->plane, e, depth, fr->view_proj);
        double c[2] = {0.5 * (e[0] + e[2]), 0.5 * (e[1] + e[3])};
        eye = vec3_madd(vec3_add(vec3_scale(u, c[0]), vec3_scale(v, c[1])), n, s->plane.d + depth);
    } else {
        view_camera_matrix(&app->camera, aspect, fr->view_proj);
    }
    double n_d = optics_ior(&app->world.used_iors[0], OPTICS_LAMBDA_D_NM);
    double f0 = pow((n_d - 1.0) / (n_d + 1.0), 2.0); /* normal-incidence Fresnel reflectance */
    vec3 l = s->lights[0].direction;
    double extent_size = fmax(fabs(e[2] - e[0]), fabs(e[3] - e[1]));
    double half = fmax(3.0 * extent_size, fmax(30.0 * app->camera.size, 3.0 * app->camera.distance));
    const double *tint = s->casters[0].material.attenuation_color;
    float values[][4] = {
        {(float)eye.x, (float)eye.y, (float)eye.z,
         (float)(app->exposure_scale * pow(2.0, app->set.exposure_ev))},
        {(float)l.x, (float)l.y, (float)l.z, (float)f0},
        {(float)n.x, (float)n.y, (float)n.z, (float)s->plane.d},
        {(float)u.x, (float)u.y, (float)u.z, 0.0f},
        {(float)v.x, (float)v.y, (float)v.z, 0.0f},
        {(float)e[0], (float)e[1], (float)e[2], (float)e[3]},
        {(float)(0.5 * (e[0] + e[2])), (float)(0.5 * (e[1] + e[3])), (float)half,
         app->plane_valid ? 1.0f : 0.0f},
        {(float)app->plane_stats.direct_rgb[0], (float)app->plane_stats.direct_rgb[1],
         (float)app->plane_stats.direct_rgb[2],
         isfinite(app->exposure_white) ? (float)app->exposure_white : 0.0f},
        {(float)tint[0], (float)tint[1], (float)tint[2], 0.0f},
    };
    memcpy(fr->eye, values, sizeof values);
}

static cx_status rebuild_swapchain(view_app *app, bool *drawable, cx_diag *d)
{
    int fw, fh;
    glfwGetFramebufferSize(app->window, &fw, &fh);
    *drawable = fw > 0 && fh > 0;
    if (!*drawable)
        return CX_OK; /* minimised: keep the old swapchain until there is an area again */
    VkResult ignored; /* the old swapchain's last frame: out of date or not, it goes */
    view_gpu_present(&app->ctx, &app->g, &app->sc, &ignored);
    view_gpu_wait(&app->ctx, &app->g);
    vk_swapchain_desc sd = {.width = fw, .height = fh, .vsync = app->desc.vsync};
    cx_diag area = {0};
    cx_status s = vk_swapchain_create(&app->ctx, &sd, &app->sc, &area);
    if (s == CX_INPUT) { /* the surface has no area yet: try again on the next frame */
        *drawable = false;
        return CX_OK;
    }
    if (s != CX_OK)
        return diag_fail(d, s, "%s", area.message);
    if (app->sc.format != app->g.colour_format)
        return diag_fail(d, CX_RUNTIME, "view: the surface changed its format");
    fit_x11_send_buffer((int)app->sc.extent.width, (int)app->sc.extent.height);
    app->need_swapchain = false;
    return CX_OK;
}

static void measure_fps(view_app *app)
{
    double t = now_ms() * 1e-3, dt = t - app->last_draw_s;
    if (app->last_draw_s > 0.0 && dt > 0.0)
        app->fps = app->fps > 0.0 ? 0.9 * app->fps + 0.1 / dt : 1.0 / dt;
    app->last_draw_s = t;
}

/* Whether the plane can hide part of a caster: unless the eye and every caster vertex lie
 * strictly on one side of it (then no line of sight to a caster crosses the plane, and the
 * plane, drawn first, can skip the depth test and its writes). */
static bool plane_can_occlude(const view_app *app, const view_frame *fr)
{
    const scene *s = &app->world.scene;
    vec3 eye = vec3_make(fr->eye[0], fr->eye[1], fr->eye[2]);
    double side = vec3_dot(s->plane.normal, eye) - s->plane.d;
    for (int c = 0; c < s->caster_count; c++) {
        const scene_polyhedron *p = &s->casters[c].poly;
        for (int v = 0; v < p->vertex_count; v++)
            if (!(side * (vec3_dot(s->plane.normal, p->vertices[v]) - s->plane.d) > 0.0))
                return true;
    }
    return !(side != 0.0);
}

static cx_status draw(view_app *app, view_timing *t, cx_diag *d)
{
    bool drawable = true;
    if (app->need_swapchain && rebuild_swapchain(app, &drawable, d) != CX_OK)
        return d->status;
    if (!drawable)
        return CX_OK;
    keep_gpu_ms(app, view_gpu_next(&app->ctx, &app->g));
    t->view_gpu_ms = app->view_gpu_ms;
    view_overlay(app);
    view_frame fr;
    fill_frame(app, &fr);
    view_draw desc = {.frame = &fr,
                      .gem = !app->set.gem_off,
                      .screenshot = app->want_screenshot,
                      .plane_depth = plane_can_occlude(app, &fr)};
    VkResult present;
    if (view_draw_frame(&app->ctx, &app->g, &app->sc, &desc, &present, d) != CX_OK)
        return d->status;
    if (present != VK_SUCCESS)
        app->need_swapchain = true; /* out of date or suboptimal: rebuild before the next */
    if (present == VK_ERROR_OUT_OF_DATE_KHR)
        return CX_OK;               /* nothing was drawn; the frame is redone */
    t->drawn = true;
    app->need_draw = false;
    measure_fps(app);
    if (app->want_screenshot) {
        app->want_screenshot = false;
        view_gpu_wait(&app->ctx, &app->g);
        if (view_write_screenshot(&app->g, &app->sc, app->screenshot_path, d) != CX_OK)
            return d->status;
    }
    return CX_OK;
}

/* ---- the loop ------------------------------------------------------------------------- */

/* Shows a frame left waiting by a deferred present. One the window system rejected as out of
 * date is drawn again into the rebuilt swapchain. */
static void flush_present(view_app *app)
{
    VkResult r;
    view_gpu_present(&app->ctx, &app->g, &app->sc, &r);
    if (r != VK_SUCCESS)
        app->need_swapchain = true;
    if (r == VK_ERROR_OUT_OF_DATE_KHR)
        app->need_draw = true;
}

static bool busy(view_app *app)
{
    int fw, fh;
    glfwGetFramebufferSize(app->window, &fw, &fh);
    bool work = app->need_trace || app->ahead.running || app->need_plane || app->need_mesh ||
                app->need_draw || app->want_screenshot;
    return work && fw > 0 && fh > 0; /* minimised: nothing can be drawn until it is restored */
}

static void wait_or_poll(view_app *app)
{
    glfwPollEvents();
    if (app->scripted || busy(app))
        return; /* a frame to draw: a deferred present goes out with it */
    flush_present(app); /* the loop may sleep: show the last frame first */
    if (busy(app))
        return;
    double refine_in = app->preview_s + VIEW_REFINE_S - now_ms() * 1e-3;
    if (app->refine_pending)
        glfwWaitEventsTimeout(refine_in > 0.0 ? refine_in : 0.0);
    else
        glfwWaitEvents(); /* nothing to do until something happens */
}

static void apply_script(view_app *app)
{
    view_script *s = &app->script;
    while (s->next < s->count && s->actions[s->next].frame <= app->frame)
        view_apply(app, &s->actions[s->next++]);
}

static bool finished(const view_app *app)
{
    if (app->quit || glfwWindowShouldClose(app->window))
        return true;
    if (app->desc.frames > 0)
        return app->frame >= app->desc.frames;
    if (app->scripted && !app->desc.bench)
        return app->script.next >= app->script.count &&
               (app->script.count == 0 || app->frame > app->script.actions[app->script.count - 1].frame);
    return false;
}

static cx_status frame(view_app *app, cx_diag *d)
{
    double t0 = now_ms(), c0 = cpu_ms();
    wait_or_poll(app);
    apply_script(app);
    if (app->refine_pending && !app->need_trace && !app->ahead.running &&
        now_ms() * 1e-3 >= app->preview_s + VIEW_REFINE_S) {
        app->need_plane = true; /* motion has stopped: the full image replaces the preview */
        app->refine_pending = false;
    }
    if (app->desc.frames > 0 && app->frame == app->desc.frames - 1 && app->desc.screenshot) {
        snprintf(app->screenshot_path, sizeof app->screenshot_path, "%s", app->desc.screenshot);
        app->want_screenshot = true;
    }
    view_timing t = {.frame = app->frame};
    if (update_caustic(app, &t, d) != CX_OK)
        return d->status;
    if ((app->need_draw || app->want_screenshot) && draw(app, &t, d) != CX_OK)
        return d->status;
    if (!t.drawn)
        flush_present(app); /* nothing followed the last frame: show it now */
    t.frame_ms = now_ms() - t0;
    t.cpu_ms = cpu_ms() - c0;
    t.wavelengths = app->world.has_samples ? app->world.samples.count : 0;
    t.depth = app->set.depth;
    t.integrate = app->set.integrate;
    t.beams = app->world.trace_ok ? app->world.trace.stats.beams : 0;
    app->frame++;
    return view_timing_add(app, &t, d);
}

static cx_status run(view_app *app, cx_diag *d)
{
    const char *path = app->desc.scene_path;
    init_settings(app);
    if (load_script(app, d) != CX_OK || view_world_load(&app->world, &app->desc, path, d) != CX_OK ||
        open_window(app, d) != CX_OK || open_vulkan(app, d) != CX_OK)
        return d->status;
    view_reset(app);
    while (!finished(app))
        if (frame(app, d) != CX_OK)
            return d->status;
    flush_present(app);
    return CX_OK;
}

static void close_all(view_app *app)
{
    if (app->ctx.device)
        vkDeviceWaitIdle(app->ctx.device);
    view_gpu_destroy(&app->ctx, &app->g);
    if (app->has_swapchain)
        vk_swapchain_destroy(&app->ctx, &app->sc);
    view_ahead_free(&app->ahead); /* before the world it reads */
    gpu_renderer_destroy(&app->preview);
    gpu_renderer_destroy(&app->plane);
    vk_context_destroy(&app->ctx);
    if (app->window)
        glfwDestroyWindow(app->window);
    glfwTerminate();
    view_world_free(&app->world);
    view_script_free(&app->script);
    free(app->timings);
}

int view_run(const view_desc *desc)
{
    static view_app app;
    memset(&app, 0, sizeof app);
    app.desc = *desc;
    cx_diag d = {0};
    cx_status s = run(&app, &d);
    if (app.desc.timings && app.timing_count > 0 && s == CX_OK)
        s = view_write_timings(&app, app.desc.timings, &d);
    if (s == CX_OK && app.desc.bench)
        view_bench_report(&app);
    close_all(&app);
    if (s != CX_OK) {
        diag_print(&d);
        return s;
    }
    if (app.ctx.validation && app.ctx.message_count > 0) {
        fprintf(stderr, "caustics: %d Vulkan validation message(s)\n", app.ctx.message_count);
        return CX_RUNTIME;
    }
    return 0;
}
