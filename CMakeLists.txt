cmake_minimum_required(VERSION 3.16)
project(ropecage VERSION 0.1.0 LANGUAGES CXX)

# ropecage: rope caging and grasping (Kwok et al., ICRA 2016). See ../shared/DESIGN.md.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROPECAGE_BUILD_TESTS "Build the gtest binaries" ON)
option(ROPECAGE_BUILD_BENCHMARKS "Build the Google Benchmark binaries" ON)
option(ROPECAGE_BUILD_LCM "Build the LCM message types, transport and pipeline stages" ON)
option(ROPECAGE_FUZZ "Build the libFuzzer harnesses of fuzz/ (needs clang: CXX=clang++)" OFF)
# Test hooks (fault injection through the environment, e.g. ROPECAGE_FAULT_HOLD_SEQ in
# the stage loop) are compiled only with this option: OFF by default, so no build
# that is shipped or installed carries them; scripts/test.sh turns it on for CI.
option(ROPECAGE_TEST_HOOKS "Compile the fault-injection hooks the crash tests use (tests/two_hosts.sh); never in a shipped build" OFF)
if(ROPECAGE_TEST_HOOKS)
  message(STATUS "ropecage: test hooks compiled in (ROPECAGE_TEST_HOOKS=ON): not for a shipped build")
endif()
option(ROPECAGE_SANITIZE "Build with ASan + UBSan (-O1 -g); the CGAL-heavy translation units stay uninstrumented" OFF)

# Sanitizers (ROPECAGE_SANITIZE) and coverage for libFuzzer (ROPECAGE_FUZZ):
# every translation unit of the project except the CGAL-heavy ones listed in
# ROPECAGE_UNINSTRUMENTED (template-heavy, no input parsing: under ASan
# repair.cpp alone compiled for more than 11 minutes), see FUZZING.md.
set(ROPECAGE_UNINSTRUMENTED modules/core/src/repair.cpp modules/reconstruct/src/cgal_ops.cpp
    modules/sensing/src/raycast.cpp)
