/* validate/report_plots.h — private: the PNG plots of the validation
 * report (validate/report.c, flaptrim/validate_report.h), one function per
 * case, each adding its files to the report's output set. */
#ifndef FT_VALIDATE_REPORT_PLOTS_H
#define FT_VALIDATE_REPORT_PLOTS_H

#include "flaptrim/case.h"
#include "flaptrim/output.h"
#include "flaptrim/validate.h"

/* The results of the five cases (each allocated; filled when run). */
typedef struct {
    ft_validate_sphere_result *sphere;
    ft_validate_wing_result *wing;
    ft_validate_hover_result *hover;
    ft_validate_convergence_result *conv;
    ft_validate_insect_result *insect;
} ft_vr_results;

/* Where the plots go, and the names of those written, for report.md. */
typedef struct {
    ft_output_set *set;
    const char *dir;
    char names[16][64];
    int n;
} ft_vr_plots;

ft_status ft_vr_plot_sphere(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err);
ft_status ft_vr_plot_wing(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err);
ft_status ft_vr_plot_hover(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err);
ft_status ft_vr_plot_conv(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err);
ft_status ft_vr_plot_insect(ft_vr_plots *pl, const ft_vr_results *R, ft_error *err);

#endif
