# Fuzzing the renderer core.
# - TetSpanFuzzReplay (any compiler): replays the seed corpus and a deterministic batch of random
#   inputs through the harness under ctest, so every build checks the invariants.
# - TetSpanFuzzRenderer (clang only): the libFuzzer binary, with the core sources compiled into it
#   so that libFuzzer's coverage instrumentation sees them; scripts/run-sanitizers.sh runs it.
add_executable(TetSpanFuzzReplay TetSpanFuzzRenderer.cxx TetSpanFuzzReplay.cxx)
target_link_libraries(TetSpanFuzzReplay PRIVATE TetSpanCoreInternal)
target_include_directories(TetSpanFuzzReplay PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../Core")
add_test(NAME Fuzz.replay_corpus
  COMMAND TetSpanFuzzReplay "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
add_test(NAME Fuzz.random_inputs COMMAND TetSpanFuzzReplay --random 300)
set_tests_properties(Fuzz.replay_corpus Fuzz.random_inputs PROPERTIES
  LABELS "core;fuzz" TIMEOUT 600)
# An input the fuzzer finds goes into corpus/ once the core is fixed (a regression seed).
if (CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  get_target_property(tetspan_core_sources TetSpanCore SOURCES)
  get_target_property(tetspan_core_dir TetSpanCore SOURCE_DIR)
  set(tetspan_fuzz_core_sources)
  foreach (src IN LISTS tetspan_core_sources)
    if (src MATCHES "\\.(cxx|cpp|cc)$")
      if (IS_ABSOLUTE "${src}")
        list(APPEND tetspan_fuzz_core_sources "${src}")
      else ()
        list(APPEND tetspan_fuzz_core_sources "${tetspan_core_dir}/${src}")
      endif ()
    endif ()
  endforeach ()
  add_executable(TetSpanFuzzRenderer TetSpanFuzzRenderer.cxx ${tetspan_fuzz_core_sources})
  target_include_directories(TetSpanFuzzRenderer PRIVATE "${tetspan_core_dir}"
    "${tetspan_core_dir}/include"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Core")
  find_package(Threads REQUIRED)
  target_link_libraries(TetSpanFuzzRenderer PRIVATE Threads::Threads)
  target_compile_options(TetSpanFuzzRenderer PRIVATE -fsanitize=fuzzer,address,undefined -g)
  target_link_options(TetSpanFuzzRenderer PRIVATE -fsanitize=fuzzer,address,undefined)
endif ()
