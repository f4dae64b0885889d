/* A progress bar on stderr for long work (cli.h). */
#include <stdio.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"

#define PROGRESS_DELAY_S 0.5  /* work that ends sooner shows no bar */
#define PROGRESS_PERIOD_S 0.1 /* the most often it is redrawn */
#define PROGRESS_WIDTH 30

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

void cli_progress_begin(cli_progress *p, const char *what)
{
    *p = (cli_progress){.what = what, .t0 = now_s(), .tty = isatty(fileno(stderr)) == 1};
}

void cli_progress_update(cli_progress *p, double fraction)
{
    if (!p->tty)
        return;
    double t = now_s(), elapsed = t - p->t0;
    if (elapsed < PROGRESS_DELAY_S || (p->shown && t - p->last < PROGRESS_PERIOD_S))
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

void cli_progress_end(cli_progress *p)
{
    if (p->shown)
        fprintf(stderr, "\r\033[K");
    fflush(stderr);
    p->shown = false;
}
