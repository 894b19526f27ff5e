# Unit and physics tests (cmocka under CTest). One executable per source file.
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

# ft_add_test(DIR/NAME [PRIVATE_UNITS] [sources...]): tests/DIR/NAME.c as test
# NAME; the directories mirror src/ (tests/cfd/ tests src/cfd/, ...). A test
# sees the public headers only, unless PRIVATE_UNITS puts src/ on its path: it
# then tests a private unit on purpose, and its first line says which.
function(ft_add_test path)
  cmake_parse_arguments(T "PRIVATE_UNITS" "" "" ${ARGN})
  get_filename_component(name ${path} NAME)
  add_executable(${name} ${path}.c ${T_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(T_PRIVATE_UNITS)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  endif()
  target_compile_options(${name} PRIVATE ${FLAPTRIM_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    FT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    FT_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE flaptrim PkgConfig::CMOCKA PkgConfig::CJSON m)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=stdout")
endfunction()

ft_add_test(core/test_status)
ft_add_test(core/test_units PRIVATE_UNITS)
ft_add_test(case/test_case PRIVATE_UNITS)
ft_add_test(case/test_options_check PRIVATE_UNITS)
ft_add_test(io/test_io PRIVATE_UNITS)
ft_add_test(model/test_planform)
ft_add_test(model/test_kinematics PRIVATE_UNITS)
ft_add_test(model/test_flight PRIVATE_UNITS)
ft_add_test(qs/test_qs PRIVATE_UNITS)
ft_add_test(trim/test_trim)
ft_add_test(couple/test_couple)
ft_add_test(couple/test_couple_resume PRIVATE_UNITS)
ft_add_test(optimize/test_optimize PRIVATE_UNITS)
ft_add_test(stability/test_stability)
# the hover cubic's roots, independently of the eigensolver under test
target_link_libraries(test_stability PRIVATE PkgConfig::GSL)
# the external-solver model, with the worked example as its command
ft_add_test(couple/test_external PRIVATE_UNITS)
target_compile_definitions(test_external PRIVATE FT_QS_EXTERNAL="$<TARGET_FILE:flaptrim_qs_external>")
add_dependencies(test_external flaptrim_qs_external)
# the study layer (flaptrim/study.h): resumable coupling with the same example command
ft_add_test(study/test_study PRIVATE_UNITS)
target_compile_definitions(test_study PRIVATE FT_QS_EXTERNAL="$<TARGET_FILE:flaptrim_qs_external>")
add_dependencies(test_study flaptrim_qs_external)
ft_add_test(io/test_h5 PRIVATE_UNITS)
ft_add_test(cfd/test_cfd_fft PRIVATE_UNITS)
ft_add_test(cfd/test_cfd_ns)
ft_add_test(cfd/test_cfd_sphere)
ft_add_test(cfd/test_cfd_insect)
ft_add_test(cfd/test_cfd_frame)
ft_add_test(cfd/test_cfd_restart PRIVATE_UNITS)
ft_add_test(validate/test_validate)
ft_add_test(validate/test_validate_resume)
# the test's own spectral divergence of the field files
target_link_libraries(test_cfd_restart PRIVATE PkgConfig::FFTW3)
ft_add_test(cfd/test_cfd_warm)
ft_add_test(cfd/test_cfd_precision)
ft_add_test(cfd/test_cfd_split)
ft_add_test(cfd/test_cfd_scheme)
ft_add_test(cfd/test_cfd_backend PRIVATE_UNITS)
ft_add_test(cfd/test_cfd_symmetry PRIVATE_UNITS)
# the C entry layer that python/flaptrim calls (flaptrim/capi.h)
ft_add_test(capi/test_capi)
ft_add_test(cfd/test_cfd_domain)
ft_add_test(cfd/test_richardson)
ft_add_test(trim/test_trim_uncertainty)
ft_add_test(qs/test_qs_revolving)
ft_add_test(cfd/test_cfd_levels PRIVATE_UNITS)
# the umbrella header with the public include path only (no src/)
add_executable(test_umbrella capi/test_umbrella.c)
target_compile_options(test_umbrella PRIVATE ${FLAPTRIM_WARNINGS})
target_link_libraries(test_umbrella PRIVATE flaptrim PkgConfig::CMOCKA m)
add_test(NAME test_umbrella COMMAND test_umbrella)
# what the program writes, written through the public headers only (no src/)
add_executable(test_outputs io/test_outputs.c)
target_compile_options(test_outputs PRIVATE ${FLAPTRIM_WARNINGS})
target_compile_definitions(test_outputs PRIVATE FT_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
target_link_libraries(test_outputs PRIVATE flaptrim PkgConfig::CMOCKA PkgConfig::CJSON m)
add_test(NAME test_outputs COMMAND test_outputs)

# 1 rank against 2 ranks (FFTW-MPI slabs) under mpiexec -n 2; skipped, with the
# reason, without MPI or mpiexec. The environment lets Open MPI run as root (CI
# containers), oversubscribe a small box, launch locally without ssh and keep to
# shared memory (no network); other MPIs ignore the OMPI_ variables. Passive OpenMP
# waits keep 2 ranks x 2 threads fast on fewer than 4 cores.
if(FLAPTRIM_MPI AND MPIEXEC_EXECUTABLE AND EXISTS "${MPIEXEC_EXECUTABLE}")
  add_executable(test_cfd_mpi cfd/test_cfd_mpi.c)
  target_include_directories(test_cfd_mpi PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(test_cfd_mpi PRIVATE ${FLAPTRIM_WARNINGS})
  target_link_libraries(test_cfd_mpi PRIVATE flaptrim MPI::MPI_C PkgConfig::CMOCKA m)
  add_test(NAME test_cfd_mpi COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2
    ${MPIEXEC_PREFLAGS} $<TARGET_FILE:test_cfd_mpi> ${MPIEXEC_POSTFLAGS})
  set(FT_MPI_ENV CMOCKA_MESSAGE_OUTPUT=stdout OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
    OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_plm=isolated OMPI_MCA_btl=self,vader
    OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_pml=ob1 OMP_WAIT_POLICY=passive)
  if(FLAPTRIM_SANITIZE)
    # lsan.supp says why Open MPI's own leaks are suppressed and why the slow unwinder
    list(APPEND FT_MPI_ENV LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:fast_unwind_on_malloc=0)
  endif()
  set_tests_properties(test_cfd_mpi PROPERTIES ENVIRONMENT "${FT_MPI_ENV}" PROCESSORS 2 TIMEOUT 120)
else()
  if(FLAPTRIM_MPI)
    set(FT_MPI_SKIP "no mpiexec was found")
  else()
    set(FT_MPI_SKIP "this build has no MPI (FLAPTRIM_MPI=OFF)")
  endif()
  add_test(NAME test_cfd_mpi COMMAND ${CMAKE_COMMAND} -E echo "test_cfd_mpi skipped: ${FT_MPI_SKIP}")
  set_tests_properties(test_cfd_mpi PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
endif()

# Command-line tests: run the program on good and bad input and check exit
# status and outputs (tests/cli/*.sh).
file(GLOB FT_CLI_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${FT_CLI_TESTS})
  get_filename_component(tname ${script} NAME_WE)
  add_test(NAME cli_${tname} COMMAND bash ${script} $<TARGET_FILE:flaptrim_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${tname})
  # exit status 77: skipped (a script says why, e.g. a long CFD run under
  # the sanitizers, which FLAPTRIM_SANITIZED tells it about)
  set_tests_properties(cli_${tname} PROPERTIES SKIP_RETURN_CODE 77)
  if(FLAPTRIM_SANITIZE)
    set_tests_properties(cli_${tname} PROPERTIES ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp;FLAPTRIM_SANITIZED=1")
  endif()
endforeach()
# The long set (tests/cli/long/*.sh, label "long"): CFD runs of minutes that
# the default suite leaves out to keep CI short; -DFLAPTRIM_LONG_TESTS=ON
# registers them, `ctest -L long` runs them.
option(FLAPTRIM_LONG_TESTS "register the long CFD tests (tests/cli/long/, ctest -L long)" OFF)
if(FLAPTRIM_LONG_TESTS)
  file(GLOB FT_CLI_LONG_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/long/*.sh)
  foreach(script ${FT_CLI_LONG_TESTS})
    get_filename_component(tname ${script} NAME_WE)
    add_test(NAME long_${tname} COMMAND bash ${script} $<TARGET_FILE:flaptrim_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/long_${tname})
    set_tests_properties(long_${tname} PROPERTIES LABELS long SKIP_RETURN_CODE 77 TIMEOUT 3600)
  endforeach()
endif()
# mpiexec -n 2 flaptrim cfd against one process (tests/cli/cfd_mpi.sh skips
# itself without FT_MPIEXEC)
if(FLAPTRIM_MPI AND MPIEXEC_EXECUTABLE AND EXISTS "${MPIEXEC_EXECUTABLE}")
  set_property(TEST cli_cfd_mpi APPEND PROPERTY ENVIRONMENT "FT_MPIEXEC=${MPIEXEC_EXECUTABLE}" ${FT_MPI_ENV})
  set_tests_properties(cli_cfd_mpi PROPERTIES PROCESSORS 2)
endif()
# flaptrim validate --quick takes minutes at -O2; sanitized or unoptimised builds
# run its --smoke level instead (tests/cli/validate_quick.sh, docs/validation.md).
if(FLAPTRIM_SANITIZE OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  set_property(TEST cli_validate_quick APPEND PROPERTY ENVIRONMENT FT_VALIDATE_LEVEL=smoke)
endif()
set_tests_properties(cli_validate_quick PROPERTIES TIMEOUT 900)

# The Python binding (python/flaptrim over libflaptrim.so) against the
# program: python3 -m unittest over python/tests/, with a python3 that has
# numpy (Debian: python3-numpy; FLAPTRIM_PYTHON names one, else python3 on
# the PATH or /usr/bin/python3). Not in sanitized builds: ctypes cannot load
# an ASan-instrumented library into an uninstrumented python3.
if(NOT FLAPTRIM_SANITIZE)
  set(FLAPTRIM_PYTHON "" CACHE FILEPATH "python3 with numpy for the Python binding's tests (empty: search)")
  set(FT_PYTHON "${FLAPTRIM_PYTHON}")
  if(NOT FT_PYTHON)
    find_program(FT_PYTHON3_ON_PATH python3)
    foreach(py IN ITEMS ${FT_PYTHON3_ON_PATH} /usr/bin/python3)
      if(NOT FT_PYTHON AND EXISTS "${py}")
        execute_process(COMMAND "${py}" -c "import numpy" RESULT_VARIABLE ft_py_rc OUTPUT_QUIET ERROR_QUIET)
        if(ft_py_rc EQUAL 0)
          set(FT_PYTHON "${py}")
        endif()
      endif()
    endforeach()
  endif()
  if(FT_PYTHON)
    add_test(NAME python_flaptrim COMMAND ${FT_PYTHON} -m unittest discover -v
      -s ${PROJECT_SOURCE_DIR}/python/tests -t ${PROJECT_SOURCE_DIR}/python/tests)
    set_tests_properties(python_flaptrim PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_SOURCE_DIR}/python;PYTHONDONTWRITEBYTECODE=1;FLAPTRIM_LIBRARY=$<TARGET_FILE:flaptrim_shared>;FLAPTRIM_CLI=$<TARGET_FILE:flaptrim_cli>;FLAPTRIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};FLAPTRIM_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/python"
      TIMEOUT 300)
    # the installed package beside the installed library, found without help
    add_test(NAME python_flaptrim_install COMMAND bash ${PROJECT_SOURCE_DIR}/python/tests/check_install.sh
      ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${FT_PYTHON} ${CMAKE_CURRENT_BINARY_DIR}/python_install)
  else()
    add_test(NAME python_flaptrim COMMAND ${CMAKE_COMMAND} -E echo
      "python_flaptrim skipped: no python3 with numpy was found (Debian: python3-numpy; or -DFLAPTRIM_PYTHON=...)")
    set_tests_properties(python_flaptrim PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
  endif()
endif()
