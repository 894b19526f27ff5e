/* Symbol names of the two builds of the solver core (cfd/real.h),
 * force-included (-include) into every source of FT_CFD_PRECISION in
 * src/CMakeLists.txt, never included by hand.
 *
 * Entry points (FT_NS_ENTRY below): the functions that code outside the
 * core calls with a solver; each build defines its own, name_d (double)
 * or name_f (single), and cfd/precision.c defines `name` itself, which
 * hands the call to the build of the solver's precision. The list must
 * match the table of cfd/precision_entries.h (a name missing from one is
 * an undefined or a duplicate symbol when libflaptrim.so links).
 *
 * Everything else the core defines keeps its name in the double build
 * (the tests of the FFT layer and the half box call those directly) and
 * gets the suffix _f in the single build (FT_NS_INTERNAL). A new global
 * function in the core goes into one of the two lists. */
#ifndef FT_CFD_PRECISION_NAMES_H
#define FT_CFD_PRECISION_NAMES_H

#ifdef FT_NS_SINGLE
#define FT_NS_ENTRY_NAME(name) name##_f
#define FT_NS_INTERNAL_NAME(name) name##_f
#else
#define FT_NS_ENTRY_NAME(name) name##_d
#define FT_NS_INTERNAL_NAME(name) name
#endif

/* entry points (cfd/precision_entries.h) */
#define ft_ns_add_ellipsoid FT_NS_ENTRY_NAME(ft_ns_add_ellipsoid)
#define ft_ns_add_part FT_NS_ENTRY_NAME(ft_ns_add_part)
#define ft_ns_advance FT_NS_ENTRY_NAME(ft_ns_advance)
#define ft_ns_create FT_NS_ENTRY_NAME(ft_ns_create)
#define ft_ns_destroy FT_NS_ENTRY_NAME(ft_ns_destroy)
#define ft_ns_dissipation FT_NS_ENTRY_NAME(ft_ns_dissipation)
#define ft_ns_energy FT_NS_ENTRY_NAME(ft_ns_energy)
#define ft_ns_get_grid FT_NS_ENTRY_NAME(ft_ns_get_grid)
#define ft_ns_get_stats FT_NS_ENTRY_NAME(ft_ns_get_stats)
#define ft_ns_get_velocity FT_NS_ENTRY_NAME(ft_ns_get_velocity)
#define ft_ns_max_divergence FT_NS_ENTRY_NAME(ft_ns_max_divergence)
#define ft_ns_part_count FT_NS_ENTRY_NAME(ft_ns_part_count)
#define ft_ns_part_loads FT_NS_ENTRY_NAME(ft_ns_part_loads)
#define ft_ns_set_moment_point FT_NS_ENTRY_NAME(ft_ns_set_moment_point)
#define ft_ns_set_velocity FT_NS_ENTRY_NAME(ft_ns_set_velocity)
#define ft_ns_step FT_NS_ENTRY_NAME(ft_ns_step)
#define ft_ns_time FT_NS_ENTRY_NAME(ft_ns_time)
#define ft_ns_compute_fields FT_NS_ENTRY_NAME(ft_ns_compute_fields)
#define ft_ns_interpolate FT_NS_ENTRY_NAME(ft_ns_interpolate)
#define ft_ns_load_state FT_NS_ENTRY_NAME(ft_ns_load_state)
#define ft_ns_save_state FT_NS_ENTRY_NAME(ft_ns_save_state)
#define ft_ns_part_split FT_NS_ENTRY_NAME(ft_ns_part_split)
#define ft_ns_split_density FT_NS_ENTRY_NAME(ft_ns_split_density)
#define ft_ns_state_read FT_NS_ENTRY_NAME(ft_ns_state_read)
#define ft_ns_state_read_velocity FT_NS_ENTRY_NAME(ft_ns_state_read_velocity)
#define ft_ns_state_write FT_NS_ENTRY_NAME(ft_ns_state_write)
#define ft_cfd_add_wing FT_NS_ENTRY_NAME(ft_cfd_add_wing)
#define ft_cfd_wing_span_loads FT_NS_ENTRY_NAME(ft_cfd_wing_span_loads)
#define ft_cfd_wing_span_split FT_NS_ENTRY_NAME(ft_cfd_wing_span_split)
#define ft_cfd_agree FT_NS_ENTRY_NAME(ft_cfd_agree)
#define ft_cfd_agree_flag FT_NS_ENTRY_NAME(ft_cfd_agree_flag)
#define ft_cfd_checkpoint_read FT_NS_ENTRY_NAME(ft_cfd_checkpoint_read)
#define ft_cfd_checkpoint_warm FT_NS_ENTRY_NAME(ft_cfd_checkpoint_warm)
#define ft_cfd_checkpoint_write FT_NS_ENTRY_NAME(ft_cfd_checkpoint_write)
#define ft_cfd_fields_open FT_NS_ENTRY_NAME(ft_cfd_fields_open)
#define ft_cfd_fields_write FT_NS_ENTRY_NAME(ft_cfd_fields_write)

