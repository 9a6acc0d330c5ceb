# Each TestCore<Thing>.cxx is its own executable returning 0 on success.
set(core_tests
  TestCoreTopology
  TestCoreKoyamadaOracle
  TestCoreRendererCases
  TestCoreMeltingCells
  TestCoreSBRC
  TestCoreIntegrator
  TestCoreCrossingCache
  TestCoreRaster
  TestCoreProjection
  TestCoreTransferFunctionModel
  TestCoreClipBounds)

foreach (test IN LISTS core_tests)
  add_executable(${test} ${test}.cxx)
  target_link_libraries(${test} PRIVATE TetSpanCoreInternal)
  target_include_directories(${test} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  add_test(NAME ${test} COMMAND ${test})
  set_tests_properties(${test} PROPERTIES LABELS "core")
endforeach ()