if(ROPECAGE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ROPECAGE_FUZZ needs clang: configure with CC=clang CXX=clang++ (scripts/fuzz.sh does)")
endif()
if(ROPECAGE_SANITIZE OR ROPECAGE_FUZZ)
  set(_rc_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  if(ROPECAGE_FUZZ)
    list(APPEND _rc_san -fsanitize=fuzzer-no-link)
  endif()
  # GCC leaves float-cast-overflow out of "undefined" (clang has it in): a
  # double no integer holds, cast, is how a PLY length of 1e30 got past the
  # GCC sanitizer run and was found by clang's fuzzing in CI (FUZZING.md, 8).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND _rc_san -fsanitize=float-cast-overflow -fno-sanitize-recover=float-cast-overflow)
  endif()
  # Under ASan, Eigen's Memory.h turns EIGEN_MALLOC_ALREADY_ALIGNED off and
  # uses its "handmade" aligned malloc, while the prebuilt PCL (not
  # instrumented) uses plain malloc: a pcl::PointCloud allocated on one side
  # and freed on the other was reported as a heap-buffer-overflow / bad free
  # (test_pipeline's reconstruction tests). The prebuilt libraries already
  # rely on the sanitizer's malloc being 16-byte aligned, so say so everywhere.
  # Verified by the full instrumented run of 2026-12-20 (FUZZING.md): the
  # heap-buffer-overflow / bad free are gone.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  # That run then showed the second half of the same split: Debian's PCL and
  # Open3D are built as C++14, where PCL_MAKE_ALIGNED_OPERATOR_NEW gives
  # pcl::PointCloud an operator new/delete (Eigen's aligned malloc/free); in
  # our C++17 code Eigen leaves those out (EIGEN_HAS_CXX17_OVERALIGN), so a
  # cloud made with `new` here and deleted inside PCL was reported as
  # alloc-dealloc-mismatch (operator new vs free) in every pcl_poisson run
  # (13 test_reconstruct tests, ReconstructStage, rc-plan on views). Harmless
  # with glibc (operator new is malloc), so the Release build is unchanged;
  # under the sanitizers, use the class allocators the prebuilt libraries use.
  add_compile_definitions(EIGEN_HAS_CXX17_OVERALIGN=0)
  add_compile_options(${_rc_san} -O1 -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

if(ROPECAGE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(ROPECAGE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  find_package(GTest REQUIRED)  # ropecage::testing (simulated scenes) links it; bench_reconstruct uses those scenes
endif()

set(ROPECAGE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/datasets")

# Shared libraries and plugins (docs/plugins.md). Every ropecage_<module> is a
# shared library in build/lib/; the back-end plugins are MODULE libraries in
# build/lib/ropecage/plugins/, found by the loader relative to
# libropecage_core.so (in the build tree and after install alike).
# Executables stay where they were (build/pipeline/rc-plan, ...): in the build
# tree they find the libraries by their absolute build RPATH, installed ones by
# $ORIGIN/../lib.
include(GNUInstallDirs)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(ROPECAGE_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/ropecage/plugins)
set(ROPECAGE_INSTALL_PLUGINDIR ${CMAKE_INSTALL_LIBDIR}/ropecage/plugins)
set(ROPECAGE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/ropecage)
file(RELATIVE_PATH _rc_bin_to_lib ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${_rc_bin_to_lib}")  # executables; libraries and plugins set their own
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ropecageModule)

if(ROPECAGE_BUILD_LCM)
  add_subdirectory(lcm_types)
endif()
add_subdirectory(modules/core)
if(ROPECAGE_BUILD_TESTS OR ROPECAGE_BUILD_BENCHMARKS)
  add_subdirectory(tests/support)  # ropecage::testing, used by the module tests and bench_reconstruct
endif()
add_subdirectory(modules/sensing)
add_subdirectory(modules/reconstruct)
add_subdirectory(modules/topology)
add_subdirectory(modules/rings)
add_subdirectory(modules/grasp)
add_subdirectory(modules/plan)
if(ROPECAGE_BUILD_LCM)
  add_subdirectory(modules/transport)
  add_subdirectory(datasets/tools)  # rc-dataset: makes the bundled datasets
endif()
# Result pages (HTML with three.js) and their PNGs by headless Chromium.
add_subdirectory(modules/report)
add_subdirectory(pipeline)
if(ROPECAGE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ROPECAGE_BUILD_TESTS OR ROPECAGE_FUZZ)
  add_subdirectory(fuzz)  # replayed regression corpus (ctest -L fuzz); libFuzzer binaries with ROPECAGE_FUZZ
endif()
if(ROPECAGE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(ROPECAGE_BUILD_TESTS)
  add_subdirectory(tests/sdk)  # the out-of-tree plugin of examples/plugin built against a staged install (ctest -R sdk)
endif()

# GCC 12's -fsanitize=vptr miscompiles the pointer-to-member call in liblcm's
# header (lcm-cpp-impl.hpp:108, LCMMHUntypedSubscription::cb_func): it checks
# a wrong address, reports "does not point to an object of type
# LCMMHUntypedSubscription" and then calls the handler on a null object, so
# every instrumented LCM stage died on its first message. Reproduced with a
# 20-line program (GCC -fsanitize=undefined fails at -O0 and -O1; clang's
# vptr check and GCC without vptr pass). transport.cpp is the only file that
# subscribes; it keeps every other check.
set(ROPECAGE_NO_VPTR_CHECK modules/transport/src/transport.cpp)
if((ROPECAGE_SANITIZE OR ROPECAGE_FUZZ) AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  foreach(_src ${ROPECAGE_NO_VPTR_CHECK})
    get_filename_component(_dir ${_src} DIRECTORY)
    get_filename_component(_dir ${_dir} DIRECTORY)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/${_src} DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}
                                PROPERTIES COMPILE_OPTIONS "-fno-sanitize=vptr")
  endforeach()
endif()
if(ROPECAGE_SANITIZE OR ROPECAGE_FUZZ)
  foreach(_src ${ROPECAGE_UNINSTRUMENTED})
    get_filename_component(_dir ${_src} DIRECTORY)
    get_filename_component(_dir ${_dir} DIRECTORY)  # the module directory that adds the target
    set_source_files_properties(${PROJECT_SOURCE_DIR}/${_src} DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}
                                PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all;-O2")
  endforeach()
endif()
ropecage_executables_need_plugins(${PROJECT_SOURCE_DIR})
include(ropecageInstall)
