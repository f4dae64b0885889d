/* The one header shared by the viewer's C code and its shaders (shaders/view_*): bindings,
 * the per-frame uniform block and the vertex formats. Layout macros come from
 * gpu/gpu_layout.h; every member is a vec4 so std140 and C agree without padding. */
#ifndef CAUSTICS_VIEW_LAYOUT_H
#define CAUSTICS_VIEW_LAYOUT_H

#include "gpu/gpu_layout.h"

#define VIEW_BINDING_FRAME 0 /* uniform view_frame */
#define VIEW_BINDING_PLANE 1 /* sampler2D: the caustic on the plane, RGBA32F, linear */

/* Everything a view frame's shaders read. Plane coordinates are absolute (a, b) = (u·x, v·x)
 * of scene_plane_basis; the plane texture's texel (i, j) covers (x0 + (i + ½)(x1 − x0)/W,
 * z0 + (j + ½)(z1 − z0)/H), as gpu_render.h defines. */
GPU_STRUCT_BEGIN(view_frame)
    GPU_VEC4(view_proj[4]); /* columns of the clip-from-world matrix */
    GPU_VEC4(eye);          /* xyz: camera position; w: exposure scale (linear) */
    GPU_VEC4(light);        /* xyz: unit direction the light travels; w: gem reflectance F0 */
    GPU_VEC4(plane_n);      /* xyz: unit normal; w: d, the plane is n·x = d */
    GPU_VEC4(plane_u);      /* xyz: first plane axis */
    GPU_VEC4(plane_v);      /* xyz: second plane axis */
    GPU_VEC4(extent);       /* the texture's region: x0, z0, x1, z1 */
    GPU_VEC4(quad);         /* the drawn plane: centre a, b; half size; w: 1 when textured */
    GPU_VEC4(direct);       /* rgb: direct irradiance outside the texture; w: roll-off white
                               (scaled luminance, 0: no roll-off) */
    GPU_VEC4(tint);         /* rgb: the gem's colour; w: unused */
GPU_STRUCT_END(view_frame)

/* Gem faces and facet edges: world position and the face's outward normal. */
GPU_STRUCT_BEGIN(view_vertex)
    GPU_VEC3(position);
    GPU_VEC3(normal);
GPU_STRUCT_END(view_vertex)

/* Overlay text and panels: window pixels (top-left origin) and an RGBA8 colour. */
GPU_STRUCT_BEGIN(view_text_vertex)
    GPU_VEC2(position);
    GPU_UINT(rgba);
GPU_STRUCT_END(view_text_vertex)

#ifndef VULKAN
_Static_assert(sizeof(view_frame) == 13 * 16, "view_frame must match std140");
_Static_assert(sizeof(view_vertex) == 24, "view_vertex is two packed vec3");
_Static_assert(sizeof(view_text_vertex) == 12, "view_text_vertex is vec2 + RGBA8");
#endif

#endif
