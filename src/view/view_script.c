/* Scripts: timed actions replayed through the same paths as the mouse, keys and drops.
 *
 *     # frame action arguments        (frames count from 0; '#' starts a comment)
 *     0   orbit 15 -5                 yaw, pitch in degrees (left drag)
 *     2   pan 0.1 0                   fractions of the view height (middle drag)
 *     3   zoom 2                      wheel steps (positive: closer)
 *     4   light 10 5                  light azimuth, zenith angle steps in degrees (right drag)
 *     5   key H                       a key press; "key shift+E" with a modifier
 *     6   drop models/prism.gltf      a file dropped on the window
 *     7   screenshot out.png          PNG of this frame
 *     8   resize 640 480              the window's new size
 *     9   redraw                      draw although nothing changed
 *     10  quit
 *
 * Actions of one frame apply in file order before the frame is drawn. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <GLFW/glfw3.h>

#include "view/view_internal.h"

#define MAX_SCRIPT_BYTES (4 << 20)

typedef struct key_name {
    const char *name;
    int key;
} key_name;

static const key_name key_names[] = {
    {"LEFT", GLFW_KEY_LEFT},         {"RIGHT", GLFW_KEY_RIGHT},
    {"UP", GLFW_KEY_UP},             {"DOWN", GLFW_KEY_DOWN},
    {"EQUAL", GLFW_KEY_EQUAL},       {"MINUS", GLFW_KEY_MINUS},
    {"LEFT_BRACKET", GLFW_KEY_LEFT_BRACKET}, {"RIGHT_BRACKET", GLFW_KEY_RIGHT_BRACKET},
    {"COMMA", GLFW_KEY_COMMA},       {"PERIOD", GLFW_KEY_PERIOD},
    {"ESCAPE", GLFW_KEY_ESCAPE},     {"SPACE", GLFW_KEY_SPACE},
    {"F1", GLFW_KEY_F1},
};

int view_key_from_name(const char *name)
{
    if (name[0] && !name[1] && isalnum((unsigned char)name[0]))
        return toupper((unsigned char)name[0]); /* GLFW codes of A–Z and 0–9 are ASCII */
    for (size_t k = 0; k < sizeof key_names / sizeof key_names[0]; k++)
        if (strcmp(name, key_names[k].name) == 0)
            return key_names[k].key;
    return -1;
}

cx_status view_script_add(view_script *s, const view_action *a, cx_diag *d)
{
    if (s->count == s->capacity) {
        int grown = s->capacity ? 2 * s->capacity : 64;
        view_action *more = realloc(s->actions, sizeof *more * (size_t)grown);
        if (!more)
            return diag_fail(d, CX_RUNTIME, "out of memory for the script");
        s->actions = more;
        s->capacity = grown;
    }
    s->actions[s->count++] = *a;
    return CX_OK;
}

void view_script_free(view_script *s)
{
    free(s->actions);
    *s = (view_script){0};
}

static cx_status parse_key(const char *arg, view_action *a, const char *where, cx_diag *d)
{
    const char *name = arg;
    if (strncmp(arg, "shift+", 6) == 0) {
        a->mods = GLFW_MOD_SHIFT;
        name = arg + 6;
    }
    a->key = view_key_from_name(name);
    if (a->key < 0)
        return diag_fail(d, CX_INPUT, "%s: unknown key '%s'", where, arg);
    return CX_OK;
}

typedef struct verb {
    const char *name;
    view_action_kind kind;
    int numbers; /* numeric arguments; -1: one word (key or path) */
} verb;

static const verb verbs[] = {
    {"orbit", VIEW_ACTION_ORBIT, 2},   {"pan", VIEW_ACTION_PAN, 2},
    {"zoom", VIEW_ACTION_ZOOM, 1},     {"light", VIEW_ACTION_LIGHT, 2},
    {"key", VIEW_ACTION_KEY, -1},      {"drop", VIEW_ACTION_DROP, -1},
    {"screenshot", VIEW_ACTION_SCREENSHOT, -1}, {"resize", VIEW_ACTION_RESIZE, 2},
    {"redraw", VIEW_ACTION_REDRAW, 0}, {"quit", VIEW_ACTION_QUIT, 0},
};