/* the rest */
#define ft_cfd_body_to_box FT_NS_INTERNAL_NAME(ft_cfd_body_to_box)
#define ft_cfd_fields_close FT_NS_INTERNAL_NAME(ft_cfd_fields_close)
#define ft_cfd_fields_discard FT_NS_INTERNAL_NAME(ft_cfd_fields_discard)
#define ft_cfd_fields_geometry_of FT_NS_INTERNAL_NAME(ft_cfd_fields_geometry_of)
#define ft_cfd_fields_next_index FT_NS_INTERNAL_NAME(ft_cfd_fields_next_index)
#define ft_cfd_fields_publish FT_NS_INTERNAL_NAME(ft_cfd_fields_publish)
#define ft_cfd_model_hash FT_NS_INTERNAL_NAME(ft_cfd_model_hash)
#define ft_cfd_wing_default_mask FT_NS_INTERNAL_NAME(ft_cfd_wing_default_mask)
#define ft_cfd_wing_mirror_gap FT_NS_INTERNAL_NAME(ft_cfd_wing_mirror_gap)
#define ft_cfd_wing_strips FT_NS_INTERNAL_NAME(ft_cfd_wing_strips)
#define ft_fft_agree FT_NS_INTERNAL_NAME(ft_fft_agree)
#define ft_fft_alloc_field FT_NS_INTERNAL_NAME(ft_fft_alloc_field)
#define ft_fft_backward FT_NS_INTERNAL_NAME(ft_fft_backward)
#define ft_fft_backward_parity FT_NS_INTERNAL_NAME(ft_fft_backward_parity)
#define ft_fft_check_args FT_NS_INTERNAL_NAME(ft_fft_check_args)
#define ft_fft_check_comm FT_NS_INTERNAL_NAME(ft_fft_check_comm)
#define ft_fft_comm_max FT_NS_INTERNAL_NAME(ft_fft_comm_max)
#define ft_fft_counters FT_NS_INTERNAL_NAME(ft_fft_counters)
#define ft_fft_create FT_NS_INTERNAL_NAME(ft_fft_create)
#define ft_fft_create_mirror FT_NS_INTERNAL_NAME(ft_fft_create_mirror)
#define ft_fft_destroy FT_NS_INTERNAL_NAME(ft_fft_destroy)
#define ft_fft_field_doubles FT_NS_INTERNAL_NAME(ft_fft_field_doubles)
#define ft_fft_field_doubles_mirror FT_NS_INTERNAL_NAME(ft_fft_field_doubles_mirror)
#define ft_fft_forward FT_NS_INTERNAL_NAME(ft_fft_forward)
#define ft_fft_forward_parity FT_NS_INTERNAL_NAME(ft_fft_forward_parity)
#define ft_fft_free_field FT_NS_INTERNAL_NAME(ft_fft_free_field)
#define ft_fft_get_layout FT_NS_INTERNAL_NAME(ft_fft_get_layout)
#define ft_fft_max FT_NS_INTERNAL_NAME(ft_fft_max)
#define ft_fft_mirror_backward FT_NS_INTERNAL_NAME(ft_fft_mirror_backward)
#define ft_fft_mirror_forward FT_NS_INTERNAL_NAME(ft_fft_mirror_forward)
#define ft_fft_mpi_agree FT_NS_INTERNAL_NAME(ft_fft_mpi_agree)
#define ft_fft_mpi_backward FT_NS_INTERNAL_NAME(ft_fft_mpi_backward)
#define ft_fft_mpi_check FT_NS_INTERNAL_NAME(ft_fft_mpi_check)
#define ft_fft_mpi_comm_max FT_NS_INTERNAL_NAME(ft_fft_mpi_comm_max)
#define ft_fft_mpi_field_doubles FT_NS_INTERNAL_NAME(ft_fft_mpi_field_doubles)
#define ft_fft_mpi_forward FT_NS_INTERNAL_NAME(ft_fft_mpi_forward)
#define ft_fft_mpi_free FT_NS_INTERNAL_NAME(ft_fft_mpi_free)
#define ft_fft_mpi_plan FT_NS_INTERNAL_NAME(ft_fft_mpi_plan)
#define ft_fft_mpi_reduce FT_NS_INTERNAL_NAME(ft_fft_mpi_reduce)
#define ft_fft_planner_flags FT_NS_INTERNAL_NAME(ft_fft_planner_flags)
#define ft_fft_serial_layout FT_NS_INTERNAL_NAME(ft_fft_serial_layout)
#define ft_fft_sum FT_NS_INTERNAL_NAME(ft_fft_sum)
#define ft_fft_wtime FT_NS_INTERNAL_NAME(ft_fft_wtime)
#define ft_ns_curl_hat FT_NS_INTERNAL_NAME(ft_ns_curl_hat)
#define ft_ns_divergence_hat FT_NS_INTERNAL_NAME(ft_ns_divergence_hat)
#define ft_ns_fft_effort_name FT_NS_INTERNAL_NAME(ft_ns_fft_effort_name)
#define ft_ns_forces_compute FT_NS_INTERNAL_NAME(ft_ns_forces_compute)
#define ft_ns_impose_mean FT_NS_INTERNAL_NAME(ft_ns_impose_mean)
#define ft_ns_memory_estimate FT_NS_INTERNAL_NAME(ft_ns_memory_estimate)
#define ft_ns_mpi_available FT_NS_INTERNAL_NAME(ft_ns_mpi_available)
#define ft_ns_normalise_truncate_project FT_NS_INTERNAL_NAME(ft_ns_normalise_truncate_project)
#define ft_ns_options_check FT_NS_INTERNAL_NAME(ft_ns_options_check)
#define ft_ns_options_default FT_NS_INTERNAL_NAME(ft_ns_options_default)
#define ft_ns_parts_free FT_NS_INTERNAL_NAME(ft_ns_parts_free)
#define ft_ns_parts_speed FT_NS_INTERNAL_NAME(ft_ns_parts_speed)
#define ft_ns_parts_update FT_NS_INTERNAL_NAME(ft_ns_parts_update)
#define ft_ns_rhs FT_NS_INTERNAL_NAME(ft_ns_rhs)
#define ft_ns_rhs_complete FT_NS_INTERNAL_NAME(ft_ns_rhs_complete)
#define ft_ns_rhs_finish FT_NS_INTERNAL_NAME(ft_ns_rhs_finish)
#define ft_ns_rhs_prepare FT_NS_INTERNAL_NAME(ft_ns_rhs_prepare)
#define ft_ns_rhs_transforms FT_NS_INTERNAL_NAME(ft_ns_rhs_transforms)
#define ft_ns_precision_name FT_NS_INTERNAL_NAME(ft_ns_precision_name)
#define ft_ns_scheme_name FT_NS_INTERNAL_NAME(ft_ns_scheme_name)
#define ft_ns_strang_step FT_NS_INTERNAL_NAME(ft_ns_strang_step)
#define ft_ns_penalty_row FT_NS_INTERNAL_NAME(ft_ns_penalty_row)
#define ft_ns_choose_dt FT_NS_INTERNAL_NAME(ft_ns_choose_dt)
#define ft_ns_backend_cpu FT_NS_INTERNAL_NAME(ft_ns_backend_cpu)
#define ft_ns_backend_guard FT_NS_INTERNAL_NAME(ft_ns_backend_guard)
#define ft_ns_cpu_nonlinear_pass FT_NS_INTERNAL_NAME(ft_ns_cpu_nonlinear_pass)
#define ft_ns_cpu_relaxation_pass FT_NS_INTERNAL_NAME(ft_ns_cpu_relaxation_pass)
#define ft_ns_cpu_max_abs FT_NS_INTERNAL_NAME(ft_ns_cpu_max_abs)
#define ft_ns_cpu_pressure_hat FT_NS_INTERNAL_NAME(ft_ns_cpu_pressure_hat)
#define ft_ns_cpu_laplacian_hat FT_NS_INTERNAL_NAME(ft_ns_cpu_laplacian_hat)
#define ft_ns_cpu_spectral_sum FT_NS_INTERNAL_NAME(ft_ns_cpu_spectral_sum)
#define ft_ns_cpu_ab2_update FT_NS_INTERNAL_NAME(ft_ns_cpu_ab2_update)
#define ft_ns_cpu_add_penalty FT_NS_INTERNAL_NAME(ft_ns_cpu_add_penalty)
#define ft_ns_cpu_heun_predict FT_NS_INTERNAL_NAME(ft_ns_cpu_heun_predict)
#define ft_ns_cpu_heun_correct FT_NS_INTERNAL_NAME(ft_ns_cpu_heun_correct)
#define ft_ns_cpu_add_projected_increment FT_NS_INTERNAL_NAME(ft_ns_cpu_add_projected_increment)
#define ft_ns_cpu_stage_update FT_NS_INTERNAL_NAME(ft_ns_cpu_stage_update)

#endif
