# libFuzzer targets (clang only): configure with
#   CXX=clang++ cmake -S . -B build-fuzz -DGS_BUILD_FUZZERS=ON -DGS_SANITIZE=address,undefined
# and run scripts/fuzz. The seed corpora live in fuzz/corpus/.
add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE gs_config)
add_executable(fuzz_checkpoint fuzz_checkpoint.cpp)
target_link_libraries(fuzz_checkpoint PRIVATE gs_checkpoints)
foreach(t fuzz_config fuzz_checkpoint)
  target_compile_options(${t} PRIVATE -fsanitize=fuzzer)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer)
endforeach()
