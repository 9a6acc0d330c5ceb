# Benchmarks: executables that print timings (not tests), and a smoke test of the driver.
add_executable(tetspan-bench-adjacency TetSpanBenchAdjacency.cxx)
target_link_libraries(tetspan-bench-adjacency PRIVATE
  TetSpan::Filters TetSpanCore
  VTK::CommonCore VTK::CommonDataModel VTK::IOParallel VTK::FiltersGeneral)
target_compile_definitions(tetspan-bench-adjacency PRIVATE
  "TETSPAN_DATA_DIR=\"${TETSPAN_DATA_DIR}\"")

# The Exact integrator's cost per segment and per piece, against the previous method (VTK-free).
add_executable(tetspan-bench-integrator TetSpanBenchIntegrator.cxx)
target_link_libraries(tetspan-bench-integrator PRIVATE TetSpanCoreInternal)
target_compile_definitions(tetspan-bench-integrator PRIVATE
  "TETSPAN_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\"")

# Smoke of the benchmark driver (tetspan_bench.py --quick on SPX at 64x64, one timed render):
# it finished and wrote its tables and plots. Nothing about speed is asserted.
add_test(NAME TetSpanBenchQuickSmoke
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/tetspan_bench_smoke.py"
    "${CMAKE_BINARY_DIR}" "${TETSPAN_TEST_OUTPUT_DIR}/bench-smoke")
set_tests_properties(TetSpanBenchQuickSmoke PROPERTIES LABELS "benchmark" TIMEOUT 300)
