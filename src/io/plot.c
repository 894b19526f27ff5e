/* PNG line plots with PLplot's pngcairo device (flaptrim/plot.h).
 *
 * Thread safety: PLplot keeps process-global state (stream table, current
 * stream, exit handler), so this file is not thread-safe. It also holds the
 * only mutable globals of libflaptrim (the exit escape below), which exist
 * only because PLplot's own state is global.
 *
 * How a plot is written: an atomic file creates "PATH.tmp.<pid>" (which
 * proves the directory exists and is writable: PLplot, given a file it
 * cannot open, retries fopen forever), PLplot renders into that name on a
 * stream of its own, and the temporary is checked for a PNG signature and
 * renamed into place (or handed to the caller's output set).
 */
#define _POSIX_C_SOURCE 200809L

#include "flaptrim/plot.h"

#include <math.h>
#include <plplot.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

_Static_assert(sizeof(PLFLT) == sizeof(double), "PLplot must be built with double PLFLT");

/* ---- validation --------------------------------------------------------- */

static ft_status check_series(size_t p, size_t k, const ft_plot_series *s, ft_error *err)
{
    if (s->n == 0 || !s->x || !s->y)
        return ft_error_set(err, FT_EINVAL, "plot: panel %zu series %zu has no points", p + 1,
                            k + 1);
    if (s->n > (size_t)INT32_MAX)
        return ft_error_set(err, FT_EINVAL, "plot: panel %zu series %zu has too many points",
                            p + 1, k + 1);
    if ((unsigned)s->marker > FT_MARKER_CROSS || (unsigned)s->line > FT_LINE_NONE)
        return ft_error_set(err, FT_EINVAL, "plot: panel %zu series %zu: bad marker or line",
                            p + 1, k + 1);
    for (size_t i = 0; i < s->n; i++)
        if (!isfinite(s->x[i]) || !isfinite(s->y[i]))
            return ft_error_set(err, FT_EINVAL,
                                "plot: panel %zu series %zu ('%s'): point %zu is not finite",
                                p + 1, k + 1, s->label ? s->label : "unlabelled", i);
    return FT_OK;
}

static ft_status check_panel(size_t p, const ft_plot_panel *panel, ft_error *err)
{
    if (!panel->series || panel->nseries == 0)
        return ft_error_set(err, FT_EINVAL, "plot: panel %zu has no series", p + 1);
    if (panel->ref_line && !isfinite(panel->ref_y))
        return ft_error_set(err, FT_EINVAL, "plot: panel %zu: reference line is not finite",
                            p + 1);
    for (size_t k = 0; k < panel->nseries; k++) {
        ft_status st = check_series(p, k, &panel->series[k], err);
        if (st != FT_OK)
            return st;
    }
    return FT_OK;
}

static bool size_ok(int px)
{
    return px == 0 || (px >= 200 && px <= 8000);
}

static ft_status check_spec(const ft_plot_panels_spec *s, ft_error *err)
{
    if (!s || !s->path || !s->path[0])
        return ft_error_set(err, FT_EINVAL, "plot: no output path");
    /* PLplot expands "%n" in file names into family member numbers. */
    if (strstr(s->path, "%n"))
        return ft_error_set_at(err, FT_EINVAL, s->path, 0, NULL,
                               "plot file names cannot contain \"%%n\"");
    if (!s->panels || s->npanels == 0 || s->npanels > FT_PLOT_MAX_PANELS)
        return ft_error_set_at(err, FT_EINVAL, s->path, 0, NULL,
                               "plot needs 1 to %d panels, got %zu", FT_PLOT_MAX_PANELS,
                               s->npanels);
    if (!size_ok(s->width_px) || !size_ok(s->height_px))
        return ft_error_set_at(err, FT_EINVAL, s->path, 0, NULL,
                               "plot size %dx%d px is outside 200..8000", s->width_px,
                               s->height_px);
    for (size_t p = 0; p < s->npanels; p++) {
        ft_status st = check_panel(p, &s->panels[p], err);
        if (st != FT_OK) {
            ft_error_prefix(err, "%s: ", s->path);
            return st;
        }
    }
    return FT_OK;
}

/* ---- ranges ------------------------------------------------------------- */

typedef struct {
    double lo, hi;
} range;

static range range_empty(void)
{
    return (range){INFINITY, -INFINITY};
}

static void range_add(range *r, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        r->lo = fmin(r->lo, v[i]);
        r->hi = fmax(r->hi, v[i]);
    }
}

/* Widen by `frac` of the span on each side so curves do not sit on the
 * frame; a flat range gets a span of its own size (or 1 around zero). */
