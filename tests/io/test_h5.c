/* Private units on purpose (io/checkpoint.h, io/fsutil.h, io/h5fields.h); otherwise the public API.
 * Tests for io/h5fields and io/checkpoint: HDF5 field files and their XDMF
 * sidecars, temporal collections, slabs, planes; checkpoints' round trip,
 * integrity checks (truncation, flipped bytes, wrong magic, wrong case,
 * wrong grid), atomic replacement and PATH.prev. Scratch files live under
 * FT_BINARY_DIR/test_h5_scratch/<test>. */
#define _POSIX_C_SOURCE 200809L

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

#include "io/checkpoint.h"
#include "io/fsutil.h"
#include "io/h5fields.h"

#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef FT_BINARY_DIR
#define FT_BINARY_DIR "."
#endif
#define SCRATCH FT_BINARY_DIR "/test_h5_scratch"

/* ---- helpers ------------------------------------------------------------ */

/* Make SCRATCH/name empty and return its path in buf. */
static void fresh_dir(char *buf, size_t cap, const char *name)
{
    snprintf(buf, cap, "%s/%s", SCRATCH, name);
    ft_error err;
    assert_int_equal(ft_mkdir_p(buf, &err), FT_OK);
    DIR *d = opendir(buf);
    assert_non_null(d);
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (e->d_name[0] == '.')
            continue;
        char p[1024];
        snprintf(p, sizeof p, "%s/%s", buf, e->d_name);
        unlink(p);
    }
    closedir(d);
}

/* Number of entries in dir whose name contains `needle`. */
static int count_matching(const char *dir, const char *needle)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        n += strstr(e->d_name, needle) != NULL;
    closedir(d);
    return n;
}

static char *slurp(const char *path, size_t *len)
{
    char *data = NULL;
    size_t n = 0;
    ft_error err;
    assert_int_equal(ft_read_file(path, &data, &n, &err), FT_OK);
    if (len)
        *len = n;
    return data;
}

static void write_bytes(const char *path, const void *data, size_t len)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fwrite(data, 1, len, fp), len);
    assert_int_equal(fclose(fp), 0);
}

/* Deterministic doubles using every mantissa bit, both signs, a wide range
 * of exponents: an exact round trip has to preserve all of them. */
typedef struct {
    uint64_t s;
} rng;

static double rng_double(rng *r)
{
    r->s = r->s * 6364136223846793005ULL + 1442695040888963407ULL;
    uint64_t x = r->s ^ (r->s >> 29);
    double m = (double)(x >> 11) * 0x1p-53;
    int e = (int)((x >> 3) & 31) - 16;
    return ldexp((x & 1) ? -m : m, e);
}

static double *random_array(size_t n, uint64_t seed)
{
    double *a = malloc(n * sizeof *a);
    assert_non_null(a);
    rng r = {seed};
    for (size_t i = 0; i < n; i++)
        a[i] = rng_double(&r);
    return a;
}

/* Run `fn` with stderr sent to a file; return what was printed. */
static char *capture_stderr_begin(int *saved)
{
    fflush(stderr);
    *saved = dup(2);
    assert_true(*saved >= 0);
    char path[512];
    snprintf(path, sizeof path, "%s/stderr.txt", SCRATCH);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    assert_true(fd >= 0);
    assert_true(dup2(fd, 2) >= 0);
    close(fd);
    char *p = malloc(strlen(path) + 1);
    assert_non_null(p);
    strcpy(p, path);
    return p;
}

static size_t capture_stderr_end(int saved, char *path)
{
    fflush(stderr);
    assert_true(dup2(saved, 2) >= 0);
    close(saved);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    free(path);
    return (size_t)st.st_size;
}

/* ---- a small, strict XML reader for the XDMF files ---------------------- */

/* Well-formedness as the XDMF readers need it: one root element, every tag
 * closed in order, attributes name="value" with no raw '<' or '&', no
 * repeated attribute, a prolog, DOCTYPE and comments allowed before the
 * root. */
enum { XML_MAX_ATTR = 8 };

typedef struct {
    char name[32];
    int parent;
    int nattr;
    char an[XML_MAX_ATTR][32];
    char av[XML_MAX_ATTR][256];
    char text[256]; /* trimmed character data */
} xml_node;

typedef struct {
    xml_node *nodes;
    int n, cap;
} xml_doc;

static bool is_name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_' || c == ':' || c == '-' || c == '.';
}

static const char *skip_ws(const char *p)
{
    while (*p == ' ' || *p == '\n' || *p == '\t' || *p == '\r')
        p++;
    return p;
}

static const char *read_name(const char *p, char *out, size_t cap)
{
    size_t n = 0;
    while (is_name_char(*p) && n + 1 < cap)
        out[n++] = *p++;
    out[n] = '\0';
    return n ? p : NULL;
}

static void append_text(xml_node *nd, const char *a, const char *b)
{
    while (a < b && (*a == ' ' || *a == '\n' || *a == '\t'))
        a++;
    while (b > a && (b[-1] == ' ' || b[-1] == '\n' || b[-1] == '\t'))
        b--;
    size_t have = strlen(nd->text), n = (size_t)(b - a);
    if (have + n + 1 < sizeof nd->text) {
        memcpy(nd->text + have, a, n);
        nd->text[have + n] = '\0';
    }
}

/* Parse `s`; false if not well formed. */
static bool xml_parse(const char *s, xml_doc *doc)
{
    doc->n = 0;
    doc->cap = 1024;
    doc->nodes = calloc((size_t)doc->cap, sizeof *doc->nodes);
    if (!doc->nodes)
        return false;
    const char *p = skip_ws(s);
    if (strncmp(p, "<?xml", 5) == 0) {
        p = strstr(p, "?>");
        if (!p)
            return false;
        p += 2;
    }
    int stack[64], depth = 0, roots = 0;
    for (;;) {
        const char *lt = strchr(p, '<');
        if (!lt) {
            if (*skip_ws(p) != '\0')
                return false;
            break;
        }
        for (const char *q = p; q < lt; q++)
            if (*q == '&' || *q == '>')
                return false;
        if (depth > 0)
            append_text(&doc->nodes[stack[depth - 1]], p, lt);
        else if (*skip_ws(p) != '<')
            return false;
        p = lt + 1;
        if (strncmp(p, "!--", 3) == 0) {
            p = strstr(p, "-->");
            if (!p)
                return false;
            p += 3;
            continue;
        }
        if (strncmp(p, "!DOCTYPE", 8) == 0) {
            if (roots > 0 || depth > 0)
                return false;
            p = strchr(p, '>');
            if (!p)
                return false;
            p++;
            continue;
        }
        if (*p == '/') {
            char name[32];
            p = read_name(p + 1, name, sizeof name);
            if (!p || depth == 0 || strcmp(name, doc->nodes[stack[depth - 1]].name) != 0)
                return false;
            p = skip_ws(p);
            if (*p != '>')
                return false;
            p++;
            depth--;
            continue;
        }
        if (doc->n == doc->cap || depth == 64)
            return false;
        xml_node *nd = &doc->nodes[doc->n];
        nd->parent = depth ? stack[depth - 1] : -1;
        p = read_name(p, nd->name, sizeof nd->name);
        if (!p)
            return false;
        if (depth == 0 && ++roots > 1)
            return false;
        for (;;) {
            const char *q = skip_ws(p);
            if (*q == '/' || *q == '>') {
                p = q;
                break;
            }
            if (q == p || nd->nattr == XML_MAX_ATTR)
                return false;
            char *an = nd->an[nd->nattr], *av = nd->av[nd->nattr];
            p = read_name(q, an, sizeof nd->an[0]);
            if (!p || *p != '=' || p[1] != '"')
                return false;
            for (int k = 0; k < nd->nattr; k++)
                if (strcmp(nd->an[k], an) == 0)
                    return false;
            p += 2;
            size_t n = 0;
            while (*p && *p != '"') {
                if (*p == '<' || *p == '&' || n + 1 >= sizeof nd->av[0])
                    return false;
                av[n++] = *p++;
            }
            if (*p != '"')
                return false;
            av[n] = '\0';
            p++;
            nd->nattr++;
        }
        int me = doc->n++;
        if (*p == '/') {
            if (p[1] != '>')
                return false;
            p += 2;
        } else {
            p++;
            stack[depth++] = me;
        }
    }
    return depth == 0 && roots == 1;
}

