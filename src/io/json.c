/* JSON files and checked getters over cJSON (flaptrim/json_file.h). */
#define _POSIX_C_SOURCE 200809L

#include "flaptrim/json_file.h"
#include "io/fsutil.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- writing ------------------------------------------------------------ */

enum { PATH_CAP = 256 };

/* Append ".seg" (or "seg" at the start) to path[0..len); returns the new
 * length, clipped to the buffer. */
static size_t path_push(char *path, size_t len, const cJSON *parent, const cJSON *child,
                        size_t index)
{
    const char *dot = len ? "." : "";
    int n = cJSON_IsArray(parent)
                ? snprintf(path + len, PATH_CAP - len, "%s%zu", dot, index)
                : snprintf(path + len, PATH_CAP - len, "%s%s", dot,
                           child->string ? child->string : "?");
    size_t grown = len + (n > 0 ? (size_t)n : 0);
    return grown < PATH_CAP ? grown : PATH_CAP - 1;
}

/* Depth-first search for a NaN/inf number; fills `path` with its key path. */
static bool find_nonfinite(const cJSON *node, char *path, size_t len)
{
    if (cJSON_IsNumber(node))
        return !isfinite(node->valuedouble);
    size_t index = 0;
    for (const cJSON *c = node->child; c; c = c->next, index++) {
        size_t grown = path_push(path, len, node, c, index);
        if (find_nonfinite(c, path, grown))
            return true;
        path[len] = '\0';
    }
    return false;
}

static ft_status check_finite(const char *file, const cJSON *root, ft_error *err)
{
    char path[PATH_CAP] = "";
    if (!find_nonfinite(root, path, 0))
        return FT_OK;
    return ft_error_set_at(err, FT_ERANGE, file, 0, path[0] ? path : "(root)",
                           "non-finite number: JSON cannot represent NaN or infinity");
}

/* Render, check and write into a fresh atomic file (not yet published). */
static ft_status write_tree(const char *path, const cJSON *root, ft_atomic_file **out,
                            ft_error *err)
{
    ft_status st = check_finite(path, root, err);
    if (st != FT_OK)
        return st;
    char *text = cJSON_Print(root);
    if (!text)
        return ft_error_set_at(err, FT_ENOMEM, path, 0, NULL, "out of memory rendering JSON");
    ft_atomic_file *f = NULL;
    st = ft_atomic_open(path, &f, err);
    if (st == FT_OK)
        st = ft_atomic_printf(f, err, "%s\n", text);
    cJSON_free(text);
    if (st != FT_OK) {
        ft_atomic_abort(&f);
        return st;
    }
    *out = f;
    return FT_OK;
}

ft_status ft_json_write_into(ft_output_set *set, const char *path, const cJSON *root,
                             ft_error *err)
{
    if (!path || !root)
        return ft_error_set(err, FT_EINVAL, "ft_json_write: NULL path or tree");
    ft_atomic_file *f = NULL;
    ft_status st = write_tree(path, root, &f, err);
    if (st != FT_OK)
        return st;
    return set ? ft_output_set_adopt(set, &f, err) : ft_atomic_commit(&f, err);
}

ft_status ft_json_write_file(const char *path, const cJSON *root, ft_error *err)
{
    return ft_json_write_into(NULL, path, root, err);
}

/* ---- reading ------------------------------------------------------------ */

/* Report a cJSON syntax error at byte `offset` as line and column. */
static ft_status syntax_error(const char *path, const char *buf, size_t len, size_t offset,
                              ft_error *err)
{
    if (offset > len)
        offset = len;
    int line = 1;
    size_t line_start = 0;
    for (size_t i = 0; i < offset; i++) {
        if (buf[i] == '\n') {
            line++;
            line_start = i + 1;
        }
    }
    size_t column = offset - line_start + 1;
    if (offset >= len)
        return ft_error_set_at(err, FT_EPARSE, path, line, NULL,
                               "JSON syntax error at column %zu (byte %zu): unexpected end "
                               "of file",
                               column, offset);
    int near = (int)strcspn(buf + offset, "\r\n");
    return ft_error_set_at(err, FT_EPARSE, path, line, NULL,
                           "JSON syntax error at column %zu (byte %zu) near '%.*s'", column,
                           offset, near < 24 ? near : 24, buf + offset);
}

