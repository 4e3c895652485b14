# libFuzzer targets (clang; configure with -DPOLYDEM_FUZZ=ON
# -DCMAKE_CXX_COMPILER=clang++). Each runs from its
# corpus in corpus/<name>/ for a bounded time:
#   build-fuzz/tests/fuzz/fuzz_overlap -max_total_time=60 tests/fuzz/corpus/overlap
foreach(name overlap scene)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE polydem::polydem polydem::scene)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
