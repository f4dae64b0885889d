/* A progress bar on stderr for long work (cli.h). */
#include <stdio.h>
#include <unistd.h>

#include "cli/cli.h"

#define PROGRESS_DELAY_S 0.5  /* work that ends sooner shows no bar */
#define PROGRESS_PERIOD_S 0.1 /* the most often it is redrawn */
#define PROGRESS_WIDTH 30

void cli_progress_begin(cli_progress *p, const char *what)
{
    double t = 1e-3 * cli_now_ms();
    *p = (cli_progress){.what = what, .begin = t, .t0 = t, .tty = isatty(fileno(stderr)) == 1};
}

void cli_progress_update(cli_progress *p, double fraction)
{
    if (!p->tty)
        return;
    double t = 1e-3 * cli_now_ms(), elapsed = t - p->t0;
    if (t - p->begin < PROGRESS_DELAY_S || (p->shown && t - p->last < PROGRESS_PERIOD_S))
        return;
    fraction = fraction > 0.0 ? (fraction < 1.0 ? fraction : 1.0) : 0.0;
    char bar[PROGRESS_WIDTH + 1];
    int done = (int)(fraction * PROGRESS_WIDTH);
    for (int k = 0; k < PROGRESS_WIDTH; k++)
        bar[k] = k < done ? '#' : '.';
    bar[PROGRESS_WIDTH] = '\0';
    if (fraction > 0.0)
        fprintf(stderr, "\r%s [%s] %3.0f %%, %.0f s left ", p->what, bar, 100.0 * fraction,
                elapsed * (1.0 - fraction) / fraction);
    else
        fprintf(stderr, "\r%s [%s] %3.0f %% ", p->what, bar, 0.0);
    fflush(stderr);
    p->shown = true;
    p->last = t;
}

void cli_progress_restart(cli_progress *p, const char *what)
{
    p->what = what;
    p->t0 = 1e-3 * cli_now_ms();
}

/* A trace's passes as a bar: "trace" for a single one, with the pass and its cut-off when
 * --min-flux auto runs several; then the batching of the beams. */
static void trace_progress(void *user, int pass, double min_flux, double done)
{
    cli_trace_bar *b = user;
    if (pass != b->pass) {
        b->pass = pass;
        if (pass == TRACE_PROGRESS_BATCHING)
            snprintf(b->label, sizeof b->label, "trace, batching the beams");
        else
            snprintf(b->label, sizeof b->label, "trace, pass %d at min-flux %g", pass + 1,
                     min_flux);
        cli_progress_restart(&b->bar, b->label);
    }
    cli_progress_update(&b->bar, done);
}

void cli_trace_bar_begin(cli_trace_bar *b, trace_desc *desc)
{
    snprintf(b->label, sizeof b->label, "trace");
    b->pass = 0;
    cli_progress_begin(&b->bar, b->label);
    desc->progress = trace_progress;
    desc->progress_user = b;
}

void cli_progress_end(cli_progress *p)
{
    if (p->shown)
        fprintf(stderr, "\r\033[K");
    fflush(stderr);
    p->shown = false;
}