static ft_status parse_buffer(const char *path, const char *buf, size_t len, cJSON **out,
                              ft_error *err)
{
    if (buf[strspn(buf, " \t\r\n")] == '\0')
        return ft_error_set_at(err, FT_EPARSE, path, 0, NULL, "empty file: expected JSON");
    if (memchr(buf, '\0', len))
        return ft_error_set_at(err, FT_EPARSE, path, 0, NULL, "binary data (NUL byte) in JSON");
    const char *end = NULL;
    /* Length-bounded and requiring the end of input: trailing garbage after
     * the document is an error, not silently ignored. Uses the returned end
     * pointer rather than cJSON_GetErrorPtr(), which is process-global. */
    cJSON *root = cJSON_ParseWithLengthOpts(buf, len + 1, &end, 1);
    if (!root)
        return syntax_error(path, buf, len, end ? (size_t)(end - buf) : 0, err);
    *out = root;
    return FT_OK;
}

ft_status ft_json_read_file(const char *path, cJSON **out, ft_error *err)
{
    if (!path || !out)
        return ft_error_set(err, FT_EINVAL, "ft_json_read_file: NULL argument");
    *out = NULL;
    char *buf = NULL;
    size_t len = 0;
    ft_status st = ft_read_file(path, &buf, &len, err);
    if (st == FT_OK)
        st = parse_buffer(path, buf, len, out, err);
    free(buf);
    return st;
}

/* ---- getters ------------------------------------------------------------ */

static const char *type_name(const cJSON *n)
{
    if (cJSON_IsObject(n))
        return "an object";
    if (cJSON_IsArray(n))
        return "an array";
    if (cJSON_IsString(n))
        return "a string";
    if (cJSON_IsNumber(n))
        return "a number";
    if (cJSON_IsBool(n))
        return "a boolean";
    if (cJSON_IsNull(n))
        return "null";
    return "invalid";
}

static bool all_digits(const char *s)
{
    return *s && s[strspn(s, "0123456789")] == '\0';
}

/* One step down: member `seg` of an object, or element `seg` of an array. */
static const cJSON *child_of(const cJSON *node, const char *seg)
{
    if (cJSON_IsObject(node))
        return cJSON_GetObjectItemCaseSensitive(node, seg);
    if (cJSON_IsArray(node) && all_digits(seg) && strlen(seg) < 10)
        return cJSON_GetArrayItem(node, atoi(seg));
    return NULL;
}

/* `parent` is the key path walked so far, NUL-cut in the copy of the path. */
static ft_status missing(const char *path, const char *parent, const cJSON *node,
                         const char *seg, ft_error *err)
{
    char where[FT_ERROR_KEY_LEN + 2] = "the top level";
    if (parent[0])
        snprintf(where, sizeof where, "'%s'", parent);
    if (cJSON_IsObject(node))
        return ft_error_set_at(err, FT_EKEY, NULL, 0, path,
                               "missing key (no member '%s' in %s)", seg, where);
    if (cJSON_IsArray(node))
        return ft_error_set_at(err, FT_EKEY, NULL, 0, path,
                               "missing key ('%s' is not an index of the %d-element array "
                               "%s)",
                               seg, cJSON_GetArraySize(node), where);
    return ft_error_set_at(err, FT_EKEY, NULL, 0, path,
                           "missing key (%s is %s, not an object)", where, type_name(node));
}

static ft_status lookup(const cJSON *obj, const char *path, const cJSON **out, ft_error *err)
{
    if (!obj || !path || !path[0])
        return ft_error_set(err, FT_EINVAL, "JSON lookup: NULL object or empty key path");
    size_t n = strlen(path) + 1;
    char *walked = malloc(n); /* prefix of path walked so far */
    char *seg = malloc(n);
    ft_status st = FT_OK;
    if (!walked || !seg)
        st = ft_error_set(err, FT_ENOMEM, "out of memory looking up '%s'", path);
    const cJSON *node = obj;
    for (const char *p = path; st == FT_OK && p;) {
        const char *dot = strchr(p, '.');
        size_t len = dot ? (size_t)(dot - p) : strlen(p);
        memcpy(seg, p, len);
        seg[len] = '\0';
        memcpy(walked, path, (size_t)(p - path));
        walked[p == path ? 0 : p - path - 1] = '\0';
        const cJSON *next = child_of(node, seg);
        if (!next)
            st = missing(path, walked, node, seg, err);
        node = next;
        p = dot ? dot + 1 : NULL;
    }
    free(walked);
    free(seg);
    if (st == FT_OK)
        *out = node;
    return st;
}