static const char *xml_attr(const xml_node *nd, const char *name)
{
    for (int k = 0; k < nd->nattr; k++)
        if (strcmp(nd->an[k], name) == 0)
            return nd->av[k];
    return NULL;
}

/* k-th (0-based) child of `parent` named `name` whose attribute `an` (if
 * not NULL) equals `av`; -1 if none. */
static int xml_child(const xml_doc *doc, int parent, const char *name, const char *an,
                     const char *av, int k)
{
    for (int i = 0; i < doc->n; i++) {
        const xml_node *nd = &doc->nodes[i];
        if (nd->parent != parent || strcmp(nd->name, name) != 0)
            continue;
        if (an && (!xml_attr(nd, an) || strcmp(xml_attr(nd, an), av) != 0))
            continue;
        if (k-- == 0)
            return i;
    }
    return -1;
}

static int xml_count(const xml_doc *doc, int parent, const char *name)
{
    int n = 0;
    while (xml_child(doc, parent, name, NULL, NULL, n) >= 0)
        n++;
    return n;
}

static void parse_file(const char *path, xml_doc *doc)
{
    char *text = slurp(path, NULL);
    bool ok = xml_parse(text, doc);
    if (!ok)
        fprintf(stderr, "not well-formed XML: %s\n", path);
    assert_true(ok);
    free(text);
}

/* Parse "a b c" into v[0..n); the count must be exactly n. */
static void parse_numbers(const char *s, double *v, int n)
{
    char *end = NULL;
    for (int i = 0; i < n; i++) {
        v[i] = strtod(s, &end);
        assert_true(end != s);
        s = end;
    }
    while (*s == ' ')
        s++;
    assert_int_equal(*s, '\0');
}

/* Check one uniform volume <Grid> against what was written. */
static void check_volume_grid(const xml_doc *doc, int grid, const ft_grid3 *g, double time,
                              const char *h5name)
{
    assert_string_equal(xml_attr(&doc->nodes[grid], "GridType"), "Uniform");
    int t = xml_child(doc, grid, "Time", NULL, NULL, 0);
    assert_true(t >= 0);
    assert_true(strtod(xml_attr(&doc->nodes[t], "Value"), NULL) == time);
    int topo = xml_child(doc, grid, "Topology", NULL, NULL, 0);
    assert_true(topo >= 0);
    assert_string_equal(xml_attr(&doc->nodes[topo], "TopologyType"), "3DCoRectMesh");
    char dims[64];
    snprintf(dims, sizeof dims, "%zu %zu %zu", g->n[2], g->n[1], g->n[0]); /* z y x */
    assert_string_equal(xml_attr(&doc->nodes[topo], "Dimensions"), dims);
    int geo = xml_child(doc, grid, "Geometry", NULL, NULL, 0);
    assert_true(geo >= 0);
    assert_string_equal(xml_attr(&doc->nodes[geo], "GeometryType"), "ORIGIN_DXDYDZ");
    int org = xml_child(doc, geo, "DataItem", "Name", "Origin", 0);
    int spc = xml_child(doc, geo, "DataItem", "Name", "Spacing", 0);
    assert_true(org >= 0 && spc >= 0);
    assert_true(org < spc); /* XDMF takes origin first, then spacing */
    double o[3], d[3];
    parse_numbers(doc->nodes[org].text, o, 3);
    parse_numbers(doc->nodes[spc].text, d, 3);
    for (int k = 0; k < 3; k++) { /* z y x order, exact */
        assert_true(o[k] == g->origin[2 - k]);
        assert_true(d[k] == g->spacing[2 - k]);
    }
    (void)h5name;
}

/* Check that `grid` has attribute `name` of the given type pointing at
 * h5name:/name with the given dimensions. */
static void check_attribute(const xml_doc *doc, int grid, const char *name, const char *type,
                            const char *dims, const char *h5name, const char *precision)
{
    int a = xml_child(doc, grid, "Attribute", "Name", name, 0);
    assert_true(a >= 0);
    assert_string_equal(xml_attr(&doc->nodes[a], "AttributeType"), type);
    assert_string_equal(xml_attr(&doc->nodes[a], "Center"), "Node");
    int di = xml_child(doc, a, "DataItem", NULL, NULL, 0);
    assert_true(di >= 0);
    assert_string_equal(xml_attr(&doc->nodes[di], "Format"), "HDF");
    assert_string_equal(xml_attr(&doc->nodes[di], "Dimensions"), dims);
    assert_string_equal(xml_attr(&doc->nodes[di], "Precision"), precision);
    char ref[256];
    snprintf(ref, sizeof ref, "%s:/%s", h5name, name);
    assert_string_equal(doc->nodes[di].text, ref);
}

/* ---- field files -------------------------------------------------------- */

static const ft_grid3 kGrid = {{5, 4, 3}, {-1.0, -2.0, -3.0}, {0.1, 0.2, 0.3}};

/* Write one frame of p (scalar) and u (vector) on kGrid in two z-slabs, the
 * later slab first (as a gathering rank might receive them). */
static void put_volume_frame(ft_fields_writer *w, double time, const double *p,
                             const double *const u[3])
{
    ft_error err;
    ft_fields_frame *f = NULL;
    assert_int_equal(ft_fields_frame_begin(w, time, &f, &err), FT_OK);
    size_t plane = kGrid.n[0] * kGrid.n[1];
    /* "rank 1" holds z = 1, 2; "rank 0" holds z = 0 */
    const double *u1[3] = {u[0] + plane, u[1] + plane, u[2] + plane};
    assert_int_equal(ft_fields_frame_scalar(f, "p", "Pa", 1, 2, p + plane, &err), FT_OK);
    assert_int_equal(ft_fields_frame_vector(f, "u", "m/s", 1, 2, u1, &err), FT_OK);
    assert_int_equal(ft_fields_frame_scalar(f, "p", "Pa", 0, 1, p, &err), FT_OK);
    assert_int_equal(ft_fields_frame_vector(f, "u", "m/s", 0, 1, u, &err), FT_OK);
    ft_status st = ft_fields_frame_commit(&f, &err);
    if (st != FT_OK)
        fprintf(stderr, "%s\n", err.message);
    assert_int_equal(st, FT_OK);
    assert_null(f);
}

