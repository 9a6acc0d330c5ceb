# pvpython / python3 tests. They load the plugin and the wrapped modules from the build tree.
find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
set(TETSPAN_PLUGIN_FILE
  "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/TetSpan/TetSpan.so")

set(pv_tests
  TestPVStructuredToTetrahedra)
foreach (t IN LISTS pv_tests)
  add_test(NAME ${t}
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/${t}.py"
            --plugin "${TETSPAN_PLUGIN_FILE}" --data "${TETSPAN_DATA_DIR}"
            --temp "${TETSPAN_TEST_OUTPUT_DIR}" --baseline "${TETSPAN_BASELINE_DIR}")
  set_tests_properties(${t} PROPERTIES LABELS "python")
endforeach ()
