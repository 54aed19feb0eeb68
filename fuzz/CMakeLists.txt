# libFuzzer harnesses, one per reader of user files (CMGATLAS_FUZZ=ON, clang). Each also becomes a CTest test that runs
# its seed corpus, fuzz/corpus/NAME/, once; scripts/fuzz.sh fuzzes them for a set time.
function(cmgatlas_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # -runs=0: execute every corpus file once, mutate nothing. Crash files go to the build folder, not the corpus.
  add_test(NAME fuzz_corpus_${name}
           COMMAND ${name} -runs=0 -timeout=60 -rss_limit_mb=4096 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz)
endfunction()

cmgatlas_fuzzer(scenario_toml_fuzz LIBS cmgatlas::config)
cmgatlas_fuzzer(csv_fuzz LIBS cmgatlas::io)
cmgatlas_fuzzer(map_table_fuzz LIBS cmgatlas::app)
cmgatlas_fuzzer(report_metrics_fuzz LIBS cmgatlas::app)