static range range_pad(range r, double frac)
{
    double span = r.hi - r.lo;
    if (!(span > 0.0)) {
        double half = r.lo != 0.0 ? 0.5 * fabs(r.lo) : 0.5;
        return (range){r.lo - half, r.hi + half};
    }
    return (range){r.lo - frac * span, r.hi + frac * span};
}

static range x_range(const ft_plot_panels_spec *s)
{
    range r = range_empty();
    for (size_t p = 0; p < s->npanels; p++)
        for (size_t k = 0; k < s->panels[p].nseries; k++)
            range_add(&r, s->panels[p].series[k].x, s->panels[p].series[k].n);
    return range_pad(r, 0.02);
}

static range y_range(const ft_plot_panel *panel)
{
    range r = range_empty();
    for (size_t k = 0; k < panel->nseries; k++)
        range_add(&r, panel->series[k].y, panel->series[k].n);
    if (panel->ref_line)
        range_add(&r, &panel->ref_y, 1);
    return range_pad(r, 0.05);
}

/* ---- drawing ------------------------------------------------------------ */

/* cmap0: 0 background, 1 axes and text, 2 grid, then the series palette
 * (matplotlib's "tab10", chosen for being distinguishable). */
enum { COL_BG = 0, COL_FG = 1, COL_GRID = 2, COL_FIRST_SERIES = 3, N_SERIES_COLORS = 10 };

static void set_palette(void)
{
    static const PLINT r[] = {255, 0, 200, 31, 255, 44, 214, 148, 140, 227, 127, 188, 23};
    static const PLINT g[] = {255, 0, 200, 119, 127, 160, 39, 103, 86, 119, 127, 189, 190};
    static const PLINT b[] = {255, 0, 200, 180, 14, 44, 40, 189, 75, 194, 127, 34, 207};
    plscmap0(r, g, b, (PLINT)(sizeof r / sizeof r[0]));
}

static PLINT series_color(size_t k)
{
    return (PLINT)(COL_FIRST_SERIES + k % N_SERIES_COLORS);
}

/* Marker glyph height relative to PLplot's default character height. */
#define MARKER_SCALE 0.7

/* Character height relative to PLplot's default: smaller when panels are
 * many, so labels of neighbouring panels do not collide. */
static PLFLT text_scale(const ft_plot_panels_spec *s)
{
    return s->npanels > 2 ? 0.9 : 1.0;
}

/* UTF-8 glyphs rendered by the cairo driver's fonts. */
static const char *marker_glyph(ft_plot_marker m)
{
    switch (m) {
    case FT_MARKER_CIRCLE:
        return "\xe2\x97\x8b"; /* U+25CB white circle */
    case FT_MARKER_SQUARE:
        return "\xe2\x96\xa1"; /* U+25A1 white square */
    case FT_MARKER_TRIANGLE:
        return "\xe2\x96\xb3"; /* U+25B3 white up-pointing triangle */
    case FT_MARKER_DOT:
        return "\xe2\x97\x8f"; /* U+25CF black circle */
    case FT_MARKER_PLUS:
        return "+";
    case FT_MARKER_CROSS:
        return "\xc3\x97"; /* U+00D7 multiplication sign */
    default:
        return "";
    }
}

static PLINT line_style(ft_plot_line_style l)
{
    return l == FT_LINE_DASHED ? 2 : 1; /* PLplot: 1 continuous, 2 short dashes */
}

static void draw_series(const ft_plot_series *s, size_t k, PLFLT text_height)
{
    PLINT n = (PLINT)s->n;
    plcol0(series_color(k));
    if (s->line != FT_LINE_NONE) {
        pllsty(line_style(s->line));
        plwidth(2.0);
        plline(n, s->x, s->y);
        pllsty(1);
        plwidth(1.0);
    }
    if (s->marker != FT_MARKER_NONE) {
        plschr(0.0, MARKER_SCALE); /* full-size glyphs swamp dense data */
        plstring(n, s->x, s->y, marker_glyph(s->marker));
        plschr(0.0, text_height);
    }
}

static void draw_ref_line(double y, range xr)
{
    PLFLT xs[2] = {xr.lo, xr.hi}, ys[2] = {y, y};
    plcol0(COL_FG);
    pllsty(3); /* long dashes: distinct from dashed series */
    plline(2, xs, ys);
    pllsty(1);
}

/* pllegend wants one array per attribute. */
typedef struct {
    PLINT *opt, *text_col, *line_col, *line_sty, *sym_col, *sym_num;
    PLFLT *line_w, *sym_scale;
    const char **text, **sym;
} legend_arrays;

static void legend_free(legend_arrays *a)
{
    free(a->opt);
    free(a->line_w);
    free(a->text);
}