static void test_fields_roundtrip_exact(void **state)
{
    (void)state;
    char dir[512], path[600];
    fresh_dir(dir, sizeof dir, "roundtrip");
    size_t n = kGrid.n[0] * kGrid.n[1] * kGrid.n[2];
    double *p = random_array(n, 1);
    double *u[3] = {random_array(n, 2), random_array(n, 3), random_array(n, 4)};
    p[7] = -0.0;
    p[8] = 4.9e-324; /* subnormal */
    ft_error err;
    ft_fields_writer *w = NULL;
    assert_int_equal(ft_fields_writer_create(dir, "fields", &kGrid, NULL, &w, &err), FT_OK);
    put_volume_frame(w, 0.25, p, (const double *const *)u);
    assert_int_equal(ft_fields_writer_next_index(w), 1);
    ft_fields_writer_destroy(&w);
    assert_null(w);

    snprintf(path, sizeof path, "%s/fields_0000.h5", dir);
    ft_fields_info info;
    assert_int_equal(ft_fields_read_info(path, &info, &err), FT_OK);
    assert_int_equal(info.kind, FT_FIELDS_VOLUME);
    assert_true(info.time == 0.25);
    assert_int_equal(info.index, 0);
    assert_memory_equal(&info.grid, &kGrid, sizeof kGrid);
    assert_int_equal(info.nfields, 2);
    assert_string_equal(info.names[0], "p");
    assert_false(info.is_vector[0]);
    assert_string_equal(info.names[1], "u");
    assert_true(info.is_vector[1]);

    double *q = calloc(n, sizeof *q);
    double *v[3] = {calloc(n, sizeof(double)), calloc(n, sizeof(double)),
                    calloc(n, sizeof(double))};
    assert_int_equal(ft_fields_read_scalar(path, "p", 0, kGrid.n[2], q, &err), FT_OK);
    assert_memory_equal(q, p, n * sizeof *p); /* bit-exact, -0.0 and subnormal too */
    assert_int_equal(ft_fields_read_vector(path, "u", 0, kGrid.n[2], v, &err), FT_OK);
    for (int c = 0; c < 3; c++)
        assert_memory_equal(v[c], u[c], n * sizeof(double));
    /* a slab read returns that slab: the slowest file index really is z */
    size_t plane = kGrid.n[0] * kGrid.n[1];
    memset(q, 0, n * sizeof *q);
    assert_int_equal(ft_fields_read_scalar(path, "p", 2, 1, q, &err), FT_OK);
    assert_memory_equal(q, p + 2 * plane, plane * sizeof *p);

    /* errors reading back */
    assert_int_equal(ft_fields_read_scalar(path, "nope", 0, 1, q, &err), FT_EKEY);
    assert_non_null(strstr(err.message, "nope"));
    assert_int_equal(ft_fields_read_scalar(path, "u", 0, 1, q, &err), FT_EINVAL);
    assert_int_equal(ft_fields_read_scalar(path, "p", 2, 2, q, &err), FT_EINVAL);

    free(p);
    free(q);
    for (int c = 0; c < 3; c++) {
        free(u[c]);
        free(v[c]);
    }
}

static void test_fields_float_precision(void **state)
{
    (void)state;
    char dir[512], path[600];
    fresh_dir(dir, sizeof dir, "float");
    size_t n = kGrid.n[0] * kGrid.n[1] * kGrid.n[2];
    double *p = random_array(n, 11);
    ft_fields_options o;
    ft_fields_options_default(&o);
    o.precision = FT_FIELDS_FLOAT;
    ft_error err;
    ft_fields_writer *w = NULL;
    assert_int_equal(ft_fields_writer_create(dir, "f32", &kGrid, &o, &w, &err), FT_OK);
    ft_fields_frame *f = NULL;
    assert_int_equal(ft_fields_frame_begin(w, 1.0, &f, &err), FT_OK);
    assert_int_equal(ft_fields_frame_scalar(f, "p", NULL, 0, kGrid.n[2], p, &err), FT_OK);
    assert_int_equal(ft_fields_frame_commit(&f, &err), FT_OK);
    ft_fields_writer_destroy(&w);
    snprintf(path, sizeof path, "%s/f32_0000.h5", dir);
    double *q = calloc(n, sizeof *q);
    assert_int_equal(ft_fields_read_scalar(path, "p", 0, kGrid.n[2], q, &err), FT_OK);
    for (size_t i = 0; i < n; i++)
        assert_true(q[i] == (double)(float)p[i]);
    snprintf(path, sizeof path, "%s/f32_0000.xmf", dir);
    xml_doc doc;
    parse_file(path, &doc);
    int grid = xml_child(&doc, xml_child(&doc, 0, "Domain", NULL, NULL, 0), "Grid", NULL, NULL, 0);
    check_attribute(&doc, grid, "p", "Scalar", "3 4 5", "f32_0000.h5", "4");
    free(doc.nodes);
    free(p);
    free(q);
}

static void test_fields_xdmf_frame(void **state)
{
    (void)state;
    char dir[512], path[600];
    fresh_dir(dir, sizeof dir, "xdmf");
    size_t n = kGrid.n[0] * kGrid.n[1] * kGrid.n[2];
    double *p = random_array(n, 5);
    double *u[3] = {random_array(n, 6), random_array(n, 7), random_array(n, 8)};
    ft_error err;
    ft_fields_writer *w = NULL;
    assert_int_equal(ft_fields_writer_create(dir, "fields", &kGrid, NULL, &w, &err), FT_OK);
    put_volume_frame(w, 0.125, p, (const double *const *)u);
    ft_fields_writer_destroy(&w);

    snprintf(path, sizeof path, "%s/fields_0000.xmf", dir);
    xml_doc doc;
    parse_file(path, &doc);
    assert_string_equal(doc.nodes[0].name, "Xdmf");
    int dom = xml_child(&doc, 0, "Domain", NULL, NULL, 0);
    assert_true(dom >= 0);
    assert_int_equal(xml_count(&doc, dom, "Grid"), 1);
    int grid = xml_child(&doc, dom, "Grid", NULL, NULL, 0);
    check_volume_grid(&doc, grid, &kGrid, 0.125, "fields_0000.h5");
    assert_int_equal(xml_count(&doc, grid, "Attribute"), 2);
    check_attribute(&doc, grid, "p", "Scalar", "3 4 5", "fields_0000.h5", "8");
    check_attribute(&doc, grid, "u", "Vector", "3 4 5 3", "fields_0000.h5", "8");
    free(doc.nodes);
    /* and the mini parser does reject broken XML */
    xml_doc bad;
    assert_false(xml_parse("<a><b></a></b>", &bad));
    free(bad.nodes);
    assert_false(xml_parse("<a x=\"1\" x=\"2\"/>", &bad));
    free(bad.nodes);
    free(p);
    for (int c = 0; c < 3; c++)
        free(u[c]);
}

/* Collection file lists frames in order with their times and files. */
static void check_collection(const char *path, const double *times, const unsigned *index,
                             int nframes)
{
    xml_doc doc;
    parse_file(path, &doc);
    int dom = xml_child(&doc, 0, "Domain", NULL, NULL, 0);
    int coll = xml_child(&doc, dom, "Grid", NULL, NULL, 0);
    assert_true(coll >= 0);
    assert_string_equal(xml_attr(&doc.nodes[coll], "GridType"), "Collection");
    assert_string_equal(xml_attr(&doc.nodes[coll], "CollectionType"), "Temporal");
    assert_int_equal(xml_count(&doc, coll, "Grid"), nframes);
    for (int i = 0; i < nframes; i++) {
        int g = xml_child(&doc, coll, "Grid", NULL, NULL, i);
        char h5[64];
        snprintf(h5, sizeof h5, "fields_%04u.h5", index[i]);
        check_volume_grid(&doc, g, &kGrid, times[i], h5);
        check_attribute(&doc, g, "p", "Scalar", "3 4 5", h5, "8");
        check_attribute(&doc, g, "u", "Vector", "3 4 5 3", h5, "8");
    }
    free(doc.nodes);
}

