#include "common/diag.h"

#include <stdio.h>
#include <string.h>

static int diag_quiet;

cx_status diag_fail(cx_diag *d, cx_status status, const char *fmt, ...)
{
    if (d && d->status == CX_OK) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(d->message, sizeof d->message, fmt, ap);
        va_end(ap);
        /* One line, always: a message built from hostile bytes may carry newlines. */
        for (char *c = d->message; *c; c++)
            if (*c == '\n' || *c == '\r')
                *c = ' ';
        d->status = status;
    }
    return status;
}

void diag_print(const cx_diag *d)
{
    fprintf(stderr, "caustics: %s\n", d->message[0] ? d->message : "unknown error");
}

void diag_set_quiet(int quiet) { diag_quiet = quiet; }

void diag_warn(const char *fmt, ...)
{
    if (diag_quiet)
        return;
    char line[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    for (char *c = line; *c; c++)
        if (*c == '\n' || *c == '\r')
            *c = ' ';
    fprintf(stderr, "caustics: warning: %s\n", line);
}