static bool legend_alloc(legend_arrays *a, size_t n)
{
    PLINT *ints = calloc(6 * n, sizeof *ints);
    PLFLT *flts = calloc(2 * n, sizeof *flts);
    const char **strs = calloc(2 * n, sizeof *strs);
    if (!ints || !flts || !strs) {
        free(ints);
        free(flts);
        free(strs);
        return false;
    }
    *a = (legend_arrays){ints, ints + n, ints + 2 * n, ints + 3 * n, ints + 4 * n,
                         ints + 5 * n, flts, flts + n, strs, strs + n};
    return true;
}

static void legend_entry(legend_arrays *a, size_t i, const ft_plot_series *s, size_t k)
{
    a->opt[i] = (s->line != FT_LINE_NONE ? PL_LEGEND_LINE : 0) |
                (s->marker != FT_MARKER_NONE ? PL_LEGEND_SYMBOL : 0);
    if (!a->opt[i])
        a->opt[i] = PL_LEGEND_NONE;
    a->text_col[i] = COL_FG;
    a->line_col[i] = a->sym_col[i] = series_color(k);
    a->line_sty[i] = line_style(s->line);
    a->line_w[i] = 2.0;
    a->sym_num[i] = 2;
    a->sym_scale[i] = MARKER_SCALE;
    a->text[i] = s->label;
    a->sym[i] = marker_glyph(s->marker);
}

/* Returns false only when out of memory (the plot is still valid without a
 * legend, but we report it rather than silently drop it). */
static bool draw_legend(const ft_plot_panel *panel)
{
    size_t n = 0;
    for (size_t k = 0; k < panel->nseries; k++)
        n += panel->series[k].label != NULL;
    if (n == 0)
        return true;
    legend_arrays a;
    if (!legend_alloc(&a, n))
        return false;
    for (size_t k = 0, i = 0; k < panel->nseries; k++)
        if (panel->series[k].label)
            legend_entry(&a, i++, &panel->series[k], k);
    PLFLT w, h;
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE, 0.02, 0.03, 0.08, COL_BG,
             COL_FG, 1, 0, 0, (PLINT)n, a.opt, 1.0, 0.9, 2.0, 0.0, a.text_col, a.text, NULL,
             NULL, NULL, NULL, a.line_col, a.line_sty, a.line_w, a.sym_col, a.sym_scale,
             a.sym_num, a.sym);
    legend_free(&a);
    return true;
}

/* Normalised page coordinates of panel p (0 = top). */
static void panel_viewport(size_t p, size_t np, PLFLT box[4])
{
    const double left = 0.11, right = 0.97, top = 0.92, bottom = 0.11, gap = 0.025;
    double h = (top - bottom - gap * (double)(np - 1)) / (double)np;
    double yt = top - (double)p * (h + gap);
    box[0] = left;
    box[1] = right;
    box[2] = yt - h;
    box[3] = yt;
}

static bool draw_panel(const ft_plot_panels_spec *s, size_t p, range xr)
{
    const ft_plot_panel *panel = &s->panels[p];
    bool last = p + 1 == s->npanels;
    PLFLT box[4];
    panel_viewport(p, s->npanels, box);
    range yr = y_range(panel);
    plvpor(box[0], box[1], box[2], box[3]);
    plwind(xr.lo, xr.hi, yr.lo, yr.hi);
    plcol0(COL_GRID);
    plbox("g", 0.0, 0, "g", 0.0, 0);
    plcol0(COL_FG);
    plbox(last ? "bcnst" : "bcst", 0.0, 0, "bcnstv", 0.0, 0);
    if (panel->ylabel)
        plmtex("l", 5.0, 0.5, 0.5, panel->ylabel);
    if (p == 0 && s->title)
        plmtex("t", 1.2, 0.5, 0.5, s->title);
    if (last && s->xlabel)
        plmtex("b", 3.0, 0.5, 0.5, s->xlabel);
    if (panel->ref_line)
        draw_ref_line(panel->ref_y, xr);
    for (size_t k = 0; k < panel->nseries; k++)
        draw_series(&panel->series[k], k, text_scale(s));
    return !panel->legend || draw_legend(panel);
}

/* Everything between plinit and plend1 on the current (fresh) stream. */
static bool draw_page(const ft_plot_panels_spec *s, const char *tmp)
{
    int w = s->width_px ? s->width_px : FT_PLOT_DEFAULT_WIDTH;
    int h = s->height_px ? s->height_px : FT_PLOT_DEFAULT_HEIGHT;
    plsdev("pngcairo");
    plsfnam(tmp);
    plspage(0.0, 0.0, w, h, 0, 0);
    set_palette();
    plinit();
    pladv(0);
    plschr(0.0, text_scale(s));
    range xr = x_range(s);
    bool ok = true;
    for (size_t p = 0; p < s->npanels; p++)
        ok = draw_panel(s, p, xr) && ok;
    plend1();
    return ok;
}

/* ---- PLplot error capture ----------------------------------------------- */

