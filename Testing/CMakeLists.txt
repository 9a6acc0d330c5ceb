set(TETSPAN_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Data")
set(TETSPAN_BASELINE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baseline")
set(TETSPAN_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${TETSPAN_TEST_OUTPUT_DIR}")

# Core tests: plain C++ on flat arrays, no VTK, no window.
add_subdirectory(Core)
# Hard cases, soak test and fuzz-harness replay: core only, no VTK.
add_subdirectory(HardCases)
add_subdirectory(Fuzz)

if (NOT TETSPAN_CORE_ONLY)
  add_subdirectory(Cxx)
  add_subdirectory(Python)
  add_subdirectory(Benchmarks)
  add_subdirectory(Tools)
  add_subdirectory(Regression)
endif ()
