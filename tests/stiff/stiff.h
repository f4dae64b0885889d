/* Helpers shared by the stiff-case tests: scenes built in code, independent geometry and
 * Fresnel references, and the invariants every traced result must keep. */
#ifndef CAUSTICS_TEST_STIFF_H
#define CAUSTICS_TEST_STIFF_H

#include "../trace/fixtures.h"

/* A right prism: the convex polygon xy[0..n) (counter-clockwise) extruded from z0 to z1. */
void stiff_extrude(scene_polyhedron *p, const double (*xy)[2], int n, double z0, double z1);
/* Area of the polyhedron's silhouette seen along unit direction d: the 2-D convex hull of
 * the vertices projected on the plane perpendicular to d (Andrew's monotone chain). */
double stiff_silhouette_area(const scene_polyhedron *p, vec3 d);
/* Area of the footprint that beam b's polygon, moved along its direction, leaves on the
 * plane. */
double stiff_footprint_area(const trace_result *r, const trace_beam *b, const scene_plane *pl);
/* Unpolarised Fresnel reflectance from index n1 into n2 at cos θ_i, in long double from the
 * textbook amplitudes (1 under total internal reflection). */
double stiff_fresnel_r(double cos_i, double n1, double n2);
/* Traces and checks the invariants every result must keep: finite beams, energy balance to
 * 1e-12, plane flux within exit flux, incident flux = E × silhouette area. False (with a
 * line on stderr naming `what`) when the trace fails or an invariant breaks. */
bool stiff_trace(const trace_desc *desc, trace_result *r, const char *what);
/* Seconds of monotonic time. */
double stiff_now(void);
/* Flux of the exit beams whose path is the given one (kinds and faces, `count` events). */
double stiff_path_flux(const trace_result *r, const trace_event *path, int count);

#endif
