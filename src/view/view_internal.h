/* Internal to src/view: the viewer's state and the functions its files share. */
#ifndef CAUSTICS_VIEW_INTERNAL_H
#define CAUSTICS_VIEW_INTERNAL_H

#include <pthread.h>
#include <stdbool.h>

#include "gpu/gpu_render.h"
#include "gpu/vk_context.h"
#include "gpu/vk_swapchain.h"
#include "trace/trace.h"
#include "view/view.h"
#include "view/view_layout.h"

/* ---- scripts (view_script.c) ---------------------------------------------------------- */

typedef enum view_action_kind {
    VIEW_ACTION_ORBIT,      /* a, b: yaw and pitch in degrees (left drag) */
    VIEW_ACTION_PAN,        /* a, b: fractions of the view's height (middle drag) */
    VIEW_ACTION_ZOOM,       /* a: wheel steps, positive towards the target */
    VIEW_ACTION_LIGHT,      /* a, b: azimuth and zenith angle steps in degrees (right drag) */
    VIEW_ACTION_KEY,        /* key: a GLFW key code, mods: GLFW modifier bits */
    VIEW_ACTION_DROP,       /* path: a file dropped on the window */
    VIEW_ACTION_SCREENSHOT, /* path: PNG of this frame */
    VIEW_ACTION_RESIZE,     /* a, b: new window size */
    VIEW_ACTION_REDRAW,     /* draw the frame although nothing changed (benchmarks) */
    VIEW_ACTION_QUIT,
} view_action_kind;

typedef struct view_action {
    long frame; /* the frame it applies to, counted from 0 */
    view_action_kind kind;
    double a, b;
    int key, mods;
    char path[1024];
} view_action;

typedef struct view_script {
    int count, capacity, next;
    view_action *actions; /* in frame order */
} view_script;

/* Parses a script: one action per line, "FRAME ACTION ARGS", '#' starts a comment. */
cx_status view_script_parse(const char *text, const char *name, view_script *s, cx_diag *d);
cx_status view_script_load(const char *path, view_script *s, cx_diag *d);
cx_status view_script_add(view_script *s, const view_action *a, cx_diag *d);
void view_script_free(view_script *s);
/* GLFW key code of a name ("H", "LEFT", "EQUAL", ...); -1 when unknown. */
int view_key_from_name(const char *name);

/* ---- camera (view_camera.c) ----------------------------------------------------------- */

typedef struct view_camera {
    vec3 target;
    vec3 up;           /* the plane's normal */
    vec3 u, v;         /* the plane's axes (scene_plane_basis): yaw 0 looks along −u */
    double distance;   /* eye to target */
    double yaw, pitch; /* radians; pitch above the plane */
    double yfov;       /* radians */
    double size;       /* the scene's size, for near / far and pan speed */
} view_camera;

/* A camera looking at the casters from the glTF camera when the scene has one, else from
 * 35° above the plane. */
view_camera view_camera_make(const scene *s);
vec3 view_camera_eye(const view_camera *c);
/* Clip-from-world (Vulkan clip space: y down, depth 0..1), column-major. */
void view_camera_matrix(const view_camera *c, double aspect, float out[4][4]);
/* Straight down the plane normal, the extent filling the window (u to the right, v down). */
void view_camera_top_matrix(const scene_plane *plane, const double extent[4], double depth,
                            float out[4][4]);

/* ---- the scene and its trace (view_world.c) ------------------------------------------- */

typedef struct view_settings {
    int wavelengths, depth;
    gpu_integrate integrate;
    double dispersion_scale;
    double exposure_ev;
    bool polarization_off, direct_off, gem_off, top, help, overlay_off;
    double gem_angle;                   /* radians about the plane normal */
    double light_azimuth, light_zenith; /* radians, about the plane normal */
} view_settings;

typedef struct view_world {
    scene scene;
    optics_ior_model *iors;      /* the file's (and the command line's) n(λ) per caster */
    optics_ior_model *used_iors; /* after the dispersion scale */
    vec3 **original;             /* each caster's vertices as loaded */
    scene_plane **original_planes;
    vec3 centre;                 /* the casters' centre: the gem turns about it */
    optics_samples samples;
    bool has_samples;
    trace_result trace;
    bool trace_ok;
    double trace_ms;
} view_world;

/* Loads path into w (through desc->load when given); on failure w is untouched. */
cx_status view_world_load(view_world *w, const view_desc *desc, const char *path, cx_diag *d);
void view_world_free(view_world *w);
/* The light direction and the gem's rotation from the settings, applied to the scene. */
void view_world_pose(view_world *w, const view_settings *s);
/* The direction light 0 travels for the settings' azimuth and zenith angle. */
vec3 view_world_light_direction(const view_world *w, const view_settings *s);
/* What view_world_trace traces, for scene sc (w's scene or a copy of it) with w's samples
 * and n(λ). */
trace_desc view_world_trace_desc(const view_world *w, const scene *sc, const view_settings *s,
                                 int threads);
