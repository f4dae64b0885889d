/* A small streaming JSON writer for stats and reports.
 *
 *     json_writer w; json_init(&w, stdout);
 *     json_object_begin(&w);
 *     json_key(&w, "beams"); json_int(&w, 42);
 *     json_object_end(&w);
 *     json_finish(&w);                 // newline; returns false if the stream failed
 *
 * Commas and string escaping are handled; non-finite numbers are written as null so the
 * output always parses. */
#ifndef CAUSTICS_JSON_H
#define CAUSTICS_JSON_H

#include <stdbool.h>
#include <stdio.h>

#include "common/diag.h"

#define JSON_MAX_DEPTH 32

typedef struct json_writer {
    FILE *out;
    int depth;
    bool need_comma[JSON_MAX_DEPTH];
    bool after_key;
    bool pretty;
} json_writer;

void json_init(json_writer *w, FILE *out);
void json_object_begin(json_writer *w);
void json_object_end(json_writer *w);
void json_array_begin(json_writer *w);
void json_array_end(json_writer *w);
void json_key(json_writer *w, const char *key);
void json_string(json_writer *w, const char *s);
void json_number(json_writer *w, double v);
void json_int(json_writer *w, long long v);
void json_bool(json_writer *w, bool v);
void json_null(json_writer *w);
/* key + value shorthands */
void json_kv_number(json_writer *w, const char *key, double v);
void json_kv_int(json_writer *w, const char *key, long long v);
void json_kv_string(json_writer *w, const char *key, const char *s);
void json_kv_bool(json_writer *w, const char *key, bool v);
void json_kv_vec(json_writer *w, const char *key, const double *v, int n);
bool json_finish(json_writer *w);
/* A writer on a new file: json_file_begin opens `path`, json_file_end finishes and closes it;
 * both fail with CX_RUNTIME and the file's name (end: when anything failed to be written). */
cx_status json_file_begin(json_writer *w, const char *path, cx_diag *d);
cx_status json_file_end(json_writer *w, const char *path, cx_diag *d);

#endif
