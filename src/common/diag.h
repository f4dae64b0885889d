/* Results and diagnostics shared by every module.
 *
 * A fallible function returns a cx_status and, on failure, fills a cx_diag with one line
 * that names the file (or option) and the problem. The status values are the program's
 * exit codes (DESIGN §10): 0 success, 1 runtime failure, 2 bad input or arguments.
 *
 *     cx_diag d = {0};
 *     if (scene_load(path, &desc, &scene, &d) != CX_OK) { diag_print(&d); return d.status; }
 */
#ifndef CAUSTICS_DIAG_H
#define CAUSTICS_DIAG_H

#include <stdarg.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum cx_status {
    CX_OK = 0,
    CX_RUNTIME = 1, /* the machine failed us: no device, out of memory, I/O error on output */
    CX_INPUT = 2,   /* the user's input is wrong: bad file, bad option value */
} cx_status;

typedef struct cx_diag {
    cx_status status;
    char message[512];
} cx_diag;

/* Records the first failure (later ones keep the first message) and returns its status. */
cx_status diag_fail(cx_diag *d, cx_status status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Prints "caustics: <message>" on stderr, one line. */
void diag_print(const cx_diag *d);
/* Prints "caustics: warning: <message>" on stderr unless warnings are silenced. */
void diag_warn(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void diag_set_quiet(int quiet);

#ifdef __cplusplus
}
#endif

#endif