/* Light azimuth and zenith angle of the scene's light as loaded. */
void view_world_light_angles(const view_world *w, double *azimuth, double *zenith);
/* Samples and trace for the settings, on `threads` threads; on failure trace_ok is false
 * (and d says why). */
cx_status view_world_trace(view_world *w, const view_settings *s, int threads, cx_diag *d);

/* ---- the trace of a light that moves (view_ahead.c) ---------------------------------- */
/* While the light moves, each frame traces its new direction on a worker thread and renders
 * the caustic of the direction traced in the frame before: on a CPU device, rasterising the
 * preview keeps about one core busy, and the trace takes the other. The caustic and the
 * shadow then lag the light by one frame, and stay consistent with each other: the world's
 * light 0 is set to the traced direction when its result is taken. */
typedef struct view_ahead {
    pthread_t thread;
    bool running, threaded; /* threaded: on its own thread, to be joined */
    scene scene;          /* the world's scene, light 0 the direction being traced */
    scene_light *lights;  /* its own copy of the lights */
    int light_capacity;
    trace_desc desc;
    trace_result result;  /* exchanged with the world's when taken */
    cx_status status;
    cx_diag diag;
} view_ahead;

/* Starts tracing w's scene with light 0 travelling along direction, with w's samples and
 * n(λ) and s's depth and polarisation. Until view_ahead_take, nothing may change w's
 * casters, samples or n(λ) (the worker reads them), nor its trace. */
cx_status view_ahead_start(view_ahead *a, const view_world *w, const view_settings *s,
                           vec3 direction, int threads, cx_diag *d);
/* Waits for the running trace, if any (false when none ran). Its result becomes w's trace
 * and its direction w's light 0; a failure leaves w->trace_ok false and says why in d. */
bool view_ahead_take(view_ahead *a, view_world *w, cx_diag *d);
void view_ahead_free(view_ahead *a);

/* ---- GPU side (view_gpu.c, view_draw.c) ----------------------------------------------- */

#define VIEW_TEXT_MAX_VERTICES 60000
/* Frames recorded ahead of the GPU: while the window system takes one frame in (on a CPU
 * device the next acquire waits for the X server to read it), the next one renders. */
#define VIEW_FRAMES_IN_FLIGHT 2

/* What one frame in flight owns: the host writes its uniforms and overlay while the other
 * slot's frame may still be rendering. */
typedef struct view_slot {
    VkCommandBuffer cmd;
    VkFence fence;
    bool fence_pending, queries_written;
    VkSemaphore acquired;   /* the swapchain image is ready to be drawn */
    VkDescriptorSet set;    /* this slot's frame uniforms and the shared plane sampler */
    vk_buffer frame;        /* view_frame, host-visible */
    vk_buffer text;         /* view_text_vertex triangles */
    long text_vertices;
    vk_buffer times;        /* the frame's two timestamps, copied out by its own commands */
} view_slot;

typedef struct view_gpu {
    VkDescriptorSetLayout set_layout;
    VkPipelineLayout layout;
    VkDescriptorPool pool;
    VkSampler sampler;
    VkPipeline plane, plane_direct, gem_back, gem_front, edges, overlay;
    vk_buffer mesh;         /* gem triangles then edge lines, view_vertex */
    long triangle_vertices, edge_vertices;
    vk_buffer screenshot;   /* read-back of one swapchain image */
    view_slot slots[VIEW_FRAMES_IN_FLIGHT];
    int slot;               /* the slot being filled, after view_gpu_next */
    VkSemaphore rendered[VK_SWAPCHAIN_MAX_IMAGES];
    VkQueryPool queries;    /* two timestamps per slot */
    bool defer_present;     /* present each frame just before the next one is submitted */
    bool present_pending;   /* a submitted frame waits for its present */
    uint32_t pending_image;
    VkFormat colour_format; /* the pipelines were built for it */
} view_gpu;

cx_status view_gpu_create(const vk_context *ctx, VkFormat colour, VkFormat depth, view_gpu *g,
                          cx_diag *d);
void view_gpu_destroy(const vk_context *ctx, view_gpu *g);
/* Rebuilds the gem's face and edge vertices from the scene (the GPU must be idle). */
cx_status view_gpu_mesh(const vk_context *ctx, view_gpu *g, const scene *s, cx_diag *d);
/* Points the plane sampler at the renderer's image (no frame may be in flight). */
void view_gpu_bind_plane(const vk_context *ctx, view_gpu *g, VkImageView plane);
/* Waits for every frame in flight; returns the latest one's GPU time in ms (0 without
 * timestamps or when none was in flight). */
double view_gpu_wait(const vk_context *ctx, view_gpu *g);
/* Moves to the next slot and waits for the frame it last held; returns that frame's GPU
 * time as view_gpu_wait does. The slot's uniforms and overlay may then be written. */
