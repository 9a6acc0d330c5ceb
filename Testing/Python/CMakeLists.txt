# pvpython / python3 tests. They load the plugin and the wrapped modules from the build tree.
find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
find_program(PVBATCH_EXECUTABLE pvbatch)
set(TETSPAN_PLUGIN_FILE
  "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/TetSpan/TetSpan.so")

set(pv_tests
  TestPVStructuredToTetrahedra
  TestPVPluginLoad
  TestPVTetSpanRepresentation
  TestPVTetSpanVocabulary
  TestPVAutoColorArray
  TestPVTetSpanInteraction)
foreach (t IN LISTS pv_tests)
  add_test(NAME ${t}
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/${t}.py"
            --plugin "${TETSPAN_PLUGIN_FILE}" --data "${TETSPAN_DATA_DIR}"
            --temp "${TETSPAN_TEST_OUTPUT_DIR}" --baseline "${TETSPAN_BASELINE_DIR}")
  set_tests_properties(${t} PROPERTIES LABELS "python" TIMEOUT 120)
endforeach ()
# Its budget check times frames: not beside other tests.
set_tests_properties(TestPVTetSpanInteraction PROPERTIES RUN_SERIAL TRUE)

# The same representation script under pvbatch (its screenshots get their own names).
if (PVBATCH_EXECUTABLE)
  add_test(NAME TestPVBatchTetSpanRepresentation
    COMMAND "${PVBATCH_EXECUTABLE}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/TestPVTetSpanRepresentation.py"
            --plugin "${TETSPAN_PLUGIN_FILE}" --data "${TETSPAN_DATA_DIR}"
            --temp "${TETSPAN_TEST_OUTPUT_DIR}" --baseline "${TETSPAN_BASELINE_DIR}"
            --name TestPVBatchTetSpanRepresentation)
  set_tests_properties(TestPVBatchTetSpanRepresentation PROPERTIES LABELS "python" TIMEOUT 120)
endif ()

# The plain-VTK Python example, with Debian's python3 (which has ParaView's vtkmodules).
add_test(NAME TestPythonVolumeMapper
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/TestPythonVolumeMapper.py"
          "${PROJECT_SOURCE_DIR}/Examples/Python/tetspan_vtk_render.py"
          "${TETSPAN_TEST_OUTPUT_DIR}/TestPythonVolumeMapper.png")
