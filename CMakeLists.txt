cmake_minimum_required(VERSION 3.18)
project(flaptrim VERSION 0.1.0 DESCRIPTION "Trim and performance of flapping-wing micro air vehicles" LANGUAGES C)

set(CMAKE_C_STANDARD 17)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 by default: CMake's own Release default (-O3) is replaced, a value the
# user gave (-DCMAKE_C_FLAGS_RELEASE=..., or an edited cache) is kept.
if(CMAKE_C_FLAGS_RELEASE STREQUAL "-O3 -DNDEBUG")
  set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags of Release builds" FORCE)
endif()

option(FLAPTRIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FLAPTRIM_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
option(FLAPTRIM_BUILD_TESTS "Build the test suite" ON)
option(FLAPTRIM_BUILD_BENCH "Build the benchmarks" ON)
option(FLAPTRIM_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)

# POSIX.1-2008 + XSI: M_PI, mkdir, fsync, getpid under strict C17.
add_compile_definitions(_XOPEN_SOURCE=700)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GSL REQUIRED IMPORTED_TARGET gsl)
pkg_check_modules(INIH REQUIRED IMPORTED_TARGET inih)
pkg_check_modules(CJSON REQUIRED IMPORTED_TARGET libcjson)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)

set(FLAPTRIM_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wformat=2 -Wvla -Wno-unused-parameter)
if(FLAPTRIM_NATIVE)
  add_compile_options(-march=native)
endif()
if(FLAPTRIM_SANITIZE)
  # -O1 in the Debug build (the sanitizers' own advice for usable speed): the
  # sanitized suite ran in 251 s instead of 456 s at -O0 on 2 cores
  # (docs/reliability.md); a sanitized Release build keeps its -O2.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g
                      $<$<CONFIG:Debug>:-O1>)
  add_link_options(-fsanitize=address,undefined)
endif()
# The fuzz build instruments everything for libFuzzer, ASan and UBSan
# (tests/fuzz, docs/reliability.md).
if(FLAPTRIM_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLAPTRIM_FUZZ needs clang: CC=clang cmake -DFLAPTRIM_FUZZ=ON ...")
  endif()
  # instrumented loops cannot honour the vectorisation pragmas: not an error here
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g -Wno-pass-failed)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
# examples/external: the external-solver example program (docs/coupling.md)
add_subdirectory(examples/external)
if(FLAPTRIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FLAPTRIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FLAPTRIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

install(DIRECTORY include/flaptrim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/flaptrim.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_file(cmake/flaptrim.pc.in ${CMAKE_CURRENT_BINARY_DIR}/flaptrim.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flaptrim.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/flaptrim/examples)
