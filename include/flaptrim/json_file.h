/* flaptrim/json_file.h — JSON files and checked access over cJSON.
 *
 * Summaries are written pretty-printed, newline-terminated and atomically.
 * Getters take a dotted key path ("trim.residual.Fx"; a numeric segment
 * indexes an array: "jacobian.0.2") and fail with a message naming the whole
 * path, so callers never dereference a missing or mistyped member.
 *
 * JSON has no NaN or infinity (cJSON would silently print them as null), so
 * the add helpers and the writers refuse non-finite numbers.
 *
 * cJSON in a public header, on purpose: a command's document is composed
 * from several of these trees (summary.json is the cycle summary with the
 * command's own keys merged in; the coupled and level summaries nest trim and
 * level trees), and trim.json is read back (--kinematics), so the program and
 * a library user need the trees, not only files. libflaptrim already links
 * cJSON (flaptrim.pc requires libcjson, so `pkg-config --cflags flaptrim`
 * finds <cJSON.h>); callers without cJSON have the same documents as JSON
 * text from flaptrim/capi.h.
 */
#ifndef FLAPTRIM_JSON_FILE_H
#define FLAPTRIM_JSON_FILE_H

#include "flaptrim/status.h"
#include "flaptrim/output.h"

#include <cJSON.h>
#include <stdbool.h>
#include <stddef.h>

/* Write `root` to `path` now (atomic). FT_ERANGE naming the key path if the
 * tree holds a non-finite number; FT_EIO, FT_ENOMEM. */
ft_status ft_json_write_file(const char *path, const cJSON *root, ft_error *err);

/* Same, but the file joins `set` and is published with the command's other
 * outputs by ft_output_set_commit(). A NULL `set` commits now. */
ft_status ft_json_write_into(ft_output_set *set, const char *path, const cJSON *root,
                             ft_error *err);

/* Parse a whole file; `*out` is a new tree (cJSON_Delete it). Syntax errors
 * are FT_EPARSE with the file, line, column and byte offset ("f.json:3:
 * JSON syntax error at column 7 (byte 31) near '...'"), an empty file is
 * FT_EPARSE, an unreadable one FT_EIO. */
ft_status ft_json_read_file(const char *path, cJSON **out, ft_error *err);

/* Dotted-path getters. Missing member: FT_EKEY; wrong type: FT_EPARSE;
 * non-finite number (1e999 in the file): FT_ERANGE. The message and
 * err->key name the path. `*out` is untouched on failure; the string from
 * ft_json_get_string is borrowed from the tree. */
ft_status ft_json_get_number(const cJSON *obj, const char *path, double *out, ft_error *err);
ft_status ft_json_get_bool(const cJSON *obj, const char *path, bool *out, ft_error *err);
ft_status ft_json_get_string(const cJSON *obj, const char *path, const char **out,
                             ft_error *err);

/* Add `name: value` to object `obj`; FT_ERANGE if value is not finite. */
ft_status ft_json_add_number(cJSON *obj, const char *name, double value, ft_error *err);

/* Add `name: [v0, v1, ...]` (n may be 0); FT_ERANGE naming the index of a
 * non-finite element, FT_ENOMEM. */
ft_status ft_json_add_array(cJSON *obj, const char *name, const double *v, size_t n,
                            ft_error *err);

/* Add a 3-vector as `name: [x, y, z]`. */
ft_status ft_json_add_vec3(cJSON *obj, const char *name, const double v[3], ft_error *err);

#endif
