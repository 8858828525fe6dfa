# libFuzzer harnesses: one per input that comes from outside (a peer, a device, a file). Each
# also runs briefly as a ctest test (SABCI_FUZZ_SECONDS, default 10) from its seed corpus in
# corpus/<name>/; a crash found is fixed at its cause and its input kept in regressions/<name>/,
# which the ordinary test binaries replay (tests/fuzz/regressions_test.cpp) in every build.
set(SABCI_FUZZ_SECONDS 10 CACHE STRING "seconds each harness runs in ctest")
set(SABCI_FUZZ_HARNESSES lsl_sample lsl_info lsl_query lsl_handshake lsl_archive lsl_config dynamixel_status
    protocol_yaml rig_yaml model_json bci2000 bdf_repair locate xdf events_tsv)
add_custom_target(fuzz_harnesses)
foreach(name ${SABCI_FUZZ_HARNESSES})
  add_executable(fuzz_${name} ${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE sabci::core nlohmann_json::nlohmann_json yaml-cpp)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE SABCI_FUZZ_MAIN)
  add_dependencies(fuzz_harnesses fuzz_${name})
  sabci_warnings(fuzz_${name})
  # a scratch copy of the corpus: libFuzzer adds what it finds to its first directory
  add_test(NAME Fuzz.${name}
           COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && cp -r \"$2\"/. \"$1\"/ && \
exec \"$0\" -max_total_time=${SABCI_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
-print_final_stats=1 \"$1\""
                   $<TARGET_FILE:fuzz_${name}> ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(Fuzz.${name} PROPERTIES TIMEOUT 300 LABELS fuzz
                       ENVIRONMENT "SABCI_SOURCE=${PROJECT_SOURCE_DIR}")
endforeach()
