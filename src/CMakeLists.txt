# libflaptrim: one list per module; the CLI is a thin program on top.
set(FT_CORE core/status.c core/units.c core/option_check.c)
set(FT_CASE case/case.c case/case_report.c case/case_check.c case/case_keys.c case/module_defaults.c case/suggest.c
    case/case_hash.c)
set(FT_MODEL model/planform.c model/vehicle.c model/kinematics.c model/flight.c)
set(FT_AERO aero/aero.c qs/coefficients.c qs/qs.c qs/body_aero.c)
set(FT_TRIM trim/trim_options.c trim/equations.c trim/trim.c trim/uncertainty.c)
set(FT_COUPLE couple/delta.c couple/couple.c couple/external.c couple/kinematics_file.c)
set(FT_OPTIMIZE optimize/free_keys.c optimize/sqp.c optimize/optimize.c optimize/nested.c
  optimize/simultaneous.c)
set(FT_STABILITY stability/rigid_body.c stability/modes.c stability/floquet.c stability/analyse.c)
set(FT_IO io/csv.c io/json.c io/json_exact.c io/stale_temps.c io/plot.c io/fsutil.c
  io/h5_plumbing.c io/h5fields_layout.c io/h5fields_writer.c io/h5fields_frame.c io/h5fields_xdmf.c
  io/h5fields_read.c io/checkpoint_hash.c io/checkpoint_item.c io/checkpoint_seal.c
  io/checkpoint_write.c io/checkpoint_read.c
  io/airloads_file.c)
# The solver core: every source that sees the solver's fields (struct
# ft_ns_solver, the FFT layer), compiled twice, in double (in libflaptrim's
# own list) and in single precision (flaptrim_single below), with the names
# of cfd/precision_names.h; cfd/precision.c picks one per solver
# (cfd/real.h, docs/theory.md §10). A new source that sees the fields goes
# here (and fft_mpi.c's line below).
set(FT_CFD_PRECISION cfd/fft_fftw.c cfd/fft_mirror.c cfd/solver.c cfd/rhs.c cfd/projection.c
  cfd/stepper.c cfd/stepper_strang.c cfd/parts.c cfd/forces.c cfd/mask_ellipsoid.c cfd/diagnostics.c
  cfd/mask_wing.c cfd/checkpoint_state.c cfd/fields_output.c cfd/model_checkpoint.c
  cfd/surface_split.c cfd/backend_cpu.c cfd/backend_guard.c cfd/kernels_physical.c
  cfd/kernels_spectral.c cfd/kernels_ab2.c cfd/kernels_rk3.c)
set(FT_CFD ${FT_CFD_PRECISION} cfd/precision.c cfd/grid.c cfd/sponge.c
  cfd/cfd_model.c cfd/cfd_options.c cfd/symmetry.c cfd/domain.c cfd/leak.c cfd/richardson.c cfd/levels.c)
# results: the files and JSON documents of the commands (loads histories,
# summaries, trim/sweep/stability/optimize JSON, sweep tables and plots), above
# case/ and the studies whose results they write; io/ below knows none of them
set(FT_RESULTS results/loads_io.c results/cycle_output.c results/summary_json.c results/trim_json.c
  results/sweep_json.c results/stability_json.c results/optimize_json.c results/sweep_output.c)
# study: above one trim: sweeps, the [coupling] model, resumable coupling (flaptrim/study.h)
set(FT_STUDY study/sweep.c study/hooks.c study/cfd_prepare.c study/hf_model.c study/couple_store.c)
set(FT_VALIDATE validate/numerics.c validate/checks.c validate/progress.c validate/sphere.c
  validate/wing.c validate/flap.c validate/hover.c validate/insect.c validate/report.c
  validate/report_plots.c validate/runstore.c)

# capi: the flat JSON entry layer (flaptrim/capi.h) that python/flaptrim calls,
# and the builders of the commands' JSON and tables it uses (flaptrim/results_json.h)
set(FT_CAPI capi/capi_case.c capi/capi_cycle.c capi/capi_sweep.c capi/capi_stability.c
  capi/capi_optimize.c)

