find_package(GTest REQUIRED)
add_executable(chromatag-tests
  test_family.cpp
  test_spec.cpp
  test_compose.cpp
  test_units.cpp
  test_palette.cpp
  test_layout.cpp
  test_board.cpp
  test_render.cpp
  test_detect.cpp
  test_roundtrip.cpp
  test_profile.cpp
  test_print.cpp
  test_chroma_family.cpp
  test_simulate.cpp
  test_channels.cpp
  test_regions.cpp
  test_verify.cpp
  test_soundness.cpp
  test_gate.cpp
  test_manifest.cpp
  test_pose.cpp
  test_frames.cpp
  test_track.cpp
  test_io.cpp
  test_annotate.cpp
  test_bad_inputs.cpp
  test_data.cpp
  test_calibrate.cpp
)
target_include_directories(chromatag-tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(chromatag-tests PRIVATE ${CHROMATAG_WARNINGS})
target_link_libraries(chromatag-tests PRIVATE chromatag-internal GTest::gtest GTest::gtest_main)
include(GoogleTest)
# Under the sanitizers: leaks of the Debian libraries themselves are not ours
# (lsan.supp says which), allocations record whole stacks (through the
# libraries' own frames, which have no frame pointers), and every report
# comes with its stack.
set(CHROMATAG_SANITIZER_ENV "")
if(CHROMATAG_SANITIZE)
  set(CHROMATAG_SANITIZER_ENV
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0"
      "ASAN_OPTIONS=fast_unwind_on_malloc=0"
      "UBSAN_OPTIONS=print_stacktrace=1")
endif()
if(NOT CHROMATAG_SANITIZE)
  gtest_discover_tests(chromatag-tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTIES LABELS unit)
else()
  # Each unit test a process of its own is what the Release build runs. Under
  # the sanitizers a process takes about a second to start (whole stacks for
  # every allocation of the libraries' start-up), more than most tests: there
  # the same tests run in 8 processes, gtest's shards (each test in exactly
  # one; a report or a leak fails its shard, whose output names the test).
  set(CHROMATAG_UNIT_SHARDS 8)
  math(EXPR last_shard "${CHROMATAG_UNIT_SHARDS} - 1")
  foreach(i RANGE ${last_shard})
    add_test(NAME unit_shard_${i} COMMAND chromatag-tests WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(unit_shard_${i} PROPERTIES LABELS unit ENVIRONMENT
      "GTEST_TOTAL_SHARDS=${CHROMATAG_UNIT_SHARDS};GTEST_SHARD_INDEX=${i};${CHROMATAG_SANITIZER_ENV}")
  endforeach()
endif()

# Every include of src/ and include/chromatag/ against the map in
# docs/architecture.md ("Which folder may include which"), and the check
# failing on made-up trees that break a rule.
add_test(NAME include_map COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/include_map.py ${PROJECT_SOURCE_DIR})
add_test(NAME include_map_self_test COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/include_map.py --self-test)
set_tests_properties(include_map include_map_self_test PROPERTIES LABELS unit)

# A board and the views of it a known camera has (board_views.hpp), for the
# command-line tests of board pose and calibration.
add_executable(chromatag-test-views board_views_tool.cpp)
target_compile_options(chromatag-test-views PRIVATE ${CHROMATAG_WARNINGS})
target_link_libraries(chromatag-test-views PRIVATE chromatag)

# The command-line programs end to end, bad input included.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh
         $<TARGET_FILE:chromatag-gen> $<TARGET_FILE:chromatag-detect> $<TARGET_FILE:chromatag-verify>
         $<TARGET_FILE:chromatag-calibrate> $<TARGET_FILE:chromatag-test-views>)
set_tests_properties(cli PROPERTIES COST 45)

# Every row of the bad-input table (docs/errors.md): exit code, message, nothing written.
add_test(NAME errors COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/errors_test.sh
         $<TARGET_FILE:chromatag-gen> $<TARGET_FILE:chromatag-detect> $<TARGET_FILE:chromatag-verify>
         ${PROJECT_SOURCE_DIR}/docs/errors.md $<TARGET_FILE:chromatag-calibrate> $<TARGET_FILE:chromatag-test-views>)
set_tests_properties(errors PROPERTIES TIMEOUT 600 COST 50)

# Every id of every family verified from the files, each run as a set: a
# test a run of family_gate.sh, so that -j runs them side by side, and one
# that checks that these are every run. COST: seconds of work, about (a
# clean clone has no timings yet); CTest starts the costliest first.
set(CHROMATAG_GATE_RUNS tagCircle49h12:200 tagStandard52h13:140 tagCustom48h12:110 tag36h11-srgb:30 tag36h11-swop:15
    tagStandard41h12:6 tag36h10:5 tagCircle21h7:2 tag25h9:2 tag16h5:2)
set(CHROMATAG_GATE_NAMES "")
foreach(run_cost IN LISTS CHROMATAG_GATE_RUNS)
  string(REPLACE ":" ";" run_cost "${run_cost}")
  list(GET run_cost 0 run)
  list(GET run_cost 1 cost)
  list(APPEND CHROMATAG_GATE_NAMES ${run})
  add_test(NAME family_gate.${run} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/family_gate.sh
           $<TARGET_FILE:chromatag-gen> $<TARGET_FILE:chromatag-verify> ${run})
  set_tests_properties(family_gate.${run} PROPERTIES LABELS cli TIMEOUT 1500 COST ${cost})
endforeach()
add_test(NAME family_gate.covers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/family_gate.sh --covers ${CHROMATAG_GATE_NAMES})
set_tests_properties(cli family_gate.covers PROPERTIES LABELS cli)

# Installed into a fresh prefix and used from another project, with
# find_package and with pkg-config (tests/consumer/).
add_test(NAME consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh
         ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/output-samples/example-12-40.png)
set_tests_properties(consumer PROPERTIES LABELS install TIMEOUT 600 COST 30)

if(CHROMATAG_FUZZ)
  add_subdirectory(fuzz)
endif()

# The shared library exports its public API and nothing of src/'s.
if(BUILD_SHARED_LIBS)
  add_test(NAME exports COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/exports_test.py $<TARGET_FILE:chromatag>
           ${PROJECT_SOURCE_DIR}/include)
  set_tests_properties(exports PROPERTIES LABELS install)
endif()