static void test_fields_collection_and_resume(void **state)
{
    (void)state;
    char dir[512], coll[600], path[600];
    fresh_dir(dir, sizeof dir, "collection");
    size_t n = kGrid.n[0] * kGrid.n[1] * kGrid.n[2];
    double *p = random_array(n, 9);
    double *u[3] = {random_array(n, 10), random_array(n, 11), random_array(n, 12)};
    const double *const *uc = (const double *const *)u;
    ft_error err;
    ft_fields_writer *w = NULL;
    assert_int_equal(ft_fields_writer_create(dir, "fields", &kGrid, NULL, &w, &err), FT_OK);
    snprintf(coll, sizeof coll, "%s/fields.xmf", dir);
    assert_string_equal(ft_fields_writer_collection_path(w), coll);
    const double times[3] = {0.0, 0.5, 1.0};
    const unsigned index[3] = {0, 1, 2};
    for (int i = 0; i < 3; i++) {
        put_volume_frame(w, times[i], p, uc);
        check_collection(coll, times, index, i + 1);
    }
    /* time must increase */
    ft_fields_frame *f = NULL;
    assert_int_equal(ft_fields_frame_begin(w, 1.0, &f, &err), FT_EINVAL);
    assert_null(f);
    ft_fields_writer_destroy(&w);

    /* Resume from frame 2: frames 0 and 1 are adopted, frame 2 rewritten. */
    ft_fields_options o;
    ft_fields_options_default(&o);
    o.first_index = 2;
    assert_int_equal(ft_fields_writer_create(dir, "fields", &kGrid, &o, &w, &err), FT_OK);
    assert_int_equal(ft_fields_writer_frame_count(w), 2);
    assert_int_equal(ft_fields_writer_next_index(w), 2);
    put_volume_frame(w, 0.75, p, uc);
    const double times2[3] = {0.0, 0.5, 0.75};
    check_collection(coll, times2, index, 3);
    ft_fields_writer_destroy(&w);

    /* Resuming with another grid is refused, naming the frame file. */
    ft_grid3 other = kGrid;
    other.n[0] = 6;
    assert_int_equal(ft_fields_writer_create(dir, "fields", &other, &o, &w, &err), FT_EINVAL);
    assert_null(w);
    snprintf(path, sizeof path, "%s/fields_0000.h5", dir);
    assert_non_null(strstr(err.message, path));
    /* ... and so is an unreadable earlier frame */
    write_bytes(path, "garbage", 7);
    assert_int_equal(ft_fields_writer_create(dir, "fields", &kGrid, &o, &w, &err), FT_EPARSE);
    assert_non_null(strstr(err.message, path));
    free(p);
    for (int c = 0; c < 3; c++)
        free(u[c]);
}

static void test_fields_incomplete_and_bad_puts(void **state)
{
    (void)state;
    char dir[512], path[600];
    fresh_dir(dir, sizeof dir, "incomplete");
    size_t n = kGrid.n[0] * kGrid.n[1] * kGrid.n[2];
    double *p = random_array(n, 13);
    const double *u[3] = {p, p, p};
    ft_error err;
    ft_fields_writer *w = NULL;
    assert_int_equal(ft_fields_writer_create(dir, "fields", &kGrid, NULL, &w, &err), FT_OK);
    ft_fields_frame *f = NULL;
    assert_int_equal(ft_fields_frame_begin(w, 0.0, &f, &err), FT_OK);
    /* a second frame while one is open */
    ft_fields_frame *g = NULL;
    assert_int_equal(ft_fields_frame_begin(w, 1.0, &g, &err), FT_EINVAL);
    assert_null(g);
    /* bad names, ranges, overlaps, kind and unit changes: each refused, the
     * frame stays usable */
    assert_int_equal(ft_fields_frame_scalar(f, "1p", NULL, 0, 1, p, &err), FT_EINVAL);
    assert_int_equal(ft_fields_frame_scalar(f, "a/b", NULL, 0, 1, p, &err), FT_EINVAL);
    assert_int_equal(ft_fields_frame_scalar(f, "p", NULL, 2, 2, p, &err), FT_EINVAL);
    assert_int_equal(ft_fields_frame_scalar(f, "p", NULL, 0, 0, p, &err), FT_EINVAL);
    assert_int_equal(ft_fields_frame_scalar(f, "p", "Pa", 0, 2, p, &err), FT_OK);
    assert_int_equal(ft_fields_frame_scalar(f, "p", "Pa", 1, 1, p, &err), FT_EINVAL);
    assert_non_null(strstr(err.message, "overlaps"));
    assert_int_equal(ft_fields_frame_scalar(f, "p", "kPa", 2, 1, p, &err), FT_EINVAL);
    assert_int_equal(ft_fields_frame_vector(f, "p", "Pa", 2, 1, u, &err), FT_EINVAL);
    /* commit with z = 2 of p missing */
    assert_int_equal(ft_fields_frame_commit(&f, &err), FT_EINVAL);
    assert_null(f);
    assert_non_null(strstr(err.message, "p"));
    assert_non_null(strstr(err.message, "[2, 3)"));
    /* nothing was published, no temporary is left, the index is not used */
    snprintf(path, sizeof path, "%s/fields_0000.h5", dir);
    assert_false(ft_file_exists(path));
    assert_int_equal(count_matching(dir, "fields"), 0);
    assert_int_equal(ft_fields_writer_next_index(w), 0);
    /* an aborted frame leaves nothing either */
    assert_int_equal(ft_fields_frame_begin(w, 0.0, &f, &err), FT_OK);
    assert_int_equal(ft_fields_frame_scalar(f, "p", NULL, 0, 3, p, &err), FT_OK);
    ft_fields_frame_abort(&f);
    assert_null(f);
    assert_int_equal(count_matching(dir, "fields"), 0);
    /* a frame with no field at all is refused */
    assert_int_equal(ft_fields_frame_begin(w, 0.0, &f, &err), FT_OK);
    assert_int_equal(ft_fields_frame_commit(&f, &err), FT_EINVAL);
    ft_fields_writer_destroy(&w);

    /* bad writer arguments */
    ft_grid3 bad = kGrid;
    bad.spacing[1] = 0.0;
    assert_int_equal(ft_fields_writer_create(dir, "fields", &bad, NULL, &w, &err), FT_EINVAL);
    assert_int_equal(ft_fields_writer_create(dir, "../x", &kGrid, NULL, &w, &err), FT_EINVAL);
    assert_int_equal(ft_fields_writer_create(dir, "", &kGrid, NULL, &w, &err), FT_EINVAL);
    assert_null(w);
    free(p);
}

/* A temporary left by an interrupted run (same pid, as in a container) does
 * not stop the next write, and a published frame is never half-written. */
static void test_fields_interrupted_write(void **state)
{
    (void)state;
    char dir[512], tmp[700], coll[600];
    fresh_dir(dir, sizeof dir, "interrupted");
    size_t n = kGrid.n[0] * kGrid.n[1] * kGrid.n[2];
    double *p = random_array(n, 14);
    const double *u[3] = {p, p, p};
    snprintf(tmp, sizeof tmp, "%s/fields_0000.h5.tmp.%ld", dir, (long)getpid());
    write_bytes(tmp, "half a file", 11);
    snprintf(tmp, sizeof tmp, "%s/fields.xmf.tmp.%ld", dir, (long)getpid());
    write_bytes(tmp, "<Xdmf", 5);
    ft_error err;
    ft_fields_writer *w = NULL;
    assert_int_equal(ft_fields_writer_create(dir, "fields", &kGrid, NULL, &w, &err), FT_OK);
    put_volume_frame(w, 0.0, p, u);
    ft_fields_writer_destroy(&w);
    assert_int_equal(count_matching(dir, ".tmp."), 0);
    snprintf(coll, sizeof coll, "%s/fields.xmf", dir);
    const double times[1] = {0.0};
    const unsigned index[1] = {0};
    check_collection(coll, times, index, 1);
    free(p);
}