static ft_status wrong_type(const char *path, const cJSON *node, const char *want,
                            ft_error *err)
{
    return ft_error_set_at(err, FT_EPARSE, NULL, 0, path, "expected %s, found %s", want,
                           type_name(node));
}

ft_status ft_json_get_number(const cJSON *obj, const char *path, double *out, ft_error *err)
{
    const cJSON *node = NULL;
    ft_status st = lookup(obj, path, &node, err);
    if (st != FT_OK)
        return st;
    if (!cJSON_IsNumber(node))
        return wrong_type(path, node, "a number", err);
    if (!isfinite(node->valuedouble))
        return ft_error_set_at(err, FT_ERANGE, NULL, 0, path, "number is out of range");
    if (out)
        *out = node->valuedouble;
    return FT_OK;
}

ft_status ft_json_get_bool(const cJSON *obj, const char *path, bool *out, ft_error *err)
{
    const cJSON *node = NULL;
    ft_status st = lookup(obj, path, &node, err);
    if (st != FT_OK)
        return st;
    if (!cJSON_IsBool(node))
        return wrong_type(path, node, "true or false", err);
    if (out)
        *out = cJSON_IsTrue(node);
    return FT_OK;
}

ft_status ft_json_get_string(const cJSON *obj, const char *path, const char **out,
                             ft_error *err)
{
    const cJSON *node = NULL;
    ft_status st = lookup(obj, path, &node, err);
    if (st != FT_OK)
        return st;
    if (!cJSON_IsString(node) || !node->valuestring)
        return wrong_type(path, node, "a string", err);
    if (out)
        *out = node->valuestring;
    return FT_OK;
}

/* ---- builders ----------------------------------------------------------- */

static ft_status check_target(const cJSON *obj, const char *name, ft_error *err)
{
    if (!cJSON_IsObject(obj) || !name || !name[0])
        return ft_error_set(err, FT_EINVAL, "JSON add: need an object and a member name");
    /* cJSON would happily store a second member of the same name. */
    if (cJSON_GetObjectItemCaseSensitive(obj, name))
        return ft_error_set_at(err, FT_EINVAL, NULL, 0, name, "member already present");
    return FT_OK;
}

ft_status ft_json_add_number(cJSON *obj, const char *name, double value, ft_error *err)
{
    ft_status st = check_target(obj, name, err);
    if (st != FT_OK)
        return st;
    if (!isfinite(value))
        return ft_error_set_at(err, FT_ERANGE, NULL, 0, name,
                               "non-finite number: JSON cannot represent NaN or infinity");
    if (!cJSON_AddNumberToObject(obj, name, value))
        return ft_error_set_at(err, FT_ENOMEM, NULL, 0, name, "out of memory");
    return FT_OK;
}

/* A detached array of `n` finite numbers. */
static ft_status make_array(const char *name, const double *v, size_t n, cJSON **out,
                            ft_error *err)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return ft_error_set_at(err, FT_ERANGE, NULL, 0, name,
                                   "element %zu is not finite: JSON cannot represent NaN or "
                                   "infinity",
                                   i);
    cJSON *arr = cJSON_CreateArray();
    for (size_t i = 0; arr && i < n; i++) {
        cJSON *num = cJSON_CreateNumber(v[i]);
        if (!num || !cJSON_AddItemToArray(arr, num)) {
            cJSON_Delete(num);
            cJSON_Delete(arr);
            arr = NULL;
        }
    }
    if (!arr)
        return ft_error_set_at(err, FT_ENOMEM, NULL, 0, name, "out of memory");
    *out = arr;
    return FT_OK;
}

ft_status ft_json_add_array(cJSON *obj, const char *name, const double *v, size_t n,
                            ft_error *err)
{
    ft_status st = check_target(obj, name, err);
    if (st != FT_OK)
        return st;
    if (n > 0 && !v)
        return ft_error_set_at(err, FT_EINVAL, NULL, 0, name, "NULL values");
    cJSON *arr = NULL;
    st = make_array(name, v, n, &arr, err);
    if (st != FT_OK)
        return st;
    if (!cJSON_AddItemToObject(obj, name, arr)) {
        cJSON_Delete(arr);
        return ft_error_set_at(err, FT_ENOMEM, NULL, 0, name, "out of memory");
    }
    return FT_OK;
}

ft_status ft_json_add_vec3(cJSON *obj, const char *name, const double v[3], ft_error *err)
{
    return ft_json_add_array(obj, name, v, 3, err);
}
