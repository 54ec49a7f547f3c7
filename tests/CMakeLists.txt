find_package(GTest REQUIRED)
include(GoogleTest)

# Labels: every test has one.
#   fast        seconds each; `ctest --preset fast` runs them all in under 3 minutes on 2 cores
#   scenario    runs of the shipped scenarios or of their shortened versions (tens of seconds to minutes)
#   lammps      sempp-lammps against the native engine, its examples
#   validation  statistical physics checks (minutes; `ctest --preset validation`)
#   soak        the half-hour kill-and-resume test (`ctest --preset soak`)
# The default suite (`ctest --preset release`, the README's and CI's) runs fast, scenario and lammps.

# A GoogleTest executable's tests, discovered by ctest: those of the gtest filter SCENARIO get the
# label scenario, those of VALIDATION the label validation, the others fast. Passive OpenMP waits:
# ctest runs two tests at once on two cores, and spinning threads of one would starve the other.
function(sempp_discover name)
  cmake_parse_arguments(ARG "" "SCENARIO;VALIDATION" "" ${ARGN})
  set(others "")
  foreach(label SCENARIO VALIDATION)
    if(ARG_${label})
      string(TOLOWER ${label} lower)
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${ARG_${label}}"
                           PROPERTIES LABELS ${lower} ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
      list(APPEND others ${ARG_${label}})
    endif()
  endforeach()
  list(JOIN others ":" others)
  set(fast_filter "*")
  if(others)
    set(fast_filter "-${others}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${fast_filter}"
                       PROPERTIES LABELS fast ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
endfunction()

# Unit and regression tests: one executable per folder; its tests labelled by sempp_discover.
function(sempp_test name)
  cmake_parse_arguments(ARG "" "SCENARIO;VALIDATION" "" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE sempp GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SEMPP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/potentials")
  sempp_discover(${name} SCENARIO "${ARG_SCENARIO}" VALIDATION "${ARG_VALIDATION}")
endfunction()

sempp_test(test_potentials potentials/test_force_laws.cpp)

find_program(DEBIAN_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME reference_tables_are_fresh
         COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/reference_forces.py --check
                 ${CMAKE_CURRENT_SOURCE_DIR}/potentials)
set_tests_properties(reference_tables_are_fresh PROPERTIES LABELS fast)
# No clone of >= 50 tokens in the production code (a rule copied between executors fails here).
add_test(NAME duplicates COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check-duplicates)
set_tests_properties(duplicates PROPERTIES LABELS fast)
# Includes follow the layers of docs/architecture.md, and that line is the tree's.
add_test(NAME layers COMMAND ${DEBIAN_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check-layers)
set_tests_properties(layers PROPERTIES LABELS fast)
sempp_test(test_neighbors neighbors/test_neighbor_lists.cpp)
sempp_test(test_engine unit/test_engine.cpp)
sempp_test(test_relaxation unit/test_relaxation.cpp)

# Physical validation runs: minutes, statistical; `ctest --preset validation`.
add_executable(test_validation validation/test_validation.cpp)
target_link_libraries(test_validation PRIVATE sempp GTest::gtest_main)
gtest_discover_tests(test_validation DISCOVERY_TIMEOUT 60 PROPERTIES LABELS validation ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
# The experiments' numbers pinned within 4 standard errors of their seed spread (pins.toml; about
# 9 minutes on 2 cores, its ensembles run two at a time).
add_test(NAME validation_pins COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/validation/pins.py
                                      $<TARGET_FILE:sempp_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(validation_pins PROPERTIES LABELS validation PROCESSORS 2 TIMEOUT 3600
                                                ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)

add_test(NAME cli_physics COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli_physics.py
                                  $<TARGET_FILE:sempp_cli> ${CMAKE_CURRENT_SOURCE_DIR}/potentials)
set_tests_properties(cli_physics PROPERTIES LABELS fast)

# `sempp run` end to end: outputs, VTK frames, resume after SIGKILL, full disk, bad input, docs.
# Time limits of the end-to-end tests, set for a Release build: under the sanitizers (-O1, ASan
# and UBSan) the same runs take 30-40 times longer.
if(SEMPP_SANITIZE)
  set(SEMPP_SLOWDOWN 40)
else()
  set(SEMPP_SLOWDOWN 1)
endif()
math(EXPR SEMPP_TIMEOUT_300 "300 * ${SEMPP_SLOWDOWN}")
math(EXPR SEMPP_TIMEOUT_600 "600 * ${SEMPP_SLOWDOWN}")
add_test(NAME scenario_runs COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scenario/test_run.py
                                    $<TARGET_FILE:sempp_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(scenario_runs PROPERTIES LABELS fast ENVIRONMENT OMP_WAIT_POLICY=PASSIVE TIMEOUT ${SEMPP_TIMEOUT_600})
sempp_test(test_ensemble unit/test_ensemble.cpp)
target_link_libraries(test_ensemble PRIVATE sempp_io)
# `sempp ensemble` end to end: seeds, variations, summary statistics, resume, failed runs, bad input.
add_test(NAME cli_ensemble COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_ensemble.py
                                   $<TARGET_FILE:sempp_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_ensemble PROPERTIES LABELS fast ENVIRONMENT OMP_WAIT_POLICY=PASSIVE TIMEOUT ${SEMPP_TIMEOUT_300})
sempp_test(test_anatomy unit/test_anatomy.cpp)
sempp_test(test_render unit/test_render.cpp)
target_link_libraries(test_render PRIVATE sempp_viz PkgConfig::CAIRO)
sempp_test(test_view unit/test_view.cpp)
target_link_libraries(test_view PRIVATE sempp_viz)

# Figure scripts and plots: PNGs plus the plotted series, compared with the runs' own output.
add_test(NAME figures COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/figures/test_figures.py
                              $<TARGET_FILE:sempp_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(figures PROPERTIES LABELS fast ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
# `sempp view`: the page of a short 3D run in headless Chromium, screenshots checked pixel by pixel
# (fails without chromium unless SEMPP_SKIP_BROWSER_TESTS=1).
add_test(NAME view_browser COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/figures/test_view.py
                                   $<TARGET_FILE:sempp_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(view_browser PROPERTIES LABELS fast ENVIRONMENT OMP_WAIT_POLICY=PASSIVE TIMEOUT 300)
# Remodeling: selection rules, events, and the migration and circling scenarios run in full (~2 min).
sempp_test(test_remodeling unit/test_remodeling.cpp SCENARIO "Migration.*:Circling.*")
target_link_libraries(test_remodeling PRIVATE sempp_io)
target_compile_definitions(test_remodeling PRIVATE SEMPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Cell cycle: the cycle as data, divisions, colonies against a branching process.
# ColonySize.* (four seeded colony runs, a statistical acceptance check) runs with the validation label.
sempp_test(test_cell_cycle unit/test_cell_cycle.cpp SCENARIO "Division.ProliferationIn3D*:Division.ColonyIn2D*:Colony.CycleTimes*" VALIDATION "ColonySize.*")
target_link_libraries(test_cell_cycle PRIVATE sempp_io)
target_compile_definitions(test_cell_cycle PRIVATE SEMPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Juxtacrine signaling: kinetics, contact weights, intensity, the one-element ensembles of Fig. 17.
# JuxtacrineFig18.* (the many-element ensembles, ~4 min) runs with the validation label.
sempp_test(test_juxtacrine unit/test_juxtacrine.cpp SCENARIO "JuxtacrineSingle.Ensemble*:JuxtacrineMulti.Intrinsic*"
           VALIDATION "JuxtacrineFig18.*")
target_link_libraries(test_juxtacrine PRIVATE sempp_io Eigen3::Eigen)
target_compile_definitions(test_juxtacrine PRIVATE SEMPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Creep between plates: areas, load rules, layers, connectivity, the cylinder wall, the rigid plate;
# then scenarios/creep.toml shortened end to end (creep, recovery, stresses, rules, rupture, resume).
sempp_test(test_creep unit/test_creep.cpp)
add_test(NAME cli_creep COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_creep.py
                                $<TARGET_FILE:sempp_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_creep PROPERTIES LABELS scenario ENVIRONMENT OMP_WAIT_POLICY=PASSIVE TIMEOUT ${SEMPP_TIMEOUT_600})
set_source_files_properties(unit/test_juxtacrine.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)  # Eigen's AVX-512 code

# sempp-lammps (SEMPP_LAMMPS=ON): pair_style sem against the native forces on 1 and 2 MPI ranks.
if(SEMPP_LAMMPS)
  # One file per style; the tests write into a fresh temporary directory (lammps_support.cpp).
  add_executable(test_lammps_pair lammps/main.cpp lammps/lammps_support.cpp lammps/test_pair_sem.cpp
                                  lammps/test_fix_bd.cpp lammps/test_fix_ramp.cpp lammps/test_from_lammps.cpp
                                  lammps/test_fix_cycle.cpp lammps/test_fix_plate.cpp lammps/test_fix_membrane.cpp
                                  lammps/test_fix_juxtacrine.cpp lammps/test_fix_walls.cpp
                                  lammps/test_fix_migration.cpp lammps/test_fix_remodeling.cpp
                                  lammps/test_fix_growth.cpp lammps/test_fix_nucleus.cpp)
  target_link_libraries(test_lammps_pair PRIVATE sempp_lammps_styles GTest::gtest)
  target_compile_definitions(test_lammps_pair PRIVATE SEMPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(np 1 2)
    add_test(NAME lammps_pair_forces_np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe $<TARGET_FILE:test_lammps_pair>)
    # OpenMPI refuses root unless told (CI containers run as root); one OpenMP thread per rank.
    set_tests_properties(lammps_pair_forces_np${np} PROPERTIES LABELS lammps
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
  endforeach()
  # lammps/examples/ run as documented, on 2 ranks, and their end states convert back.
  add_test(NAME lammps_examples COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/lammps/test_examples.py
                                        $<TARGET_FILE:sempp_cli> $<TARGET_FILE:sempp-lammps> ${PROJECT_SOURCE_DIR})
  set_tests_properties(lammps_examples PROPERTIES LABELS lammps)
endif()
# Numerical guards: time-step limits, step displacement, coincident elements, saved states.
sempp_test(test_guards unit/test_guards.cpp)
target_link_libraries(test_guards PRIVATE sempp_io)
target_compile_definitions(test_guards PRIVATE SEMPP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME cli_guards COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_guards.py
                                 $<TARGET_FILE:sempp_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_guards PROPERTIES LABELS fast ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
# The fuzz targets' inputs replayed without libFuzzer: the corpus and the findings turned into
# regression inputs (tests/fuzz/regressions/), in every build (the asan preset included).
foreach(target scenario checkpoint lammps_dump)
  add_executable(fuzz_replay_${target} fuzz/fuzz_${target}.cpp fuzz/replay_main.cpp)
  target_link_libraries(fuzz_replay_${target} PRIVATE sempp sempp_io)
  add_test(NAME fuzz_replay_${target}
           COMMAND fuzz_replay_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${target}
                   ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/${target})
  set_tests_properties(fuzz_replay_${target} PROPERTIES LABELS fast ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()
target_link_libraries(fuzz_replay_checkpoint PRIVATE ZLIB::ZLIB)
foreach(target checkpoint lammps_dump)
  target_compile_definitions(fuzz_replay_${target} PRIVATE
                             SEMPP_FUZZ_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/checkpoint_scenario.toml")
endforeach()
# Soak: a 2D colony SIGKILLed at seeded random times and resumed for SEMPP_SOAK_MINUTES
# (default 30) of wall time, against an uninterrupted run (exact final state, memory per element);
# about twice that in all. `ctest --preset soak`; docs/hardening.md. Its 20-second version runs in
# the default suite (memory only reported there).
add_test(NAME soak COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/soak.py $<TARGET_FILE:sempp_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(soak PROPERTIES LABELS soak ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" TIMEOUT 14400)
add_test(NAME soak_smoke COMMAND ${DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/soak.py $<TARGET_FILE:sempp_cli> ${PROJECT_SOURCE_DIR})
set_tests_properties(soak_smoke PROPERTIES LABELS scenario TIMEOUT 300
                     ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE;SEMPP_SOAK_MINUTES=0.33;SEMPP_SOAK_MEMORY=report;SEMPP_SOAK_DIR=${CMAKE_CURRENT_BINARY_DIR}/soak_smoke")