static void test_fields_plane(void **state)
{
    (void)state;
    char dir[512], path[600];
    fresh_dir(dir, sizeof dir, "plane");
    const double s = sqrt(0.5);
    const ft_plane_grid plane = {
        {6, 4}, {0.1, 0.2, 0.3}, {s, 0.0, s}, {0.0, 1.0, 0.0}, {0.05, 0.02}};
    size_t n = 6 * 4;
    double *lam = random_array(n, 15);
    double *v[3] = {random_array(n, 16), random_array(n, 17), random_array(n, 18)};
    ft_error err;
    ft_fields_writer *w = NULL;
    assert_int_equal(ft_fields_writer_create_plane(dir, "inflow", &plane, NULL, &w, &err), FT_OK);
    ft_fields_frame *f = NULL;
    assert_int_equal(ft_fields_frame_begin(w, 0.5, &f, &err), FT_OK);
    assert_int_equal(ft_fields_frame_scalar(f, "lambda", "1", 0, 4, lam, &err), FT_OK);
    assert_int_equal(ft_fields_frame_vector(f, "u", "m/s", 0, 4, (const double *const *)v, &err),
                     FT_OK);
    assert_int_equal(ft_fields_frame_commit(&f, &err), FT_OK);
    ft_fields_writer_destroy(&w);

    snprintf(path, sizeof path, "%s/inflow_0000.h5", dir);
    ft_fields_info info;
    assert_int_equal(ft_fields_read_info(path, &info, &err), FT_OK);
    assert_int_equal(info.kind, FT_FIELDS_PLANE);
    assert_memory_equal(&info.plane, &plane, sizeof plane);
    assert_int_equal(info.nfields, 2);
    double *q = calloc(n, sizeof *q);
    assert_int_equal(ft_fields_read_scalar(path, "lambda", 0, 4, q, &err), FT_OK);
    assert_memory_equal(q, lam, n * sizeof *q);
    double *w3[3] = {calloc(n, sizeof(double)), calloc(n, sizeof(double)),
                     calloc(n, sizeof(double))};
    assert_int_equal(ft_fields_read_vector(path, "u", 1, 3, w3, &err), FT_OK);
    for (int c = 0; c < 3; c++)
        assert_memory_equal(w3[c], v[c] + 6, 3 * 6 * sizeof(double));

    snprintf(path, sizeof path, "%s/inflow_0000.xmf", dir);
    xml_doc doc;
    parse_file(path, &doc);
    int dom = xml_child(&doc, 0, "Domain", NULL, NULL, 0);
    int grid = xml_child(&doc, dom, "Grid", NULL, NULL, 0);
    int topo = xml_child(&doc, grid, "Topology", NULL, NULL, 0);
    assert_string_equal(xml_attr(&doc.nodes[topo], "TopologyType"), "3DSMesh");
    assert_string_equal(xml_attr(&doc.nodes[topo], "Dimensions"), "1 4 6"); /* 1 v u */
    int geo = xml_child(&doc, grid, "Geometry", NULL, NULL, 0);
    assert_string_equal(xml_attr(&doc.nodes[geo], "GeometryType"), "XYZ");
    int gd = xml_child(&doc, geo, "DataItem", NULL, NULL, 0);
    assert_string_equal(xml_attr(&doc.nodes[gd], "Dimensions"), "1 4 6 3");
    assert_string_equal(doc.nodes[gd].text, "inflow_0000.h5:/mesh/xyz");
    check_attribute(&doc, grid, "lambda", "Scalar", "1 4 6", "inflow_0000.h5", "8");
    check_attribute(&doc, grid, "u", "Vector", "1 4 6 3", "inflow_0000.h5", "8");
    free(doc.nodes);
    snprintf(path, sizeof path, "%s/inflow.xmf", dir);
    parse_file(path, &doc);
    free(doc.nodes);

    /* axes must be orthonormal */
    ft_plane_grid bad = plane;
    bad.axis_v[0] = 0.5;
    assert_int_equal(ft_fields_writer_create_plane(dir, "bad", &bad, NULL, &w, &err), FT_EINVAL);
    free(lam);
    free(q);
    for (int c = 0; c < 3; c++) {
        free(v[c]);
        free(w3[c]);
    }
}

/* ---- checkpoints -------------------------------------------------------- */

static const uint64_t kCase = UINT64_C(0x0123456789abcdef);

/* The solver-like state used by the checkpoint tests. */
typedef struct {
    double time;
    int64_t step, cycle;
    double dt[3];
    size_t cdims[3]; /* complex spectral field, 4 x 5 x 3 */
    double *uhat;    /* 2 * 60 doubles */
    size_t rdims[4]; /* a real rank-4 array, 2 x 3 x 4 x 5 */
    double *rhs;
} state_t;

static void state_make(state_t *s, uint64_t seed)
{
    s->time = 1.0 / 3.0 + (double)seed;
    s->step = 1000 + (int64_t)seed;
    s->cycle = -7;
    s->dt[0] = 1e-3;
    s->dt[1] = 1.1e-3;
    s->dt[2] = 0.9e-3 + (double)seed * 1e-6;
    s->cdims[0] = 4;
    s->cdims[1] = 5;
    s->cdims[2] = 3;
    s->uhat = random_array(2 * 60, 100 + seed);
    s->rdims[0] = 2;
    s->rdims[1] = 3;
    s->rdims[2] = 4;
    s->rdims[3] = 5;
    s->rhs = random_array(120, 200 + seed);
}

static void state_free(state_t *s)
{
    free(s->uhat);
    free(s->rhs);
}