/* PLplot's plexit() prints and calls exit() unless its exit handler does
 * not return; ours jumps back into plot_render(). These two globals are
 * the price of PLplot's global handler (see the top of the file). */
static jmp_buf *plot_escape;
static char plot_exit_msg[256];

static int plot_exit_handler(const char *msg)
{
    snprintf(plot_exit_msg, sizeof plot_exit_msg, "%s", msg ? msg : "");
    if (plot_escape)
        longjmp(*plot_escape, 1);
    return 1;
}

static bool device_available(const char *name)
{
    enum { MAX_DEVS = 128 };
    const char *menu_buf[MAX_DEVS], *dev_buf[MAX_DEVS];
    const char **menu = menu_buf, **devs = dev_buf;
    int n = MAX_DEVS;
    plgDevs(&menu, &devs, &n);
    for (int i = 0; i < n; i++)
        if (devs[i] && strcmp(devs[i], name) == 0)
            return true;
    return false;
}

/* PLplot prefixes its messages with banner lines; keep the last line. */
static const char *plplot_reason(const char *msg)
{
    const char *p = strstr(msg, "***\n");
    return p ? p + 4 : msg;
}

/* Render onto a stream of our own, then make the caller's stream current
 * again. After an escape from plexit the stream is abandoned (PLplot is in
 * an unknown state), never reused. */
static ft_status plot_render(const ft_plot_panels_spec *s, const char *tmp, ft_error *err)
{
    if (!device_available("pngcairo"))
        return ft_error_set_at(err, FT_EIO, s->path, 0, NULL,
                               "PLplot has no pngcairo device (install plplot-driver-cairo)");
    PLINT previous = 0, stream = -1;
    plgstrm(&previous);
    plmkstrm(&stream);
    if (stream < 0)
        return ft_error_set_at(err, FT_EIO, s->path, 0, NULL, "PLplot: no free plot stream");
    PLINT code = 0;
    char msg[2048] = "";
    plsError(&code, msg); /* plabort() now records instead of printing */
    jmp_buf escape;
    plot_escape = &escape;
    plsexit(plot_exit_handler);
    if (setjmp(escape) != 0) {
        plsexit(NULL);
        plot_escape = NULL;
        plsstrm(previous);
        return ft_error_set_at(err, FT_EIO, s->path, 0, NULL, "PLplot failed: %s",
                               plot_exit_msg);
    }
    bool ok = draw_page(s, tmp);
    plsexit(NULL);
    plot_escape = NULL;
    plsstrm(previous);
    if (code != 0)
        return ft_error_set_at(err, FT_EIO, s->path, 0, NULL, "PLplot failed: %s",
                               plplot_reason(msg));
    if (!ok)
        return ft_error_set_at(err, FT_ENOMEM, s->path, 0, NULL, "out of memory drawing legend");
    return FT_OK;
}

/* ---- output ------------------------------------------------------------- */

static ft_status check_png(const char *path, const char *tmp, ft_error *err)
{
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char head[8] = {0};
    FILE *fp = fopen(tmp, "rb");
    size_t got = fp ? fread(head, 1, sizeof head, fp) : 0;
    if (fp)
        fclose(fp);
    if (got != sizeof head || memcmp(head, sig, sizeof sig) != 0)
        return ft_error_set_at(err, FT_EIO, path, 0, NULL, "PLplot wrote no PNG image");
    return FT_OK;
}

ft_status ft_plot_panels(const ft_plot_panels_spec *spec, ft_error *err)
{
    ft_status st = check_spec(spec, err);
    if (st != FT_OK)
        return st;
    ft_atomic_file *f = NULL;
    st = ft_atomic_open(spec->path, &f, err);
    if (st == FT_OK)
        st = ft_atomic_release_stream(f, err); /* PLplot writes by name */
    if (st == FT_OK)
        st = plot_render(spec, ft_atomic_temp_path(f), err);
    if (st == FT_OK)
        st = check_png(spec->path, ft_atomic_temp_path(f), err);
    if (st != FT_OK) {
        ft_atomic_abort(&f);
        return st;
    }
    return spec->outputs ? ft_output_set_adopt(spec->outputs, &f, err)
                         : ft_atomic_commit(&f, err);
}

ft_status ft_plot_lines(const ft_plot_spec *spec, ft_error *err)
{
    if (!spec)
        return ft_error_set(err, FT_EINVAL, "plot: NULL spec");
    ft_plot_panel panel = {spec->ylabel, spec->series, spec->nseries,
                           spec->legend, spec->ref_line, spec->ref_y};
    ft_plot_panels_spec panels = {spec->path,     spec->title,     spec->xlabel, &panel, 1,
                                  spec->width_px, spec->height_px, spec->outputs};
    return ft_plot_panels(&panels, err);
}