set_tests_properties(TestPythonVolumeMapper PROPERTIES LABELS "python"
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/python3/site-packages")

# Smoke tests of the examples (Examples/README.md), small images.
add_test(NAME TestExamplePVBluntFin
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
          "${PROJECT_SOURCE_DIR}/Examples/Python/pv_bluntfin.py"
          --plugin "${TETSPAN_PLUGIN_FILE}" --data "${TETSPAN_DATA_DIR}" --size 320 240
          --algorithm Koyamada --out "${TETSPAN_TEST_OUTPUT_DIR}/ExamplePVBluntFin.png")
add_test(NAME TestExamplePVCompareAlgorithms
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
          "${PROJECT_SOURCE_DIR}/Examples/Python/pv_compare_algorithms.py"
          --plugin "${TETSPAN_PLUGIN_FILE}" --data "${TETSPAN_DATA_DIR}" --size 480 320
          --out "${TETSPAN_TEST_OUTPUT_DIR}/ExamplePVCompareAlgorithms.png")
set_tests_properties(TestExamplePVBluntFin TestExamplePVCompareAlgorithms PROPERTIES
  LABELS "python;examples" TIMEOUT 120 PASS_REGULAR_EXPRESSION "wrote ")
if (TARGET TetSpanPlot3DRender)
  add_test(NAME TestExampleCxxPlot3DRender
    COMMAND TetSpanPlot3DRender "${TETSPAN_DATA_DIR}/bluntfinxyz.bin"
            "${TETSPAN_DATA_DIR}/bluntfinq.bin"
            "${TETSPAN_TEST_OUTPUT_DIR}/ExampleCxxPlot3DRender.png" 0 200)
  set_tests_properties(TestExampleCxxPlot3DRender PROPERTIES LABELS "examples" TIMEOUT 120)
endif ()

# ParaView GUI test: the paraview client under the suite's X server runs the script, which
# applies the filter and the TetSpan representation in the GUI's view and compares a screenshot.
find_program(PARAVIEW_EXECUTABLE paraview)
if (PARAVIEW_EXECUTABLE)
  add_test(NAME TestGUITetSpanRepresentation
    COMMAND "${PARAVIEW_EXECUTABLE}" --dr
            "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUITetSpanRepresentation.py")
  set_tests_properties(TestGUITetSpanRepresentation PROPERTIES LABELS "python;gui" TIMEOUT 180
    ENVIRONMENT "TETSPAN_PLUGIN=${TETSPAN_PLUGIN_FILE};TETSPAN_DATA=${TETSPAN_DATA_DIR};TETSPAN_BASELINE=${TETSPAN_BASELINE_DIR}/TestGUITetSpanRepresentation.png;TETSPAN_TEMP=${TETSPAN_TEST_OUTPUT_DIR}")

  # The same as an XML-playback test (pqXMLEventSource, like paraview_add_client_tests): the
  # plugin comes from PV_PLUGIN_PATH, --script opens the Plot3D files, the events apply the filter
  # and the representation, and paraview compares the view with the baseline and exits.
  add_test(NAME TestGUIXMLTetSpanVolume
    COMMAND "${PARAVIEW_EXECUTABLE}" --dr
            "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUIXMLTetSpanVolume.py"
            "--test-script=${CMAKE_CURRENT_SOURCE_DIR}/TestGUIXMLTetSpanVolume.xml"
            "--test-baseline=${TETSPAN_BASELINE_DIR}/TestGUIXMLTetSpanVolume.png"
            "--test-directory=${TETSPAN_TEST_OUTPUT_DIR}"
            --exit)
  set_tests_properties(TestGUIXMLTetSpanVolume PROPERTIES LABELS "gui" TIMEOUT 180
    ENVIRONMENT "PV_PLUGIN_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/TetSpan;TETSPAN_DATA=${TETSPAN_DATA_DIR}")
endif ()

# ParaView's PLOT3D reader and TetSpan's filter proxy, "TetSpan Volume" against ParaView's Bunyk
# mapper with VTK's exact (linear) integrator in the same view.
add_test(NAME TestPVTetSpanPLOT3D
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
          "${CMAKE_CURRENT_SOURCE_DIR}/TestPVTetSpanPLOT3D.py"
          --plugin "${TETSPAN_PLUGIN_FILE}" --data "${TETSPAN_DATA_DIR}"
          --temp "${TETSPAN_TEST_OUTPUT_DIR}")
set_tests_properties(TestPVTetSpanPLOT3D PROPERTIES LABELS "python" TIMEOUT 180)

# "TetSpan Volume" under ParaView's MPI engine (pvbatch on 1, 2 and 3 ranks, pvserver on 2 with a
# pvpython client) against one rank.
find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
find_program(PVSERVER_EXECUTABLE pvserver)
if (PVBATCH_EXECUTABLE AND MPIEXEC_EXECUTABLE AND PVSERVER_EXECUTABLE)
  add_test(NAME TestPVTetSpanParallel
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
            "${CMAKE_CURRENT_SOURCE_DIR}/TestPVTetSpanParallel.py"
            --plugin "${TETSPAN_PLUGIN_FILE}" --data "${TETSPAN_DATA_DIR}"
            --temp "${TETSPAN_TEST_OUTPUT_DIR}" --pvbatch "${PVBATCH_EXECUTABLE}"
            --mpiexec "${MPIEXEC_EXECUTABLE}" --pvserver "${PVSERVER_EXECUTABLE}"
            --pvpython "${PVPYTHON_EXECUTABLE}")
  set_tests_properties(TestPVTetSpanParallel PROPERTIES LABELS "python;parallel" TIMEOUT 900
    PROCESSORS 2)
else ()
  message(WARNING "TestPVTetSpanParallel not added: it needs pvbatch, pvserver and mpiexec "
    "(Debian: paraview, openmpi-bin; scripts/setup.sh installs them)")
endif ()
