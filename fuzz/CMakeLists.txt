# libFuzzer targets (docs/development.md, "Fuzzing"): each hands its input to libibl's readers and
# accepts an ibl::Error; a crash, a sanitizer report, a hang or any other exception is a finding.
# ctest runs each for IBL_FUZZ_SECONDS (60) from a seed corpus that fuzz/seed_corpus.py makes of
# fuzz/seeds/, ../shared/data and Assimp's test models.
set(IBL_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs under ctest")
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)
add_test(NAME fuzz_seed_corpus
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/seed_corpus.py ${corpus})
set_tests_properties(fuzz_seed_corpus PROPERTIES FIXTURES_SETUP fuzz_corpus)
foreach(target fuzz_probe fuzz_scene fuzz_job_files)
  add_executable(${target} ${target}.cpp fuzz_input.cpp)
  target_link_libraries(${target} PRIVATE ibl::ibl)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  # New inputs go to found/ (the first folder); the seeds stay as they are.
  add_test(NAME ${target}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
            $<TARGET_FILE:${target}> -max_total_time=${IBL_FUZZ_SECONDS} -timeout=60 -rss_limit_mb=3072
            -max_len=131072 -print_final_stats=1 ${corpus}/${target}/found ${corpus}/${target}/seeds)
  set_tests_properties(${target} PROPERTIES FIXTURES_REQUIRED fuzz_corpus TIMEOUT 900 LABELS fuzz)
endforeach()
