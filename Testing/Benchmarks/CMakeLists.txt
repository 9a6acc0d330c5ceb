# Benchmarks: executables that print timings; they are not registered as tests.
add_executable(tetspan-bench-adjacency TetSpanBenchAdjacency.cxx)
target_link_libraries(tetspan-bench-adjacency PRIVATE
  TetSpan::Filters TetSpanCore
  VTK::CommonCore VTK::CommonDataModel VTK::IOParallel VTK::FiltersGeneral)
target_compile_definitions(tetspan-bench-adjacency PRIVATE
  "TETSPAN_DATA_DIR=\"${TETSPAN_DATA_DIR}\"")