double view_gpu_next(const vk_context *ctx, view_gpu *g);
/* Presents the frame left waiting by a deferred present, if any; its result in *present. */
void view_gpu_present(const vk_context *ctx, view_gpu *g, const vk_swapchain *sc,
                      VkResult *present);

typedef struct view_draw {
    const view_frame *frame;
    bool gem, screenshot;
    bool plane_depth; /* the plane takes part in the depth test (it can hide part of the gem) */
} view_draw;

/* Records and submits one frame into the swapchain of the current slot (view_gpu_next
 * first), then presents it; or, with g->defer_present, presents the frame before it between
 * recording and submitting this one, and leaves this one pending (view_gpu_present).
 * VK_ERROR_OUT_OF_DATE_KHR and VK_SUBOPTIMAL_KHR of the acquire or of the present come back
 * in *present (the caller rebuilds the swapchain). With screenshot, the image is also copied
 * to g->screenshot (view_gpu_wait, then read it). */
cx_status view_draw_frame(const vk_context *ctx, view_gpu *g, const vk_swapchain *sc,
                          const view_draw *desc, VkResult *present, cx_diag *d);
/* Writes the last screenshot copy as an 8-bit RGB PNG. */
cx_status view_write_screenshot(const view_gpu *g, const vk_swapchain *sc, const char *path,
                                cx_diag *d);

/* ---- overlay text (view_text.c) -------------------------------------------------------- */

/* Appends lines of text at pixel (x, y) on a dark panel; returns the vertices written. */
long view_text_panel(view_text_vertex *out, long capacity, float x, float y, float scale,
                     const char *text, unsigned rgba);

/* ---- the application (view_app.c, view_input.c, view_report.c) ----------------------- */

typedef struct view_timing {
    long frame;
    double frame_ms;      /* wall time of the whole loop iteration */
    double trace_ms;      /* CPU trace, 0 when not re-traced */
    double plane_ms;      /* re-integration on the GPU, wall time, 0 when not redone */
    double plane_gpu_ms;  /* ... its GPU time */
    double view_gpu_ms;   /* the view pass's GPU time (of an earlier drawn frame) */
    double cpu_ms;        /* CPU time of all the process's threads during the iteration */
    bool drawn, retraced, reintegrated;
    int wavelengths, depth;
    gpu_integrate integrate;
    long beams;
} view_timing;

struct GLFWwindow;

/* Seconds without motion after which a preview is replaced by the full caustic image. */
#define VIEW_REFINE_S 0.15

typedef struct view_app {
    view_desc desc;
    int trace_threads; /* view_trace_threads */
    struct GLFWwindow *window;
    vk_context ctx;
    gpu_renderer plane;
    gpu_renderer preview;       /* half size, one sample: drawn while the light or gem moves */
    const gpu_renderer *bound;  /* the renderer whose image the view samples */
    bool refine_pending;        /* a preview is shown: redo it in full once motion stops */
    double preview_s;           /* when the last preview was made */
    vk_swapchain sc;
    bool has_swapchain;
    view_gpu g;
    view_world world;
    view_ahead ahead;      /* the trace of the light's latest direction, while it moves */
    view_settings traced;  /* the settings of the latest trace started */
    view_settings set;
    view_camera camera;
    view_script script;
    bool scripted; /* frames, script or bench: run flat out, never wait for events */
    bool need_trace, need_plane, need_mesh, need_draw, need_swapchain, need_exposure, quit;
    double exposure_scale, exposure_white; /* auto exposure, as `caustics render` does */
    bool plane_valid;
    gpu_frame_stats plane_stats;
    char message[1200];
    bool message_error;
    bool want_screenshot;
    char screenshot_path[1024];
    int screenshot_count;
    long frame;
    int drag_button; /* -1: none */
    double last_x, last_y;
    view_timing *timings;
    long timing_count, timing_capacity;
    double fps, last_draw_s, view_gpu_ms;
    cx_diag fatal;
} view_app;

/* Input and actions (view_input.c): every mouse, key and drop event and every script action
 * goes through these, and they only mark what the next frame must redo. */
void view_input_install(view_app *app);
void view_apply(view_app *app, const view_action *a);
void view_key(view_app *app, int key, int mods);
void view_drop(view_app *app, const char *path);
/* The trace running ahead, if any, becomes the world's (a failure is reported like any
 * trace's); false when none was running (view_app.c). */
bool view_take_ahead(view_app *app);
/* Settings and camera for a newly loaded scene. */
void view_reset(view_app *app);

/* Readout, help and timings (view_report.c). */
void view_overlay(view_app *app);
cx_status view_timing_add(view_app *app, const view_timing *t, cx_diag *d);
cx_status view_write_timings(const view_app *app, const char *path, cx_diag *d);
/* The benchmark's actions, and its summary on stdout. */
cx_status view_bench_script(view_script *s, cx_diag *d);
void view_bench_report(const view_app *app);
const char *view_mode_name(gpu_integrate mode);

#endif
