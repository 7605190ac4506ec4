# libFuzzer targets, one a parser or reader (docs/fuzzing.md). Each replays
# its seed corpus as a test; scripts/fuzz.sh runs them for longer.
set(CHROMATAG_FUZZ_TARGETS spec units manifest board camera png svg pdf family profile icc detect)
# What `ctest -L 'unit|fuzz'` runs, and nothing more (the programs, the
# benchmarks and the Python module have no test there): scripts/setup.sh
# test builds only this in build-asan.
add_custom_target(sanitizer-tests)
add_dependencies(sanitizer-tests chromatag-tests)
foreach(t ${CHROMATAG_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(fuzz_${t} PRIVATE ${CHROMATAG_WARNINGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${t} PRIVATE chromatag-internal)
  add_dependencies(sanitizer-tests fuzz_${t})
  # -runs=0: every file of the corpus once, nothing new tried or written.
  add_test(NAME fuzz_replay_${t}
           COMMAND fuzz_${t} -runs=0 -timeout=60 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS fuzz ENVIRONMENT "${CHROMATAG_SANITIZER_ENV}")
endforeach()