static void write_state(const char *path, const state_t *s, uint64_t hash)
{
    ft_error err;
    ft_ckpt_writer *w = NULL;
    assert_int_equal(ft_ckpt_writer_open(path, hash, &w, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_double(w, "time", s->time, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_int64(w, "step", s->step, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_int64(w, "cycle", s->cycle, &err), FT_OK);
    size_t three = 3, zero = 0;
    assert_int_equal(ft_ckpt_put_array(w, "dt_history", 1, &three, s->dt, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_array(w, "empty", 1, &zero, NULL, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_complex(w, "uhat", 3, s->cdims, s->uhat, &err), FT_OK);
    /* the rank-4 array in slabs of its first dimension, in order */
    assert_int_equal(ft_ckpt_array_begin(w, "rhs_prev", 4, s->rdims, false, &err), FT_OK);
    assert_int_equal(ft_ckpt_array_slab(w, 0, 1, s->rhs, &err), FT_OK);
    assert_int_equal(ft_ckpt_array_slab(w, 1, 1, s->rhs + 60, &err), FT_OK);
    ft_status st = ft_ckpt_writer_commit(&w, &err);
    if (st != FT_OK)
        fprintf(stderr, "%s\n", err.message);
    assert_int_equal(st, FT_OK);
    assert_null(w);
}

/* Read everything back and compare bit for bit; returns the status of the
 * first failing read (FT_OK if all match). */
static ft_status read_state_matches(const ft_ckpt_reader *r, const state_t *s, bool *same)
{
    ft_error err;
    double t = 0, dt[3] = {0}, uhat[120], rhs[120];
    int64_t step = 0, cycle = 0;
    ft_status st;
    *same = false;
    if ((st = ft_ckpt_get_double(r, "time", &t, &err)) != FT_OK)
        return st;
    if ((st = ft_ckpt_get_int64(r, "step", &step, &err)) != FT_OK)
        return st;
    if ((st = ft_ckpt_get_int64(r, "cycle", &cycle, &err)) != FT_OK)
        return st;
    size_t three = 3;
    if ((st = ft_ckpt_get_array(r, "dt_history", 1, &three, dt, &err)) != FT_OK)
        return st;
    if ((st = ft_ckpt_get_complex(r, "uhat", 3, s->cdims, uhat, &err)) != FT_OK)
        return st;
    if ((st = ft_ckpt_get_array(r, "rhs_prev", 4, s->rdims, rhs, &err)) != FT_OK)
        return st;
    *same = memcmp(&t, &s->time, sizeof t) == 0 && step == s->step && cycle == s->cycle &&
            memcmp(dt, s->dt, sizeof dt) == 0 && memcmp(uhat, s->uhat, sizeof uhat) == 0 &&
            memcmp(rhs, s->rhs, sizeof rhs) == 0;
    return FT_OK;
}

static int64_t step_of(const char *path)
{
    ft_error err;
    ft_ckpt_reader *r = NULL;
    ft_status st = ft_ckpt_open(path, kCase, 0, &r, &err);
    if (st != FT_OK)
        fprintf(stderr, "%s\n", err.message);
    assert_int_equal(st, FT_OK);
    int64_t step = -1;
    assert_int_equal(ft_ckpt_get_int64(r, "step", &step, &err), FT_OK);
    ft_ckpt_reader_close(&r);
    return step;
}

static void test_crc_and_hash(void **state)
{
    (void)state;
    ft_crc32 c;
    ft_crc32_init(&c);
    ft_crc32_update(&c, "1234", 4);
    ft_crc32_update(&c, "56789", 5);
    assert_int_equal(ft_crc32_value(&c), 0xCBF43926u);
    ft_crc32_init(&c);
    assert_int_equal(ft_crc32_value(&c), 0u);
    assert_true(ft_ckpt_hash(FT_CKPT_HASH_INIT, "a", 1) == UINT64_C(0xaf63dc4c8601ec8c));
    assert_true(ft_ckpt_hash(FT_CKPT_HASH_INIT, "", 0) == FT_CKPT_HASH_INIT);
}

static void test_ckpt_roundtrip(void **state)
{
    (void)state;
    char dir[512], path[600];
    fresh_dir(dir, sizeof dir, "ckpt_roundtrip");
    snprintf(path, sizeof path, "%s/state.h5", dir);
    state_t s;
    state_make(&s, 1);
    write_state(path, &s, kCase);
    ft_error err;
    ft_ckpt_reader *r = NULL;
    assert_int_equal(ft_ckpt_open(path, kCase, 0, &r, &err), FT_OK);
    assert_string_equal(ft_ckpt_reader_path(r), path);
    assert_true(ft_ckpt_reader_case_hash(r) == kCase);
    bool same = false;
    assert_int_equal(read_state_matches(r, &s, &same), FT_OK);
    assert_true(same);
    /* shapes, kinds, missing items */
    size_t rank = 0, dims[FT_CKPT_MAX_RANK];
    bool cplx = false;
    assert_int_equal(ft_ckpt_shape(r, "uhat", &rank, dims, &cplx, &err), FT_OK);
    assert_int_equal(rank, 3);
    assert_true(cplx);
    assert_int_equal(dims[0], 4);
    assert_int_equal(dims[2], 3);
    assert_int_equal(ft_ckpt_shape(r, "empty", &rank, dims, &cplx, &err), FT_OK);
    assert_int_equal(rank, 1);
    assert_int_equal(dims[0], 0);
    assert_int_equal(ft_ckpt_shape(r, "time", &rank, dims, &cplx, &err), FT_EINVAL);
    assert_true(ft_ckpt_has(r, "rhs_prev"));
    assert_false(ft_ckpt_has(r, "nothing"));
    double d;
    int64_t i64;
    assert_int_equal(ft_ckpt_get_double(r, "nothing", &d, &err), FT_EKEY);
    assert_non_null(strstr(err.message, "nothing"));
    assert_non_null(strstr(err.message, path));
    assert_int_equal(ft_ckpt_get_double(r, "step", &d, &err), FT_EINVAL);
    assert_int_equal(ft_ckpt_get_int64(r, "time", &i64, &err), FT_EINVAL);
    double uh[120];
    assert_int_equal(ft_ckpt_get_array(r, "uhat", 3, s.cdims, uh, &err), FT_EINVAL);
    /* slab reads */
    double row[60];
    assert_int_equal(ft_ckpt_get_slab(r, "rhs_prev", 4, s.rdims, false, 1, 1, row, &err), FT_OK);
    assert_memory_equal(row, s.rhs + 60, sizeof row);
    assert_int_equal(ft_ckpt_get_slab(r, "rhs_prev", 4, s.rdims, false, 1, 2, row, &err),
                     FT_EINVAL);
    ft_ckpt_reader_close(&r);
    assert_null(r);
    ft_ckpt_reader_close(&r);
    state_free(&s);
}

static void test_ckpt_writer_misuse(void **state)
{
    (void)state;
    char dir[512], path[600];
    fresh_dir(dir, sizeof dir, "ckpt_misuse");
    snprintf(path, sizeof path, "%s/state.h5", dir);
    state_t s;
    state_make(&s, 2);
    write_state(path, &s, kCase);
    ft_error err;
    ft_ckpt_writer *w = NULL;

    /* duplicate name */
    assert_int_equal(ft_ckpt_writer_open(path, kCase, &w, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_int64(w, "step", 1, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_int64(w, "step", 2, &err), FT_EINVAL);
    assert_int_equal(ft_ckpt_writer_commit(&w, &err), FT_EINVAL);
    assert_null(w);
    assert_non_null(strstr(err.message, "earlier put failed"));

    /* slabs out of order */
    assert_int_equal(ft_ckpt_writer_open(path, kCase, &w, &err), FT_OK);
    assert_int_equal(ft_ckpt_array_begin(w, "rhs_prev", 4, s.rdims, false, &err), FT_OK);
    assert_int_equal(ft_ckpt_array_slab(w, 1, 1, s.rhs, &err), FT_EINVAL);
    assert_int_equal(ft_ckpt_writer_commit(&w, &err), FT_EINVAL);

    /* incomplete array */
    assert_int_equal(ft_ckpt_writer_open(path, kCase, &w, &err), FT_OK);
    assert_int_equal(ft_ckpt_array_begin(w, "rhs_prev", 4, s.rdims, false, &err), FT_OK);
    assert_int_equal(ft_ckpt_array_slab(w, 0, 1, s.rhs, &err), FT_OK);
    assert_int_equal(ft_ckpt_writer_commit(&w, &err), FT_EINVAL);
    assert_non_null(strstr(err.message, "rhs_prev"));

    /* a diverged state: refused, naming the item and the index */
    assert_int_equal(ft_ckpt_writer_open(path, kCase, &w, &err), FT_OK);
    s.uhat[2 * 17 + 1] = NAN;
    assert_int_equal(ft_ckpt_put_complex(w, "uhat", 3, s.cdims, s.uhat, &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "uhat"));
    assert_non_null(strstr(err.message, "[1, 0, 2, 1]"));
    /* the writer is unusable from now on, with the first failure's status
     * (a full disk stays FT_EIO, exit 1, through the later puts) */
    assert_int_equal(ft_ckpt_put_double(w, "time", 1.0, &err), FT_ERANGE);
    assert_int_equal(ft_ckpt_writer_commit(&w, &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "uhat"));
    assert_int_equal(ft_ckpt_writer_open(path, kCase, &w, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_double(w, "time", INFINITY, &err), FT_ERANGE);
    assert_non_null(strstr(err.message, "time"));
    assert_int_equal(ft_ckpt_writer_commit(&w, &err), FT_ERANGE);

    /* bad names and ranks */
    assert_int_equal(ft_ckpt_writer_open(path, kCase, &w, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_double(w, "a b", 1.0, &err), FT_EINVAL);
    ft_ckpt_writer_abort(&w);
    assert_null(w);
    assert_int_equal(ft_ckpt_writer_open(path, kCase, &w, &err), FT_OK);
    assert_int_equal(ft_ckpt_put_array(w, "x", 0, s.rdims, s.rhs, &err), FT_EINVAL);
    ft_ckpt_writer_abort(&w);
    ft_ckpt_writer_abort(&w);

    /* none of this touched the checkpoint, made a .prev or left temporaries */
    assert_int_equal(step_of(path), s.step);
    char prev[700];
    snprintf(prev, sizeof prev, "%s.prev", path);
    assert_false(ft_file_exists(prev));
    assert_int_equal(count_matching(dir, ".tmp."), 0);
    state_free(&s);
}

/* Every truncation of a checkpoint is refused with FT_EPARSE naming it. */
static void test_ckpt_truncated(void **state)
{
    (void)state;
    char dir[512], path[600], cut[600];
    fresh_dir(dir, sizeof dir, "ckpt_truncated");
    snprintf(path, sizeof path, "%s/state.h5", dir);
    snprintf(cut, sizeof cut, "%s/cut.h5", dir);
    state_t s;
    state_make(&s, 3);
    write_state(path, &s, kCase);
    size_t len = 0;
    char *bytes = slurp(path, &len);
    assert_true(len > 2000);
    const size_t lengths[] = {0, 1, 7, 8, 100, 511, 512, len / 4, len / 2, (3 * len) / 4,
                              len - 100, len - 9, len - 1};
    for (size_t i = 0; i < sizeof lengths / sizeof lengths[0]; i++) {
        write_bytes(cut, bytes, lengths[i]);
        ft_error err;
        ft_ckpt_reader *r = NULL;
        ft_status st = ft_ckpt_open(cut, kCase, 0, &r, &err);
        if (st != FT_EPARSE)
            fprintf(stderr, "cut at %zu of %zu: %s (%s)\n", lengths[i], len, ft_status_name(st),
                    err.message);
        assert_int_equal(st, FT_EPARSE);
        assert_null(r);
        assert_non_null(strstr(err.message, cut));
    }
    /* a missing file is an I/O error, naming it */
    snprintf(cut, sizeof cut, "%s/missing.h5", dir);
    ft_error err;
    ft_ckpt_reader *r = NULL;
    assert_int_equal(ft_ckpt_open(cut, kCase, 0, &r, &err), FT_EIO);
    assert_non_null(strstr(err.message, cut));
    free(bytes);
    state_free(&s);
}

/* Position of `needle` in `hay`, or SIZE_MAX. */
static size_t find_bytes(const char *hay, size_t n, const void *needle, size_t m)
{
    for (size_t i = 0; i + m <= n; i++)
        if (memcmp(hay + i, needle, m) == 0)
            return i;
    return SIZE_MAX;
}

static void test_ckpt_flipped_bytes(void **state)
{
    (void)state;
    char dir[512], path[600], bad[600];
    fresh_dir(dir, sizeof dir, "ckpt_flipped");
    snprintf(path, sizeof path, "%s/state.h5", dir);
    snprintf(bad, sizeof bad, "%s/bad.h5", dir);
    state_t s;
    state_make(&s, 4);
    write_state(path, &s, kCase);
    size_t len = 0;
    char *bytes = slurp(path, &len);
    char *copy = malloc(len);
    assert_non_null(copy);

    /* A flip inside the data of "uhat" is caught and named. */
    size_t at = find_bytes(bytes, len, s.uhat + 40, 16);
    assert_true(at != SIZE_MAX);
    memcpy(copy, bytes, len);
    copy[at + 3] ^= 0x10;
    write_bytes(bad, copy, len);
    ft_error err;
    ft_ckpt_reader *r = NULL;
    assert_int_equal(ft_ckpt_open(bad, kCase, 0, &r, &err), FT_EPARSE);
    assert_non_null(strstr(err.message, bad));
    assert_non_null(strstr(err.message, "uhat"));

    /* Property: whatever byte is flipped, the file is refused or reads back
     * exactly. Past the 512-byte header (the HDF5 file proper) every flip is
     * refused: the whole-file checksum covers it. */
    size_t refused = 0, accepted = 0;
    size_t stride = len / 1500 + 1;
    for (size_t i = 0; i < len; i += (i < 512 ? 1 : stride)) {
        memcpy(copy, bytes, len);
        copy[i] ^= (char)(1u << (i % 8));
        write_bytes(bad, copy, len);
        r = NULL;
        ft_status st = ft_ckpt_open(bad, kCase, 0, &r, &err);
        if (st != FT_OK) {
            assert_non_null(strstr(err.message, bad));
            refused++;
            continue;
        }
        if (i >= 512)
            fprintf(stderr, "flip at byte %zu of %zu accepted\n", i, len);
        assert_true(i < 512);
        bool same = false;
        st = read_state_matches(r, &s, &same);
        if (st == FT_OK && !same)
            fprintf(stderr, "flip at byte %zu of %zu accepted with different data\n", i, len);
        assert_true(st != FT_OK || same);
        ft_ckpt_reader_close(&r);
        accepted++;
    }
    assert_true(refused > 0);
    (void)accepted;
    free(copy);
    free(bytes);
    state_free(&s);
}

static void test_ckpt_wrong_magic_case_grid(void **state)
{
    (void)state;
    char dir[512], path[600], other[600];
    fresh_dir(dir, sizeof dir, "ckpt_wrong");
    snprintf(path, sizeof path, "%s/state.h5", dir);
    state_t s;
    state_make(&s, 5);
    write_state(path, &s, kCase);
    ft_error err;
    ft_ckpt_reader *r = NULL;

    /* not HDF5 at all */
    snprintf(other, sizeof other, "%s/text.h5", dir);
    write_bytes(other, "time = 3\n", 9);
    assert_int_equal(ft_ckpt_open(other, kCase, 0, &r, &err), FT_EPARSE);
    assert_non_null(strstr(err.message, other));
    /* an HDF5 file that is not a checkpoint (a field file): wrong magic */
    ft_fields_writer *w = NULL;
    assert_int_equal(ft_fields_writer_create(dir, "fields", &kGrid, NULL, &w, &err), FT_OK);
    ft_fields_frame *f = NULL;
    double p[60] = {0};
    assert_int_equal(ft_fields_frame_begin(w, 0.0, &f, &err), FT_OK);
    assert_int_equal(ft_fields_frame_scalar(f, "p", NULL, 0, 3, p, &err), FT_OK);
    assert_int_equal(ft_fields_frame_commit(&f, &err), FT_OK);
    ft_fields_writer_destroy(&w);
    snprintf(other, sizeof other, "%s/fields_0000.h5", dir);
    assert_int_equal(ft_ckpt_open(other, kCase, 0, &r, &err), FT_EPARSE);
    assert_non_null(strstr(err.message, other));
    assert_non_null(strstr(err.message, "not a flaptrim checkpoint"));
    /* and the other way round */
    ft_fields_info info;
    assert_int_equal(ft_fields_read_info(path, &info, &err), FT_EPARSE);
    assert_non_null(strstr(err.message, "not a flaptrim field file"));

    /* another case */
    assert_int_equal(ft_ckpt_open(path, kCase + 1, 0, &r, &err), FT_EINVAL);
    assert_null(r);
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, "another case"));
    assert_int_equal(ft_ckpt_open(path, kCase + 1, FT_CKPT_ANY_CASE, &r, &err), FT_OK);
    ft_ckpt_reader_close(&r);

    /* another grid: shapes named */
    assert_int_equal(ft_ckpt_open(path, kCase, 0, &r, &err), FT_OK);
    size_t dims[3] = {8, 5, 3};
    double *buf = calloc(2 * 8 * 5 * 3, sizeof *buf);
    assert_int_equal(ft_ckpt_get_complex(r, "uhat", 3, dims, buf, &err), FT_EINVAL);
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, "uhat"));
    assert_non_null(strstr(err.message, "4 x 5 x 3"));
    assert_non_null(strstr(err.message, "8 x 5 x 3"));
    size_t dims2[2] = {4, 15};
    assert_int_equal(ft_ckpt_get_complex(r, "uhat", 2, dims2, buf, &err), FT_EINVAL);
    ft_ckpt_reader_close(&r);
    free(buf);
    state_free(&s);
}

/* PATH.prev keeps the previous checkpoint; an interrupted writer (a child
 * process killed mid-write) and a stale temporary leave both intact. */
static void test_ckpt_prev_and_interrupted(void **state)
{
    (void)state;
    char dir[512], path[600], prev[700], stale[700];
    fresh_dir(dir, sizeof dir, "ckpt_prev");
    snprintf(path, sizeof path, "%s/state.h5", dir);
    snprintf(prev, sizeof prev, "%s.prev", path);
    state_t s[4];
    for (int i = 0; i < 4; i++)
        state_make(&s[i], 10 + (uint64_t)i);
    write_state(path, &s[0], kCase);
    assert_false(ft_file_exists(prev));
    write_state(path, &s[1], kCase);
    assert_int_equal(step_of(path), s[1].step);
    assert_int_equal(step_of(prev), s[0].step);
    write_state(path, &s[2], kCase);
    assert_int_equal(step_of(path), s[2].step);
    assert_int_equal(step_of(prev), s[1].step);

    /* A writer dies half-way: its temporary stays, nothing else changes. */
    fflush(NULL);
    pid_t child = fork();
    assert_true(child >= 0);
    if (child == 0) {
        ft_error cerr;
        ft_ckpt_writer *w = NULL;
        if (ft_ckpt_writer_open(path, kCase, &w, &cerr) == FT_OK) {
            ft_ckpt_put_int64(w, "step", 999, &cerr);
            ft_ckpt_put_complex(w, "uhat", 3, s[3].cdims, s[3].uhat, &cerr);
        }
        _exit(0); /* no commit, no cleanup: as if killed */
    }
    int status = 0;
    assert_int_equal(waitpid(child, &status, 0), child);
    snprintf(stale, sizeof stale, "%s.tmp.%ld", path, (long)child);
    assert_true(ft_file_exists(stale));
    assert_int_equal(step_of(path), s[2].step);
    assert_int_equal(step_of(prev), s[1].step);
    /* the dead writer's temporary is not a checkpoint anyone would take */
    ft_error err;
    ft_ckpt_reader *r = NULL;
    assert_true(ft_ckpt_open(stale, kCase, 0, &r, &err) != FT_OK);
    unlink(stale);

    /* A temporary of our own pid (a container's pid 1 after a restart) does
     * not block the next checkpoint. */
    snprintf(stale, sizeof stale, "%s.tmp.%ld", path, (long)getpid());
    write_bytes(stale, "partial", 7);
    write_state(path, &s[3], kCase);
    assert_int_equal(step_of(path), s[3].step);
    assert_int_equal(step_of(prev), s[2].step);
    assert_int_equal(count_matching(dir, ".tmp."), 0);

    /* ft_ckpt_open_latest falls back to .prev when PATH is bad or gone. */
    ft_error why;
    assert_int_equal(ft_ckpt_open_latest(path, kCase, 0, &r, &why, &err), FT_OK);
    assert_string_equal(ft_ckpt_reader_path(r), path);
    assert_int_equal(why.code, FT_OK);
    ft_ckpt_reader_close(&r);
    size_t len = 0;
    char *bytes = slurp(path, &len);
    write_bytes(path, bytes, len / 2);
    assert_int_equal(ft_ckpt_open_latest(path, kCase, 0, &r, &why, &err), FT_OK);
    assert_string_equal(ft_ckpt_reader_path(r), prev);
    assert_int_equal(why.code, FT_EPARSE);
    assert_non_null(strstr(why.message, path));
    bool same = false;
    assert_int_equal(read_state_matches(r, &s[2], &same), FT_OK);
    assert_true(same);
    ft_ckpt_reader_close(&r);
    unlink(path);
    assert_int_equal(ft_ckpt_open_latest(path, kCase, 0, &r, &why, &err), FT_OK);
    assert_int_equal(why.code, FT_EIO);
    ft_ckpt_reader_close(&r);
    /* another case: no fallback */
    write_bytes(path, bytes, len);
    assert_int_equal(ft_ckpt_open_latest(path, kCase + 1, 0, &r, &why, &err), FT_EINVAL);
    assert_null(r);
    /* both unusable: the message names both */
    write_bytes(path, bytes, 100);
    write_bytes(prev, bytes, 200);
    assert_int_equal(ft_ckpt_open_latest(path, kCase, 0, &r, &why, &err), FT_EPARSE);
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, prev));
    free(bytes);
    for (int i = 0; i < 4; i++)
        state_free(&s[i]);
}

/* The library never prints: HDF5's error stack stays off stderr. */
static void test_h5_silent_on_errors(void **state)
{
    (void)state;
    char dir[512], path[600];
    fresh_dir(dir, sizeof dir, "silent");
    snprintf(path, sizeof path, "%s/junk.h5", dir);
    static const char junk[] = "\211HDF\r\n\032\n garbage after the signature";
    write_bytes(path, junk, sizeof junk - 1);
    int saved = -1;
    char *cap = capture_stderr_begin(&saved);
    ft_error err;
    ft_ckpt_reader *r = NULL;
    ft_status a = ft_ckpt_open(path, kCase, 0, &r, &err);
    ft_fields_info info;
    ft_status b = ft_fields_read_info(path, &info, &err);
    double x[4];
    ft_status c = ft_fields_read_scalar(path, "p", 0, 1, x, &err);
    size_t printed = capture_stderr_end(saved, cap);
    assert_int_equal(a, FT_EPARSE);
    assert_int_equal(b, FT_EPARSE);
    assert_int_equal(c, FT_EPARSE);
    assert_int_equal(printed, 0);
}

int main(void)
{
    ft_error err;
    if (ft_mkdir_p(SCRATCH, &err) != FT_OK) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fields_roundtrip_exact),
        cmocka_unit_test(test_fields_float_precision),
        cmocka_unit_test(test_fields_xdmf_frame),
        cmocka_unit_test(test_fields_collection_and_resume),
        cmocka_unit_test(test_fields_incomplete_and_bad_puts),
        cmocka_unit_test(test_fields_interrupted_write),
        cmocka_unit_test(test_fields_plane),
        cmocka_unit_test(test_crc_and_hash),
        cmocka_unit_test(test_ckpt_roundtrip),
        cmocka_unit_test(test_ckpt_writer_misuse),
        cmocka_unit_test(test_ckpt_truncated),
        cmocka_unit_test(test_ckpt_flipped_bytes),
        cmocka_unit_test(test_ckpt_wrong_magic_case_grid),
        cmocka_unit_test(test_ckpt_prev_and_interrupted),
        cmocka_unit_test(test_h5_silent_on_errors),
    };
    /* FT_TEST_FILTER=test_ckpt_* runs a subset (cmocka's glob). */
    const char *filter = getenv("FT_TEST_FILTER");
    if (filter && filter[0])
        cmocka_set_test_filter(filter);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
