# Fuzz target for the case reader (clang's libFuzzer); configured by scripts/fuzz.
add_executable(fuzz_case_reader fuzz_case_reader.cpp)
target_link_libraries(fuzz_case_reader PRIVATE mpsdem_lib)
target_compile_options(fuzz_case_reader PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_case_reader PRIVATE -fsanitize=fuzzer)
