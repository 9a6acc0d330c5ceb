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

# The plain-VTK Python example, with Debian's python3 (which has ParaView's vtkmodules).
add_test(NAME TestPythonVolumeMapper
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/TestPythonVolumeMapper.py"
          "${PROJECT_SOURCE_DIR}/Examples/Python/tetspan_vtk_render.py"
          "${TETSPAN_TEST_OUTPUT_DIR}/TestPythonVolumeMapper.png")
set_tests_properties(TestPythonVolumeMapper PROPERTIES LABELS "python"
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/python3/site-packages")
