/* flaptrim/plot.h — PNG line plots (PLplot, "pngcairo" device).
 *
 * One call draws one PNG: a single axes (ft_plot_lines) or several panels
 * stacked vertically sharing the x axis (ft_plot_panels), with optional
 * legend, markers and a dashed horizontal reference line. Ranges are
 * automatic with a small margin. The file is written atomically: nothing
 * appears at the path unless the whole plot succeeded.
 *
 * Text (titles, labels, legend entries) goes through PLplot's text engine,
 * where '#' starts an escape sequence: "#gw" is a Greek omega, "#u2#d" a
 * superscript 2. Write "##" for a literal '#'.
 *
 * NOT THREAD-SAFE. PLplot keeps process-global state (the stream table, the
 * current stream, the exit handler), so plotting must happen on one thread
 * at a time. Each call uses its own PLplot stream and ends it, so no
 * settings leak between calls or into a caller's own PLplot stream. The rest
 * of libflaptrim has no global mutable state.
 */
#ifndef FLAPTRIM_PLOT_H
#define FLAPTRIM_PLOT_H

#include "flaptrim/status.h"
#include "flaptrim/output.h"

#include <stdbool.h>
#include <stddef.h>

typedef enum ft_plot_marker {
    FT_MARKER_NONE = 0,
    FT_MARKER_CIRCLE,
    FT_MARKER_SQUARE,
    FT_MARKER_TRIANGLE,
    FT_MARKER_DOT, /* filled circle */
    FT_MARKER_PLUS,
    FT_MARKER_CROSS
} ft_plot_marker;

typedef enum ft_plot_line_style {
    FT_LINE_SOLID = 0,
    FT_LINE_DASHED,
    FT_LINE_NONE /* markers only */
} ft_plot_line_style;

/* One curve: n points (x[i], y[i]), all finite. Arrays are borrowed for the
 * call only. A NULL label keeps the series out of the legend. Colours are
 * assigned in order from a fixed palette. */
typedef struct ft_plot_series {
    const double *x;
    const double *y;
    size_t n;
    const char *label;
    ft_plot_marker marker;
    ft_plot_line_style line;
} ft_plot_series;

/* One axes of a stacked figure. */
typedef struct ft_plot_panel {
    const char *ylabel;
    const ft_plot_series *series;
    size_t nseries;
    bool legend;   /* legend of the labelled series, top right */
    bool ref_line; /* dashed horizontal line at y = ref_y */
    double ref_y;
} ft_plot_panel;

enum { FT_PLOT_MAX_PANELS = 8, FT_PLOT_DEFAULT_WIDTH = 1000, FT_PLOT_DEFAULT_HEIGHT = 700 };

/* A single-axes plot. */
typedef struct ft_plot_spec {
    const char *path; /* output PNG; its directory must exist */
    const char *title;
    const char *xlabel;
    const char *ylabel;
    const ft_plot_series *series;
    size_t nseries;
    bool legend;
    bool ref_line;
    double ref_y;
    int width_px; /* 0: FT_PLOT_DEFAULT_WIDTH; otherwise 200..8000 */
    int height_px; /* 0: FT_PLOT_DEFAULT_HEIGHT; otherwise 200..8000 */
    ft_output_set *outputs; /* NULL: publish now; else join this set */
} ft_plot_spec;

/* Panels stacked top to bottom with one shared x range; the title goes
 * above the first panel and the x label below the last. */
typedef struct ft_plot_panels_spec {
    const char *path;
    const char *title;
    const char *xlabel;
    const ft_plot_panel *panels;
    size_t npanels; /* 1..FT_PLOT_MAX_PANELS */
    int width_px;
    int height_px;
    ft_output_set *outputs;
} ft_plot_panels_spec;

/* Draw and write the PNG. Errors: FT_EINVAL (bad spec: no points, NULL
 * arrays, non-finite values, bad size; the message names panel and
 * series), FT_EIO (cannot create the file, PLplot or its pngcairo device
 * failed or is missing), FT_ENOMEM. On failure no file is left behind. */
ft_status ft_plot_lines(const ft_plot_spec *spec, ft_error *err);
ft_status ft_plot_panels(const ft_plot_panels_spec *spec, ft_error *err);

#endif