add_library(flaptrim ${FT_CORE} ${FT_CASE} ${FT_MODEL} ${FT_AERO} ${FT_TRIM} ${FT_COUPLE} ${FT_OPTIMIZE} ${FT_STABILITY} ${FT_IO} ${FT_CFD} ${FT_VALIDATE}
  ${FT_STUDY} ${FT_RESULTS} ${FT_CAPI})
target_include_directories(flaptrim
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(flaptrim PRIVATE ${FLAPTRIM_WARNINGS})
target_link_libraries(flaptrim PUBLIC m PRIVATE PkgConfig::GSL PkgConfig::INIH PkgConfig::CJSON PkgConfig::PLPLOT)
# NLopt: the SQP of the least-power trim (optimize/sqp.c)
target_link_libraries(flaptrim PRIVATE PkgConfig::NLOPT)
# HDF5 (fields, checkpoints): Debian's serial build is "hdf5-serial" ("hdf5" may name the MPI one).
pkg_search_module(HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5-serial hdf5)
target_link_libraries(flaptrim PRIVATE PkgConfig::HDF5)
# CFD: FFTW3 (pkg-config names only -lfftw3) with OpenMP loops and FFTW's OpenMP threads, so
# loops and transforms share one thread pool; without OpenMP, FFTW's pthreads (fftw3_threads).
# The single-precision core uses FFTW's float library, fftw3f (Debian: libfftw3-dev too).
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET GLOBAL fftw3)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET GLOBAL fftw3f)
set_source_files_properties(${FT_CFD_PRECISION} PROPERTIES COMPILE_OPTIONS
  "-include;${PROJECT_SOURCE_DIR}/src/cfd/precision_names.h")
