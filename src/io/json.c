#include "io/json.h"

#include <math.h>

void json_init(json_writer *w, FILE *out) { *w = (json_writer){.out = out}; }

static void json_separate(json_writer *w)
{
    if (w->after_key) {
        w->after_key = false;
        return;
    }
    if (w->depth > 0 && w->need_comma[w->depth - 1])
        fputc(',', w->out);
    if (w->depth > 0)
        w->need_comma[w->depth - 1] = true;
}

static void json_open(json_writer *w, char c)
{
    json_separate(w);
    fputc(c, w->out);
    if (w->depth < JSON_MAX_DEPTH)
        w->need_comma[w->depth] = false;
    w->depth++;
}

static void json_close(json_writer *w, char c)
{
    fputc(c, w->out);
    if (w->depth > 0)
        w->depth--;
}

void json_object_begin(json_writer *w) { json_open(w, '{'); }
void json_object_end(json_writer *w) { json_close(w, '}'); }
void json_array_begin(json_writer *w) { json_open(w, '['); }
void json_array_end(json_writer *w) { json_close(w, ']'); }

static void json_raw_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        switch (*c) {
        case '"': fputs("\\\"", out); break;
        case '\\': fputs("\\\\", out); break;
        case '\n': fputs("\\n", out); break;
        case '\r': fputs("\\r", out); break;
        case '\t': fputs("\\t", out); break;
        default:
            if (*c < 0x20)
                fprintf(out, "\\u%04x", *c);
            else
                fputc(*c, out);
        }
    }
    fputc('"', out);
}

void json_key(json_writer *w, const char *key)
{
    json_separate(w);
    json_raw_string(w->out, key);
    fputc(':', w->out);
    w->after_key = true;
}

void json_string(json_writer *w, const char *s)
{
    json_separate(w);
    json_raw_string(w->out, s);
}

void json_number(json_writer *w, double v)
{
    json_separate(w);
    if (isfinite(v))
        fprintf(w->out, "%.17g", v);
    else
        fputs("null", w->out);
}

void json_int(json_writer *w, long long v)
{
    json_separate(w);
    fprintf(w->out, "%lld", v);
}

void json_bool(json_writer *w, bool v)
{
    json_separate(w);
    fputs(v ? "true" : "false", w->out);
}

void json_null(json_writer *w)
{
    json_separate(w);
    fputs("null", w->out);
}

void json_kv_number(json_writer *w, const char *key, double v)
{
    json_key(w, key);
    json_number(w, v);
}

void json_kv_int(json_writer *w, const char *key, long long v)
{
    json_key(w, key);
    json_int(w, v);
}

void json_kv_string(json_writer *w, const char *key, const char *s)
{
    json_key(w, key);
    json_string(w, s);
}

void json_kv_bool(json_writer *w, const char *key, bool v)
{
    json_key(w, key);
    json_bool(w, v);
}

void json_kv_vec(json_writer *w, const char *key, const double *v, int n)
{
    json_key(w, key);
    json_array_begin(w);
    for (int k = 0; k < n; k++)
        json_number(w, v[k]);
    json_array_end(w);
}

bool json_finish(json_writer *w)
{
    fputc('\n', w->out);
    return fflush(w->out) == 0 && !ferror(w->out);
}

cx_status json_file_begin(json_writer *w, const char *path, cx_diag *d)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return diag_fail(d, CX_RUNTIME, "%s: cannot open for writing", path);
    json_init(w, f);
    return CX_OK;
}

cx_status json_file_end(json_writer *w, const char *path, cx_diag *d)
{
    bool ok = json_finish(w);
    ok = fclose(w->out) == 0 && ok;
    w->out = NULL;
    return ok ? CX_OK : diag_fail(d, CX_RUNTIME, "%s: write failed", path);
}
