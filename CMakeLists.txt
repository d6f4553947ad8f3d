# SPDX-License-Identifier: BSD-3-Clause
# Build of the delayswarm library, command line, tests, examples and benchmarks.
cmake_minimum_required(VERSION 3.18)
project(delayswarm VERSION 0.1.0 LANGUAGES C
        DESCRIPTION "Swarms of self-propelled agents with randomly distributed communication delays")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DS_WERROR "Treat warnings as errors" ON)

find_package(PkgConfig REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS C)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(CERF REQUIRED IMPORTED_TARGET libcerf)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
find_path(RANDOM123_INCLUDE Random123/philox.h REQUIRED)

# Bit-reproducibility: no contraction of a*b+c into FMA (whose rounding differs), no fast-math.
# The ISA baseline stays generic x86-64 so a binary gives the same bits on every machine.
set(DS_WARN -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes
            -Wno-unknown-pragmas)
if(DS_WERROR)
  list(APPEND DS_WARN -Werror)
endif()
set(DS_FP -ffp-contract=off -fno-fast-math -fno-math-errno)
add_compile_options(${DS_WARN} ${DS_FP})
if(DS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_definitions(_POSIX_C_SOURCE=200809L DS_VERSION_STRING="${PROJECT_VERSION}")

# The library, one object library per layer (docs/architecture.md). Each layer sees only its own
# headers, those of the layers below it and its own dependencies, so the build enforces the
# layering: the model compiles without the HDF5, PLplot or LAPACK headers on its include path.
#   model    params, delay laws, RNG, the swarm, the pair-sum kernels     (libcerf, Random123)
#   analysis Laplace transform, Hopf/pitchfork curves, stability, mean field (+ LAPACKE)
#   io       H5MD, checkpoints, results files, CSV                       (+ HDF5)
#   ensemble sweeps, continuation, parameter grids: many runs of the layers below
#   figures  PLplot figures and movie frames, a sweep's figures from its data (+ PLplot)
set(DS_LAYERS model analysis io ensemble figures)
set(DS_DEPS_model PkgConfig::CERF OpenMP::OpenMP_C m)
set(DS_DEPS_analysis PkgConfig::CERF PkgConfig::LAPACKE m)
set(DS_DEPS_io PkgConfig::HDF5 m)
set(DS_DEPS_ensemble PkgConfig::HDF5 OpenMP::OpenMP_C m)
set(DS_DEPS_figures PkgConfig::PLPLOT m)
set(DS_BELOW_model "")
set(DS_BELOW_analysis model)
set(DS_BELOW_io model analysis)
set(DS_BELOW_ensemble model analysis io)
set(DS_BELOW_figures model analysis io ensemble)
set(DS_LAYER_OBJECTS "")
set(DS_SRC_DIRS "")
foreach(layer ${DS_LAYERS})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${layer}/*.c)
  if(NOT srcs)
    continue() # a layer whose folder has no sources yet
  endif()
  add_library(ds_${layer} OBJECT ${srcs})
  set_target_properties(ds_${layer} PROPERTIES POSITION_INDEPENDENT_CODE ON
                        C_VISIBILITY_PRESET hidden)
  set(dirs ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src/${layer})
  foreach(below ${DS_BELOW_${layer}})
    list(APPEND dirs ${CMAKE_SOURCE_DIR}/src/${below})
  endforeach()
  target_include_directories(ds_${layer} PRIVATE ${dirs} ${RANDOM123_INCLUDE})
  # The layer's own dependencies only (include paths and flags); the libraries link them all.
  target_link_libraries(ds_${layer} PRIVATE ${DS_DEPS_${layer}})
  list(APPEND DS_LAYER_OBJECTS $<TARGET_OBJECTS:ds_${layer}>)
  list(APPEND DS_SRC_DIRS ${CMAKE_SOURCE_DIR}/src/${layer})
endforeach()
set(DS_ALL_DEPS PkgConfig::HDF5 PkgConfig::PLPLOT PkgConfig::CERF PkgConfig::LAPACKE OpenMP::OpenMP_C m)

# The shared library exports only ds_* (checked by scripts/check-exports.sh); the static one
# lets tests reach internal functions (the source folders on its include path in the build tree
# only). The public headers include none of the dependencies' headers: the shared library links
# them privately (its users need only -ldelayswarm -lm); the static one passes them on.
add_library(delayswarm SHARED ${DS_LAYER_OBJECTS})
target_include_directories(delayswarm PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>)
target_link_libraries(delayswarm PRIVATE ${DS_ALL_DEPS} PUBLIC m)
add_library(delayswarm_static STATIC ${DS_LAYER_OBJECTS})
target_include_directories(delayswarm_static PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>)
foreach(dir ${DS_SRC_DIRS} ${RANDOM123_INCLUDE})
  target_include_directories(delayswarm_static INTERFACE $<BUILD_INTERFACE:${dir}>)
endforeach()
target_link_libraries(delayswarm_static PUBLIC ${DS_ALL_DEPS})

# The command line: everything but main.c in an object library, so that C tests of the CLI
# layer (tests/test_cli_*.c) link the same code as the executable. cli/ and its sub-folders
# (paper/, movie/); their headers are included as "paper/report.h" from outside the folder.
file(GLOB_RECURSE DS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.c)
list(REMOVE_ITEM DS_CLI_SOURCES ${CMAKE_SOURCE_DIR}/cli/main.c)
# The command line is a client of the public API only: it links the shared library, whose
# exported names are the ds_* of include/ (no internal header is on its include path). The
# executable also links HDF5 for main.c's one call, H5dont_atexit.
add_library(ds_cli STATIC ${DS_CLI_SOURCES})
target_include_directories(ds_cli PUBLIC ${CMAKE_SOURCE_DIR}/cli)
target_link_libraries(ds_cli PUBLIC delayswarm)
# The viewer's page (cli/view/template.html), embedded as a C array; zlib deflates its data.
find_package(ZLIB REQUIRED)
add_custom_command(
  OUTPUT ${CMAKE_BINARY_DIR}/view_template.c
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_SOURCE_DIR}/cli/view/template.html
          -DOUT=${CMAKE_BINARY_DIR}/view_template.c -DNAME=cli_view_template
          -P ${CMAKE_SOURCE_DIR}/scripts/embed.cmake
  DEPENDS ${CMAKE_SOURCE_DIR}/cli/view/template.html ${CMAKE_SOURCE_DIR}/scripts/embed.cmake
  COMMENT "embedding the viewer's page")
target_sources(ds_cli PRIVATE ${CMAKE_BINARY_DIR}/view_template.c)
target_link_libraries(ds_cli PUBLIC ZLIB::ZLIB)
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  target_link_libraries(ds_cli PUBLIC MPI::MPI_C)
  target_compile_definitions(ds_cli PUBLIC DS_HAVE_MPI=1)
endif()
add_executable(delayswarm_cli ${CMAKE_SOURCE_DIR}/cli/main.c)
set_target_properties(delayswarm_cli PROPERTIES OUTPUT_NAME delayswarm
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(delayswarm_cli PRIVATE ds_cli PkgConfig::HDF5)

# Installation (cmake --install), pkg-config and CMake packages, the generated man page and bash
# completion (the Debian package, cpack -G DEB, at the end: cmake/package.cmake).
include(${CMAKE_SOURCE_DIR}/cmake/install.cmake)

enable_testing()
# The sanitizer builds (DS_SANITIZE, or clang's -fsanitize flags of scripts/clang-sanitize.sh)
# run every test with DS_SANITIZED=1: the slow shell tests read it and take smaller sizes (fewer
# agents, frames, a shorter --t-end) through the same code paths (docs/testing.md, "Sizes under
# the sanitizers"; scripts/coverage-compare.sh shows the line coverage of src/ does not fall).
set(DS_TEST_ENV "")
if(DS_SANITIZE OR CMAKE_C_FLAGS MATCHES "sanitize")
  set(DS_TEST_ENV ";DS_SANITIZED=1")
endif()
file(GLOB DS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(src ${DS_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_SOURCE_DIR}/tests/testutil.c)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  if(name MATCHES "^test_cli_")
    target_link_libraries(${name} PRIVATE ds_cli)
  else()
    target_link_libraries(${name} PRIVATE delayswarm_static)
  endif()
  # The source tree, for test data when a test runs outside ctest (valgrind in .ci/run).
  target_compile_definitions(${name} PRIVATE DS_TEST_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
                       "DS_CLI=${CMAKE_BINARY_DIR}/delayswarm;DS_SOURCE_DIR=${CMAKE_SOURCE_DIR}${DS_TEST_ENV}")
endforeach()
file(GLOB DS_SHELL_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.sh)
foreach(sh ${DS_SHELL_TESTS})
  get_filename_component(name ${sh} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${sh} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
                       "DS_CLI=${CMAKE_BINARY_DIR}/delayswarm;DS_SOURCE_DIR=${CMAKE_SOURCE_DIR};DS_BUILD_DIR=${CMAKE_BINARY_DIR}${DS_TEST_ENV}")
  # The report test measures the paper's time budget: it must not share the cores.
  if(name STREQUAL "report_paper")
    set_tests_properties(${name} PROPERTIES RUN_SERIAL TRUE)
  endif()
  # The notebook test skips (exit 77) in a build without the Python package (sanitizer builds).
  if(name STREQUAL "notebook" OR name STREQUAL "one_validation" OR name STREQUAL "readme_runs")
    set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endforeach()
# The hostile-user attack of issue 16 (tests/attack/cases.sh): every class of bad input keeps its
# promise (exit code, one line naming the option, nothing partial left).
add_test(NAME attack COMMAND bash ${CMAKE_SOURCE_DIR}/tests/attack/run.sh ${CMAKE_BINARY_DIR}/delayswarm
         WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
set_tests_properties(attack PROPERTIES TIMEOUT 900 ENVIRONMENT
                     "DS_CLI=${CMAKE_BINARY_DIR}/delayswarm;DS_SOURCE_DIR=${CMAKE_SOURCE_DIR}${DS_TEST_ENV}")

# Fault injection (tests/fault/, docs/testing.md "Failures of the machine"): an LD_PRELOAD shim
# that fails the k-th allocation, write, fsync, rename or close, and a driver that runs the
# commands for k = 1, 2, ... (a bounded sample in ctest). Not in sanitizer builds: ASan's runtime
# must come first in the process and owns malloc itself.
if(NOT DS_SANITIZE AND NOT DS_FUZZ AND NOT CMAKE_C_FLAGS MATCHES "sanitize")
  add_library(faultinject SHARED ${CMAKE_SOURCE_DIR}/tests/fault/faultinject.c)
  target_link_libraries(faultinject PRIVATE dl)
  # HDF5's headers only (class h5: its prototypes), never its library: dlsym(RTLD_NEXT) finds it.
  target_include_directories(faultinject PRIVATE ${HDF5_INCLUDE_DIRS})
  add_test(NAME fault_injection COMMAND bash ${CMAKE_SOURCE_DIR}/tests/fault/run.sh
           ${CMAKE_BINARY_DIR}/delayswarm ${CMAKE_BINARY_DIR}/libfaultinject.so
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(fault_injection PROPERTIES TIMEOUT 900 ENVIRONMENT
                       "DS_CLI=${CMAKE_BINARY_DIR}/delayswarm;DS_SOURCE_DIR=${CMAKE_SOURCE_DIR};DS_BUILD_DIR=${CMAKE_BINARY_DIR}${DS_TEST_ENV}")
endif()

file(GLOB DS_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/examples/*.c)
foreach(src ${DS_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE delayswarm)
endforeach()

file(GLOB DS_BENCH CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.c)
foreach(src ${DS_BENCH})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE delayswarm_static)
endforeach()
# bench_setup --mpi: the set-up inside each rank with the command line's own transport.
if(MPI_C_FOUND AND TARGET bench_setup)
  target_sources(bench_setup PRIVATE ${CMAKE_SOURCE_DIR}/cli/mpi_run.c)
  target_include_directories(bench_setup PRIVATE ${CMAKE_SOURCE_DIR}/cli)
  target_link_libraries(bench_setup PRIVATE MPI::MPI_C)
  target_compile_definitions(bench_setup PRIVATE DS_HAVE_MPI=1)
endif()
# bench_kvariants: the AVX-512F pair kernel's variants, bench/kvariants/variant.c compiled once per
# variant (kvariants.h lists them: id, DS__SIMD_NODES, DS__SIMD_ROW2, 512-bit vectors).
if(TARGET bench_kvariants)
  foreach(kv "0;0;0;1" "1;1;0;1" "2;2;0;1" "3;3;0;1" "4;4;0;1" "5;1;1;1" "6;2;1;1" "7;3;1;1"
             "8;4;1;1" "9;0;1;0")
    list(GET kv 0 kid)
    list(GET kv 1 knodes)
    list(GET kv 2 krow2)
    list(GET kv 3 kw512)
    add_library(kvariant_${kid} OBJECT ${CMAKE_SOURCE_DIR}/bench/kvariants/variant.c)
    target_compile_definitions(kvariant_${kid} PRIVATE DS__KVAR=${kid} DS__SIMD_NODES=${knodes}
                                                       DS__SIMD_ROW2=${krow2} DS__KVAR_W512=${kw512})
    target_link_libraries(kvariant_${kid} PRIVATE delayswarm_static)
    target_sources(bench_kvariants PRIVATE $<TARGET_OBJECTS:kvariant_${kid}>)
  endforeach()
endif()

# bench_kfloat: the float variant of the long-pair kernel (bench/kfloat/kfloat.c, issue 29 item 2);
# kfloat_check runs its sums' check only (small N, under a second).
if(TARGET bench_kfloat)
  target_sources(bench_kfloat PRIVATE ${CMAKE_SOURCE_DIR}/bench/kfloat/kfloat.c)
  add_test(NAME kfloat_check COMMAND bench_kfloat --check 2 3 17 50 129 150)
  set_tests_properties(kfloat_check PROPERTIES SKIP_RETURN_CODE 77)
endif()

# --- the figure tests' extras
# The figure tests decode the PNGs they write; libpng is a test-only dependency, optional so that
# a machine without it still configures (those tests then fail their decoding cases, saying why).
pkg_check_modules(PNG IMPORTED_TARGET libpng)
foreach(t test_plot test_movie test_figures_analysis test_figures_curves test_figures_layout)
  if(TARGET ${t} AND PNG_FOUND)
    target_link_libraries(${t} PRIVATE PkgConfig::PNG)
    target_compile_definitions(${t} PRIVATE DS_TEST_HAVE_PNG=1)
  endif()
endforeach()

# --- fuzzing (docs/testing.md, scripts/fuzz.sh): libFuzzer harnesses of the readers, clang only.
# The library and the CLI code get coverage instrumentation (fuzzer-no-link) and the sanitizers;
# each fuzz/*.c becomes an executable with libFuzzer's main.
option(DS_FUZZ "Build the libFuzzer harnesses in fuzz/ (needs clang)" OFF)
if(DS_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DS_FUZZ needs clang: CC=clang cmake -DDS_FUZZ=ON ...")
  endif()
  set(DS_FUZZ_SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  foreach(t ds_model ds_analysis ds_io ds_figures ds_ensemble ds_cli)
    if(TARGET ${t})
      target_compile_options(${t} PRIVATE -fsanitize=fuzzer-no-link ${DS_FUZZ_SAN})
    endif()
  endforeach()
  # Everything else that links the instrumented code (CLI, tests, examples, the shared library)
  # needs the sanitizer runtimes, which also hold no-op coverage callbacks.
  get_property(DS_TARGETS DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${DS_TARGETS})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE" OR type STREQUAL "SHARED_LIBRARY")
      target_link_options(${t} PRIVATE -fsanitize=address,undefined)
    endif()
  endforeach()
  file(GLOB DS_FUZZERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/*.c)
  foreach(src ${DS_FUZZERS})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${DS_FUZZ_SAN})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    if(name STREQUAL "fuzz_options")
      target_link_libraries(${name} PRIVATE ds_cli) # the option parser of the CLI layer
    else()
      target_link_libraries(${name} PRIVATE delayswarm_static)
    endif()
  endforeach()
endif()

# --- the Python package (python/CMakeLists.txt, docs/python.md): delayswarm._core over the
# shared library and its pytest suite; -DDS_PYTHON=OFF to skip it.
add_subdirectory(python)
# --- end of the Python package

# The Debian package (cpack -G DEB), after the Python package: its Depends names the interpreter
# and NumPy the extension is built for (DS_PYTHON_DEB_DEPENDS).
include(${CMAKE_SOURCE_DIR}/cmake/package.cmake)

# --- the documentation site (docs/site.md): `cmake --build build --target docs-site` writes
# build/docs-site/html with Debian's Sphinx, MyST, Breathe and Doxygen (docs/site/build.py); it
# documents the built command and Python package, so it exists where the build has the latter.
if(TARGET delayswarm_python)
  set(DS_SITE_PYTHON /usr/bin/python3)
  if(NOT EXISTS ${DS_SITE_PYTHON})
    find_program(DS_SITE_PYTHON python3 REQUIRED)
  endif()
  add_custom_target(docs-site
    COMMAND ${DS_SITE_PYTHON} ${CMAKE_SOURCE_DIR}/docs/site/build.py --source ${CMAKE_SOURCE_DIR}
            --build ${CMAKE_BINARY_DIR}
    COMMENT "Building the documentation site (build/docs-site/html)" VERBATIM)
  add_dependencies(docs-site delayswarm_cli delayswarm_python)
endif()
# tests/pip_install.sh and tests/docs_site.sh skip (77) in sanitizer builds, like the notebook.
set_tests_properties(pip_install docs_site PROPERTIES SKIP_RETURN_CODE 77)