add_library(flaptrim_single OBJECT ${FT_CFD_PRECISION})
target_compile_definitions(flaptrim_single PRIVATE FT_NS_SINGLE)
target_include_directories(flaptrim_single PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_compile_options(flaptrim_single PRIVATE ${FLAPTRIM_WARNINGS})
set_target_properties(flaptrim_single PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(flaptrim_single PRIVATE PkgConfig::FFTW3F)
target_sources(flaptrim PRIVATE $<TARGET_OBJECTS:flaptrim_single>)
find_package(OpenMP COMPONENTS C)
if(OpenMP_C_FOUND)
  set_target_properties(OpenMP::OpenMP_C PROPERTIES IMPORTED_GLOBAL TRUE)
  target_link_libraries(flaptrim PRIVATE fftw3_omp fftw3f_omp PkgConfig::FFTW3 PkgConfig::FFTW3F
    OpenMP::OpenMP_C)
  target_link_libraries(flaptrim_single PRIVATE OpenMP::OpenMP_C)
else()
  target_link_libraries(flaptrim PRIVATE fftw3_threads fftw3f_threads PkgConfig::FFTW3
    PkgConfig::FFTW3F)
endif()
# MPI (optional): FFTW-MPI's slab decomposition behind the same FFT layer (cfd/fft_mpi.c);
# on by default when MPI (C) and libfftw3_mpi are found (Debian: libopenmpi-dev
# openmpi-bin libfftw3-mpi-dev). Off, the serial FFT backend is all there is.
find_package(MPI COMPONENTS C QUIET)
find_library(FFTW3_MPI_LIBRARY fftw3_mpi HINTS ${FFTW3_LIBRARY_DIRS})
find_library(FFTW3F_MPI_LIBRARY fftw3f_mpi HINTS ${FFTW3F_LIBRARY_DIRS})
find_path(FFTW3_MPI_INCLUDE_DIR fftw3-mpi.h HINTS ${FFTW3_INCLUDE_DIRS})
if(MPI_C_FOUND AND FFTW3_MPI_LIBRARY AND FFTW3F_MPI_LIBRARY AND FFTW3_MPI_INCLUDE_DIR)
  set(FT_MPI_FOUND ON)
else()
  set(FT_MPI_FOUND OFF)
endif()
option(FLAPTRIM_MPI "MPI with FFTW-MPI's slab decomposition in the Navier-Stokes solver" ${FT_MPI_FOUND})
if(FLAPTRIM_MPI)
  if(NOT FT_MPI_FOUND)
    message(FATAL_ERROR "FLAPTRIM_MPI=ON needs MPI for C, libfftw3_mpi and libfftw3f_mpi "
      "(Debian: libopenmpi-dev openmpi-bin libfftw3-mpi-dev), or -DFLAPTRIM_MPI=OFF")
  endif()
  set_target_properties(MPI::MPI_C PROPERTIES IMPORTED_GLOBAL TRUE)
  set_source_files_properties(cfd/fft_mpi.c PROPERTIES COMPILE_OPTIONS
    "-include;${PROJECT_SOURCE_DIR}/src/cfd/precision_names.h")
  target_sources(flaptrim PRIVATE cfd/fft_mpi.c)
  target_sources(flaptrim_single PRIVATE cfd/fft_mpi.c)
  target_compile_definitions(flaptrim PRIVATE FT_HAVE_MPI)
  target_compile_definitions(flaptrim_single PRIVATE FT_HAVE_MPI)
  target_include_directories(flaptrim SYSTEM PRIVATE ${FFTW3_MPI_INCLUDE_DIR})
  target_include_directories(flaptrim_single SYSTEM PRIVATE ${FFTW3_MPI_INCLUDE_DIR})
  target_link_libraries(flaptrim PRIVATE ${FFTW3_MPI_LIBRARY} ${FFTW3F_MPI_LIBRARY} MPI::MPI_C)
  target_link_libraries(flaptrim_single PRIVATE MPI::MPI_C)
endif()
message(STATUS "flaptrim: MPI ${FLAPTRIM_MPI}")
# For flaptrim.pc: what a static link of libflaptrim needs besides pkg-config
# modules (FFTW's thread and MPI libraries have no .pc files on Debian).
set(FT_PC_REQUIRES "gsl nlopt inih libcjson plplot fftw3 fftw3f ${HDF5_MODULE_NAME}")
# FT_PC_LIBS follows what was detected: FFTW's OpenMP or pthreads library,
# libmvec only when the QS loop uses it (set below), MPI's FFTW.
if(OpenMP_C_FOUND)
  set(FT_PC_LIBS "-lfftw3_omp -lfftw3f_omp")
else()
  set(FT_PC_LIBS "-lfftw3_threads -lfftw3f_threads")
endif()
if(FLAPTRIM_MPI)
  set(FT_PC_REQUIRES "${FT_PC_REQUIRES} ompi-c")
  set(FT_PC_LIBS "-lfftw3_mpi -lfftw3f_mpi ${FT_PC_LIBS}")
endif()
# The QS strip loop is written to vectorise (#pragma omp simd, branch-free);
# glibc's libmvec supplies a vector atan2 when the toolchain has it
# (docs/performance.md). -fno-math-errno lets sqrt vectorise and
# -fno-trapping-math lets the comparisons be if-converted; the library never
# reads errno after maths calls nor enables floating-point traps.
set_source_files_properties(qs/qs.c PROPERTIES COMPILE_OPTIONS "-fopenmp-simd;-fno-math-errno;-fno-trapping-math")
include(CheckCSourceRuns)
set(CMAKE_REQUIRED_FLAGS "-O2 -fopenmp-simd -fno-math-errno -fno-trapping-math")
set(CMAKE_REQUIRED_LIBRARIES mvec m)
check_c_source_runs("
#include <math.h>
#pragma omp declare simd notinbranch
double atan2(double, double);
double a[64], b[64], o[64];
int main(void) {
  for (int i = 0; i < 64; i++) { a[i] = i + 1; b[i] = 64 - i; }
#pragma omp simd
  for (int i = 0; i < 64; i++) o[i] = atan2(a[i], b[i]);
  return fabs(o[63] - atan2(64.0, 1.0)) < 1e-14 ? 0 : 1;
}" FT_HAVE_LIBMVEC)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LIBRARIES)
if(FT_HAVE_LIBMVEC)
  target_compile_definitions(flaptrim PRIVATE FT_HAVE_LIBMVEC)
  target_link_libraries(flaptrim PUBLIC mvec)
  set(FT_PC_LIBS "${FT_PC_LIBS} -lmvec")
endif()
set(FT_PC_REQUIRES "${FT_PC_REQUIRES}" PARENT_SCOPE)
set(FT_PC_LIBS "${FT_PC_LIBS} -lm" PARENT_SCOPE)
set_target_properties(flaptrim PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0 POSITION_INDEPENDENT_CODE ON)
install(TARGETS flaptrim ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# The same objects (already position-independent) as libflaptrim.so for
# Python's ctypes (python/flaptrim, docs/python.md); the CLI and the tests
# link the static library. Linking the static target gives the shared one
# its dependencies; its objects add nothing the shared library lacks.
add_library(flaptrim_shared SHARED $<TARGET_OBJECTS:flaptrim>)
# --no-undefined: a symbol the objects use but nothing defines fails here,
# not when Python loads the library.
target_link_libraries(flaptrim_shared PRIVATE flaptrim)
target_link_options(flaptrim_shared PRIVATE LINKER:--no-undefined)
set_target_properties(flaptrim_shared PROPERTIES OUTPUT_NAME flaptrim VERSION ${PROJECT_VERSION}
  SOVERSION 0)
install(TARGETS flaptrim_shared LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# python/flaptrim: `import flaptrim` (docs/python.md), installed with a
# _install.py that gives the installed library's path relative to the
# package, so a relocated prefix (`cmake --install --prefix`) still works.
# Default lib/python3/dist-packages: Debian's python3 searches it under /usr
# (not under the multiarch CMAKE_INSTALL_LIBDIR).
set(FLAPTRIM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE PATH
  "where `cmake --install` puts the flaptrim Python package (relative: under the prefix)")
if(IS_ABSOLUTE "${FLAPTRIM_PYTHON_INSTALL_DIR}")
  set(FT_PY_PKG "${FLAPTRIM_PYTHON_INSTALL_DIR}/flaptrim")
else()
  set(FT_PY_PKG "${CMAKE_INSTALL_PREFIX}/${FLAPTRIM_PYTHON_INSTALL_DIR}/flaptrim")
endif()
file(RELATIVE_PATH FT_PY_TO_LIB "${FT_PY_PKG}" "${CMAKE_INSTALL_FULL_LIBDIR}/libflaptrim.so.0")
file(WRITE ${PROJECT_BINARY_DIR}/python/_install.py
  "# written by CMake: libflaptrim.so.0 relative to this package\nLIBRARY = \"${FT_PY_TO_LIB}\"\n")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/flaptrim DESTINATION ${FLAPTRIM_PYTHON_INSTALL_DIR}
  PATTERN __pycache__ EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/python/_install.py DESTINATION ${FLAPTRIM_PYTHON_INSTALL_DIR}/flaptrim)

add_executable(flaptrim_cli cli/main.c cli/common.c cli/report.c cli/cmd_info.c cli/cmd_qs.c cli/cmd_keys.c cli/cmd_trim.c cli/cmd_sweep.c
  cli/sweep_output.c cli/cmd_envelope.c cli/cmd_cfd.c cli/cfd_run.c cli/levels_report.c cli/couple_uncertainty.c cli/trim_input.c cli/cmd_couple.c cli/couple_run.c
  cli/cmd_validate.c cli/cmd_stability.c cli/sweep_stability.c cli/cmd_optimize.c cli/couple_input.c)
target_sources(flaptrim_cli PRIVATE cli/wait_policy.c)
target_compile_definitions(flaptrim_cli PRIVATE FLAPTRIM_VERSION="${PROJECT_VERSION}")
if(OpenMP_C_FOUND)
  # the CLI runs with passive OpenMP waiting unless OMP_WAIT_POLICY is set (cli/wait_policy.h)
  target_compile_definitions(flaptrim_cli PRIVATE FT_CLI_OPENMP)
endif()
set_target_properties(flaptrim_cli PROPERTIES OUTPUT_NAME flaptrim RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The CLI is a client of the public headers only (include/, from the library
# target) and of its own (src/cli: "common.h"); src/ is not on its path, so the
# build refuses a private library header in the program.
target_include_directories(flaptrim_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/cli)
target_compile_options(flaptrim_cli PRIVATE ${FLAPTRIM_WARNINGS})
target_link_libraries(flaptrim_cli PRIVATE flaptrim PkgConfig::CJSON)
if(FLAPTRIM_MPI)
  # MPI_Init_thread / MPI_Finalize around the program, the world communicator for cfd
  target_compile_definitions(flaptrim_cli PRIVATE FT_CLI_MPI)
  target_link_libraries(flaptrim_cli PRIVATE MPI::MPI_C)
endif()
install(TARGETS flaptrim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
