# libFuzzer targets (SEMPP_FUZZ=ON, clang only; the `fuzz` preset). The library is built with
# -fsanitize=fuzzer-no-link,address,undefined (cmake/SemppOptions.cmake), the targets link the
# fuzzer's main. tests/fuzz/run-fuzzers runs them on the corpus for a fixed time.
foreach(target fuzz_scenario fuzz_checkpoint fuzz_lammps_dump)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE sempp sempp_io)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_checkpoint PRIVATE ZLIB::ZLIB)
foreach(target fuzz_checkpoint fuzz_lammps_dump)
  target_compile_definitions(${target} PRIVATE SEMPP_FUZZ_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/checkpoint_scenario.toml")
endforeach()
