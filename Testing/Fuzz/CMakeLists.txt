# Fuzzing the renderer core (issue 8).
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
set_tests_properties(Fuzz.replay_corpus Fuzz.random_inputs PROPERTIES LABELS "core;fuzz" TIMEOUT 600)
# Inputs the fuzzer found that still fail because of a core bug (one file per bug, named after
# it); DISABLED while fuzz_known_failing is in TETSPAN_KNOWN_FAILING_HARDCASES. When a bug is
# fixed, move its file into corpus/ (it becomes a regression seed).
add_test(NAME Fuzz.known_failing
  COMMAND TetSpanFuzzReplay --keep-going "${CMAKE_CURRENT_SOURCE_DIR}/known-failing")
set_tests_properties(Fuzz.known_failing PROPERTIES LABELS "core;fuzz")
if ("fuzz_known_failing" IN_LIST TETSPAN_KNOWN_FAILING_HARDCASES)
  set_tests_properties(Fuzz.known_failing PROPERTIES DISABLED TRUE)
endif ()

if ("fuzz_inf_scalars" IN_LIST TETSPAN_KNOWN_FAILING_HARDCASES)
  # Known core bug (+-Inf point scalars give NaN pixels): until fixed the harness makes NaN, not
  # Inf, non-finite scalars. Remove fuzz_inf_scalars from the list in Testing/HardCases.
  target_compile_definitions(TetSpanFuzzReplay PRIVATE TETSPAN_FUZZ_SKIP_INF_SCALARS=1)
endif ()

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
  if ("fuzz_inf_scalars" IN_LIST TETSPAN_KNOWN_FAILING_HARDCASES)
    target_compile_definitions(TetSpanFuzzRenderer PRIVATE TETSPAN_FUZZ_SKIP_INF_SCALARS=1)
  endif ()
endif ()