/* Exactly `want` finite numbers (at most 2) and nothing else. */
static cx_status parse_numbers(const char *text, int want, double v[2])
{
    const char *p = text;
    for (int k = 0; k < want; k++) {
        char *end;
        v[k] = strtod(p, &end);
        if (end == p || !isfinite(v[k]))
            return CX_INPUT;
        p = end;
    }
    while (isspace((unsigned char)*p))
        p++;
    return *p ? CX_INPUT : CX_OK;
}

/* One line, comments and blank lines already removed. */
static cx_status parse_line(char *line, const char *where, view_action *a, cx_diag *d)
{
    char word[32], rest[1024] = "";
    long frame;
    int used = 0;
    if (sscanf(line, "%ld %31s %n", &frame, word, &used) < 2 || frame < 0)
        return diag_fail(d, CX_INPUT, "%s: expected 'FRAME ACTION ARGS'", where);
    *a = (view_action){.frame = frame};
    snprintf(rest, sizeof rest, "%s", line + used);
    for (size_t k = 0; k < sizeof verbs / sizeof verbs[0]; k++) {
        if (strcmp(word, verbs[k].name) != 0)
            continue;
        a->kind = verbs[k].kind;
        char extra[8];
        if (verbs[k].numbers < 0) {
            if (sscanf(rest, "%1023s %7s", a->path, extra) != 1)
                return diag_fail(d, CX_INPUT, "%s: '%s' takes one argument", where, word);
            return a->kind == VIEW_ACTION_KEY ? parse_key(a->path, a, where, d) : CX_OK;
        }
        double v[2] = {0, 0};
        if (parse_numbers(rest, verbs[k].numbers, v) != CX_OK)
            return diag_fail(d, CX_INPUT, "%s: '%s' takes %d number(s)", where, word,
                             verbs[k].numbers);
        a->a = v[0], a->b = v[1];
        return CX_OK;
    }
    return diag_fail(d, CX_INPUT, "%s: unknown action '%s'", where, word);
}

cx_status view_script_parse(const char *text, const char *name, view_script *s, cx_diag *d)
{
    *s = (view_script){0};
    int line_no = 0;
    for (const char *p = text; *p;) {
        const char *end = strchr(p, '\n');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        char line[2048];
        line_no++;
        if (len >= sizeof line) {
            view_script_free(s);
            return diag_fail(d, CX_INPUT, "%s:%d: line too long", name, line_no);
        }
        memcpy(line, p, len);
        line[len] = '\0';
        p += end ? len + 1 : len;
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        char *q = line;
        while (isspace((unsigned char)*q))
            q++;
        if (!*q)
            continue;
        char where[1100];
        snprintf(where, sizeof where, "%s:%d", name, line_no);
        view_action a;
        if (parse_line(q, where, &a, d) != CX_OK || view_script_add(s, &a, d) != CX_OK) {
            view_script_free(s);
            return d->status;
        }
    }
    /* Insertion order is file order; sort by frame keeping it for equal frames. */
    for (int i = 1; i < s->count; i++)
        for (int j = i; j > 0 && s->actions[j - 1].frame > s->actions[j].frame; j--) {
            view_action t = s->actions[j];
            s->actions[j] = s->actions[j - 1];
            s->actions[j - 1] = t;
        }
    return CX_OK;
}

cx_status view_script_load(const char *path, view_script *s, cx_diag *d)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return diag_fail(d, CX_INPUT, "%s: cannot open the script", path);
    char *text = malloc(MAX_SCRIPT_BYTES + 1);
    size_t n = text ? fread(text, 1, MAX_SCRIPT_BYTES + 1, f) : 0;
    fclose(f);
    if (!text)
        return diag_fail(d, CX_RUNTIME, "out of memory for the script");
    if (n > MAX_SCRIPT_BYTES) {
        free(text);
        return diag_fail(d, CX_INPUT, "%s: the script is larger than %d bytes", path,
                         MAX_SCRIPT_BYTES);
    }
    text[n] = '\0';
    cx_status st = view_script_parse(text, path, s, d);
    free(text);
    return st;
}
