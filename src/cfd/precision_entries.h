/* The solver's entry points (cfd/precision_names.h): one row per function
 * that code outside the solver core calls with a solver, as
 *   FT_NS_ENTRY(return type, name, (parameters), (arguments), selector)
 *   FT_NS_VOID_ENTRY(name, (parameters), (arguments), selector)
 * the selector an expression of the parameters, true when the call goes
 * to the single build: FT_NS_SOLVER_SINGLE(solver or NULL) or, for
 * ft_ns_create, FT_NS_OPTIONS_SINGLE(options). Expanded by
 * cfd/precision.c only. */
FT_NS_ENTRY(ft_status, ft_ns_create, (const ft_ns_options *opt, ft_ns_solver **out, ft_error *err),
            (opt, out, err), FT_NS_OPTIONS_SINGLE(opt))
FT_NS_VOID_ENTRY(ft_ns_destroy, (ft_ns_solver **s), (s), FT_NS_SOLVER_SINGLE(s ? *s : NULL))
FT_NS_ENTRY(ft_status, ft_ns_add_part,
            (ft_ns_solver *s, const ft_ns_part_type *type, void *ctx, const double max_extent[3],
             int *part_id, ft_error *err),
            (s, type, ctx, max_extent, part_id, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_add_ellipsoid,
            (ft_ns_solver *s, const ft_ns_ellipsoid *e, int *part_id, ft_error *err),
            (s, e, part_id, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_set_velocity,
            (ft_ns_solver *s, ft_ns_velocity_fn fn, void *ctx, ft_error *err), (s, fn, ctx, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_set_moment_point,
            (ft_ns_solver *s, int part, const double x0[3], ft_error *err), (s, part, x0, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_step, (ft_ns_solver *s, double dt_cap, ft_error *err),
            (s, dt_cap, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_advance,
            (ft_ns_solver *s, double t_end, long max_steps, long *steps_done, ft_error *err),
            (s, t_end, max_steps, steps_done, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_part_loads,
            (const ft_ns_solver *s, int part, ft_ns_loads *out, ft_error *err),
            (s, part, out, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(int, ft_ns_part_count, (const ft_ns_solver *s), (s), FT_NS_SOLVER_SINGLE(s))
FT_NS_VOID_ENTRY(ft_ns_get_grid, (const ft_ns_solver *s, ft_ns_grid_info *g), (s, g), FT_NS_SOLVER_SINGLE(s))
FT_NS_VOID_ENTRY(ft_ns_get_stats, (const ft_ns_solver *s, ft_ns_stats *st), (s, st), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(double, ft_ns_time, (const ft_ns_solver *s), (s), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(double, ft_ns_energy, (const ft_ns_solver *s), (s), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(double, ft_ns_dissipation, (const ft_ns_solver *s), (s), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_max_divergence, (ft_ns_solver *s, double *div_max, ft_error *err),
            (s, div_max, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_get_velocity,
            (ft_ns_solver *s, double *const u[3], double *const vort[3], ft_error *err),
            (s, u, vort, err), FT_NS_SOLVER_SINGLE(s))
/* flaptrim/ns_io.h */
FT_NS_ENTRY(ft_status, ft_ns_save_state,
            (ft_ns_solver *s, const char *path, uint64_t case_hash, ft_error *err),
            (s, path, case_hash, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_load_state,
            (ft_ns_solver *s, const char *path, uint64_t case_hash, ft_error *err),
            (s, path, case_hash, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_compute_fields,
            (ft_ns_solver *s, const ft_ns_fields *out, ft_error *err), (s, out, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_split_density,
            (ft_ns_solver *s, double *const pressure[3], double *const viscous[3], ft_error *err),
            (s, pressure, viscous, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_part_split,
            (ft_ns_solver *s, int part, const double *const pressure[3],
             const double *const viscous[3], ft_ns_split_loads *out, ft_error *err),
            (s, part, pressure, viscous, out, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_VOID_ENTRY(ft_ns_interpolate,
                 (ft_ns_solver *s, const double *field, size_t n, const double *x, double *out),
                 (s, field, n, x, out), FT_NS_SOLVER_SINGLE(s))
/* flaptrim/cfd_masks.h */
FT_NS_ENTRY(ft_status, ft_cfd_add_wing,
            (ft_ns_solver *s, const ft_cfd_wing *w, int *part_id, ft_error *err),
            (s, w, part_id, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_cfd_wing_span_loads,
            (ft_ns_solver *s, int part, const double *const u[3], int nbins, double *force,
             double *power, ft_error *err),
            (s, part, u, nbins, force, power, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_cfd_wing_span_split,
            (ft_ns_solver *s, int part, const double *const pressure[3],
             const double *const viscous[3], int nbins, ft_ns_split_loads *strips, ft_error *err),
            (s, part, pressure, viscous, nbins, strips, err), FT_NS_SOLVER_SINGLE(s))
/* cfd/checkpoint_state.h */
FT_NS_ENTRY(ft_status, ft_ns_state_write, (ft_ns_solver *s, ft_ckpt_writer *w, ft_error *err),
            (s, w, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_state_read, (ft_ns_solver *s, const ft_ckpt_reader *r, ft_error *err),
            (s, r, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_ns_state_read_velocity,
            (ft_ns_solver *s, const ft_ckpt_reader *r, int *used, double *source_t, char *why,
             size_t why_len, ft_error *err),
            (s, r, used, source_t, why, why_len, err), FT_NS_SOLVER_SINGLE(s))
/* cfd/model_checkpoint.h */
FT_NS_ENTRY(ft_status, ft_cfd_checkpoint_write,
            (const char *path, uint64_t hash, ft_ns_solver *s, const ft_cfd_run *r,
             double wall_seconds, const ft_cfd_fields_state *fs, ft_error *err),
            (path, hash, s, r, wall_seconds, fs, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_cfd_checkpoint_read,
            (const char *path, uint64_t hash, int max_cycles, ft_ns_solver *s, ft_cfd_run *r,
             ft_cfd_reserve_fn reserve, void *ctx, ft_cfd_fields_state *fs, char *notice,
             size_t notice_len, ft_error *err),
            (path, hash, max_cycles, s, r, reserve, ctx, fs, notice, notice_len, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_cfd_checkpoint_warm,
            (const char *path, uint64_t hash, int max_cycles, ft_ns_solver *s,
             ft_cfd_start *kind, char *notice, size_t notice_len, ft_error *err),
            (path, hash, max_cycles, s, kind, notice, notice_len, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_cfd_agree, (ft_ns_solver *s, ft_status st, ft_error *err),
            (s, st, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(int, ft_cfd_agree_flag, (ft_ns_solver *s, int flag), (s, flag), FT_NS_SOLVER_SINGLE(s))
/* cfd/fields_output.h */
FT_NS_ENTRY(ft_status, ft_cfd_fields_open,
            (ft_ns_solver *s, const char *dir, unsigned first_index,
             const ft_cfd_fields_geometry *g, ft_cfd_fields_out **out, ft_error *err),
            (s, dir, first_index, g, out, err), FT_NS_SOLVER_SINGLE(s))
FT_NS_ENTRY(ft_status, ft_cfd_fields_write, (ft_cfd_fields_out *o, ft_ns_solver *s, ft_error *err),
            (o, s, err), FT_NS_SOLVER_SINGLE(s))
