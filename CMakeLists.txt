cmake_minimum_required(VERSION 3.25)
project(shatter VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 test-compiles a C file

# shatter: a data-oriented FEM/DEM engine. Every dependency is a Debian package found
# with find_package (or find_path/find_library for Gmsh); nothing is downloaded.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

# -ffp-contract=off: without it GCC may fuse a*b+c into an FMA on some targets and not
# others, and results would depend on the compiler's contraction choices. We want
# bitwise-reproducible results, so contraction is off everywhere.
add_compile_options(-ffp-contract=off -Wall -Wextra)

option(SHATTER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SHATTER_BUILD_BENCH "Build the Google Benchmark suite" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB 2021 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(spdlog REQUIRED)

find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(gmsh::gmsh UNKNOWN IMPORTED)
set_target_properties(gmsh::gmsh PROPERTIES IMPORTED_LOCATION "${GMSH_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${GMSH_INCLUDE_DIR}")

# gitinfo.h is regenerated on every build but rewritten only when the revision or the
# dirty flag changes, so the revision reaches /meta without needless rebuilds.
add_custom_target(gitinfo ALL
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/gitinfo.h
          -P ${CMAKE_SOURCE_DIR}/cmake/gitinfo.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/gitinfo.h)

# The layers, each its own library linked only to the one below it (README, "Layout"):
#   components/ (header-only) < engine/core/ < systems/ < engine/io/ < engine/run/ < engine/setup/ < apps/
# tools/check_layers.py runs on every build (target `layers`) and fails it on an include that
# reaches upward; a call that reaches upward fails the link, as the libraries come in order.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_custom_target(layers ALL
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tools/check_layers.py ${CMAKE_SOURCE_DIR}
  COMMENT "Checking that includes go only downward through the layers")

add_library(shatter_core STATIC
  engine/core/errors.cpp
  engine/core/timestep.cpp
  engine/core/subcycling.cpp
  engine/core/assembled_step.cpp
  engine/core/memory_use.cpp
  engine/core/state_columns.cpp
)
add_dependencies(shatter_core layers gitinfo)
target_include_directories(shatter_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(shatter_core PUBLIC SHATTER_VERSION="${PROJECT_VERSION}"
                           SHATTER_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(shatter_core PUBLIC Eigen3::Eigen TBB::tbb)

add_library(shatter_systems STATIC
  systems/joint_law/discrete_crack.cpp
  systems/joint_law/xu_needleman.cpp
  systems/fracture_update/fracture_update.cpp
  systems/contact_broadphase/nbs.cpp
  systems/contact_force/potential.cpp
  systems/internal_force/elastic.cpp
  systems/internal_force/mooney_rivlin.cpp
  systems/internal_force/viscous_midpoint.cpp
  systems/gather/gather.cpp
  systems/integrator/central_difference.cpp
  systems/supports/supports.cpp
  systems/sensors/sensors.cpp
  systems/energy/energy.cpp
  systems/probe_peak/probe_peak.cpp
  systems/lanes/kernels.cpp
  systems/lanes/kernels_w2.cpp
)
# The 4- and 8-lane kernels: only these files are compiled for AVX2 and AVX-512 (which
# brings FMA instructions; -ffp-contract=off still keeps a*b+c unfused, and nothing there
# calls fma); systems/lanes/kernels.cpp calls them only on a CPU that has the instructions.
# (-Wno-maybe-uninitialized: GCC 12's own intrinsic headers trip it with their
# _mm256/_mm512_undefined_pd.)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(shatter_systems PRIVATE systems/lanes/kernels_w4.cpp systems/lanes/kernels_w8.cpp)
  set_source_files_properties(systems/lanes/kernels_w4.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-Wno-maybe-uninitialized")
  set_source_files_properties(systems/lanes/kernels_w8.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512dq;-Wno-maybe-uninitialized")
  set_source_files_properties(systems/lanes/kernels.cpp PROPERTIES COMPILE_DEFINITIONS SHATTER_WIDE_LANES)
endif()
target_link_libraries(shatter_systems PUBLIC shatter_core)

add_library(shatter_io STATIC engine/io/hdf5_file.cpp engine/io/output.cpp engine/io/checkpoint.cpp)
target_link_libraries(shatter_io PUBLIC shatter_systems HDF5::HDF5 spdlog::spdlog)

add_library(shatter_run STATIC engine/run/schedule.cpp engine/run/clock.cpp engine/run/simulation.cpp
            engine/run/progress.cpp)
target_link_libraries(shatter_run PUBLIC shatter_io)

add_library(shatter_setup STATIC
  engine/setup/scene.cpp
  engine/setup/scene_override.cpp
  engine/setup/scene_keys.cpp
  engine/setup/mesher.cpp
  engine/setup/builder.cpp
  engine/setup/mass_scaling.cpp
  engine/setup/reorder.cpp
  engine/setup/prestress.cpp
  engine/setup/strength.cpp
  engine/setup/mesh_jitter.cpp
  engine/setup/mesh_delaunay.cpp
  engine/setup/static_equilibrium.cpp
  engine/setup/continuation.cpp
)
target_link_libraries(shatter_setup PUBLIC shatter_run tomlplusplus::tomlplusplus gmsh::gmsh)

add_library(shatter_app STATIC apps/common/run_scene.cpp apps/common/result_summary.cpp apps/common/ensemble.cpp
            apps/common/ensemble_summary.cpp apps/common/ensemble_slurm.cpp apps/lg-impact/analysis.cpp
            apps/lg-impact/ensemble.cpp)
target_link_libraries(shatter_app PUBLIC shatter_setup)

add_executable(shatter apps/shatter/main.cpp)
target_link_libraries(shatter PRIVATE shatter_app CLI11::CLI11)

add_executable(lg-impact apps/lg-impact/main.cpp)
target_link_libraries(lg-impact PRIVATE shatter_app CLI11::CLI11)
target_compile_definitions(lg-impact PRIVATE SHATTER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(accuracy-cost apps/accuracy-cost/main.cpp)
target_link_libraries(accuracy-cost PRIVATE shatter_app CLI11::CLI11)
target_compile_definitions(accuracy-cost PRIVATE SHATTER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

if(SHATTER_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(shatter_tests
    tests/builders.cpp
    tests/temp_cleanup.cpp
    tests/elastic_test.cpp
    tests/vibration_test.cpp
    tests/wave_test.cpp
    tests/timestep_test.cpp
    tests/assembled_step_test.cpp
    tests/subcycling_test.cpp
    tests/viscous_midpoint_test.cpp
    tests/accuracy_floor_test.cpp
    tests/clock_test.cpp
    tests/determinism_test.cpp
    tests/scene_test.cpp
    tests/mesher_test.cpp
    tests/output_test.cpp
    tests/discrete_crack_test.cpp
    tests/fracture_test.cpp
    tests/mooney_rivlin_test.cpp
    tests/contact_test.cpp
    tests/xu_needleman_test.cpp
    tests/checkpoint_test.cpp
    tests/lg_beam_test.cpp
    tests/lg_analysis_test.cpp
    tests/schedule_test.cpp
    tests/prestress_test.cpp
    tests/static_equilibrium_test.cpp
    tests/mass_scaling_test.cpp
    tests/hard_cases_test.cpp
    tests/memory_use_test.cpp
    tests/layers_test.cpp
    tests/reference_test.cpp
    tests/nbs_test.cpp
    tests/gather_test.cpp
    tests/central_difference_test.cpp
    tests/supports_test.cpp
    tests/strength_test.cpp
    tests/ensemble_test.cpp
    tests/mesh_jitter_test.cpp
    tests/flawless_interior_test.cpp
    tests/time_stop_test.cpp
    tests/mesh_delaunay_test.cpp
    tests/sensors_test.cpp
    tests/probe_peak_test.cpp
    tests/energy_test.cpp
    tests/golden_test.cpp
  )
  target_link_libraries(shatter_tests PRIVATE shatter_app GTest::gtest_main)
  target_compile_definitions(shatter_tests PRIVATE SHATTER_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             SHATTER_BINARY="$<TARGET_FILE:shatter>" LG_IMPACT_BINARY="$<TARGET_FILE:lg-impact>")
  add_dependencies(shatter_tests shatter lg-impact)
  gtest_discover_tests(shatter_tests DISCOVERY_TIMEOUT 60)
  # ParaView's own reader on a short beam result (Debian's paraview under xvfb-run).
  add_test(NAME ParaView.OpensTheBeamResultAndRenders
           COMMAND ${CMAKE_SOURCE_DIR}/tools/paraview-check.sh ${CMAKE_BINARY_DIR}/paraview-check)
  set_tests_properties(ParaView.OpensTheBeamResultAndRenders PROPERTIES
                       ENVIRONMENT "SHATTER_BINARY=$<TARGET_FILE:shatter>" TIMEOUT 300)
  # The report tools' decisions against hand values: the accuracy page (tools/accuracy_page.py)
  # the crack along the top ply's face (tools/crack_zones.py) and the ensembles page's kept sections
  # (tools/lg_ensembles.py), the band's measures (tools/band_mode.py), the convergence report's
  # comparisons (tools/convergence_report.py), the contact pairs' counts (tools/contact_pairs.py)
  # where the plies first break (tools/core_initiation.py) and the store of long runs' small files
  # (tools/run_store.py), the contact past 5 ms (tools/past_5ms.py), the beam's scenes as the
  # generator writes them (tools/lg_beam_scenes.py), and the raw peak's sampling (tools/peak_sampling.py).
  foreach(tool_test AccuracyPage:accuracy_page CrackZonesBand:crack_zones EnsemblesPageKeepsSections:lg_ensembles BandMode:band_mode
                    ConvergenceReport:convergence_report ContactPairs:contact_pairs CoreInitiation:core_initiation
                    RunStore:run_store ContactPast5ms:past_5ms BeamScenes:lg_beam_scenes
                    PeakSampling:peak_sampling)
    string(REPLACE ":" ";" parts ${tool_test})
    list(GET parts 0 name)
    list(GET parts 1 file)
    add_test(NAME Tools.${name}AgainstHandValues
             COMMAND /usr/bin/python3 -m unittest -v tests/tools/${file}_test.py
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(Tools.${name}AgainstHandValues PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_SOURCE_DIR}/tools")
  endforeach()
  # A real one-node Slurm cluster (munged, slurmctld, slurmd) running `shatter ensemble --slurm`.
  add_test(NAME Slurm.EnsembleThroughAJobArrayAndAGatherJob
           COMMAND ${CMAKE_SOURCE_DIR}/tools/slurm-check.sh ${CMAKE_BINARY_DIR}/slurm-check)
  set_tests_properties(Slurm.EnsembleThroughAJobArrayAndAGatherJob PROPERTIES
                       ENVIRONMENT "SHATTER_BINARY=$<TARGET_FILE:shatter>" TIMEOUT 300 RUN_SERIAL TRUE)
endif()

if(SHATTER_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(shatter_bench bench/elastic_bench.cpp bench/systems_bench.cpp bench/step_bench.cpp
                 bench/discrete_crack_bench.cpp bench/mooney_rivlin_bench.cpp bench/contact_bench.cpp
                 bench/xu_needleman_bench.cpp bench/scaling_bench.cpp bench/static_bench.cpp
                 bench/mass_scaling_bench.cpp bench/machine_bench.cpp bench/assembled_step_bench.cpp
                 bench/gather_bench.cpp
                 tests/builders.cpp)
  target_link_libraries(shatter_bench PRIVATE shatter_setup benchmark::benchmark_main)
  target_compile_definitions(shatter_bench PRIVATE SHATTER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()

add_executable(pvb-uniaxial apps/pvb-uniaxial/main.cpp)
target_link_libraries(pvb-uniaxial PRIVATE shatter_setup CLI11::CLI11)

# Sanitizers for the whole build: -DSHATTER_SANITIZE=address (AddressSanitizer with UBSan)
# or -DSHATTER_SANITIZE=thread (ThreadSanitizer). The test suite passes under both.
set(SHATTER_SANITIZE "" CACHE STRING "address | thread | empty")
if(SHATTER_SANITIZE STREQUAL "address")
  foreach(t shatter_core shatter_systems shatter_io shatter_run shatter_setup shatter_app shatter lg-impact pvb-uniaxial)
    target_compile_options(${t} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${t} PUBLIC -fsanitize=address,undefined)
  endforeach()
elseif(SHATTER_SANITIZE STREQUAL "thread")
  foreach(t shatter_core shatter_systems shatter_io shatter_run shatter_setup shatter_app shatter lg-impact pvb-uniaxial)
    target_compile_options(${t} PUBLIC -fsanitize=thread -fno-omit-frame-pointer)
    target_link_options(${t} PUBLIC -fsanitize=thread)
  endforeach()
endif()

# libFuzzer target over the scene parser (clang++ only): -DSHATTER_FUZZ=ON.
option(SHATTER_FUZZ "Build the libFuzzer target scene_fuzz (needs clang++)" OFF)
if(SHATTER_FUZZ)
  add_executable(scene_fuzz tests/fuzz/scene_fuzz.cpp engine/setup/scene.cpp engine/setup/scene_override.cpp
                 engine/setup/scene_keys.cpp engine/core/errors.cpp)
  target_include_directories(scene_fuzz PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(scene_fuzz PRIVATE tomlplusplus::tomlplusplus)
  target_compile_options(scene_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(scene_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
