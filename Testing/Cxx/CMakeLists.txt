# VTK-level tests, one driver executable (vtk-style create_test_sourcelist); every test is called
# as `TetSpanCxxTests <Name> -D <data dir> -T <temp dir> -V <baseline image>`.
set(filter_tests
  TestTetSpanStructuredToTetrahedra
  TestTetSpanTetrahedralConnectivity)
set(renderer_tests
  TestTetSpanTransferFunctionModel
  TestTetSpanVolumeMapperVTKAgreement
  TestTetSpanVolumeMapperIntermix
  TestTetSpanVolumeMapperDatasets
  TestTetSpanAlgorithmsSameImage
  TestTetSpanVolumeMapperVectors
  TestTetSpanVolumeMapperTimeSteps
  TestTetSpanVolumeMapperRealData
  TestTetSpanVolumeMapperDisplay
  TestTetSpanVolumeMapperGhostCells
  TestTetSpanTexturePacking
  TestTetSpanCutCells)

set(all_tests ${filter_tests} ${renderer_tests})
set(test_sources)
foreach (t IN LISTS all_tests)
  list(APPEND test_sources ${t}.cxx)
endforeach ()
create_test_sourcelist(driver_sources TetSpanCxxTests.cxx ${test_sources})
# The representation's cut-cell test is private to the plugin's module: compiled in here.
add_executable(TetSpanCxxTests ${driver_sources} TetSpanTestUtilities.cxx
  TetSpanRenderTestScenes.cxx "${PROJECT_SOURCE_DIR}/Plugin/Representations/TetSpanCutCells.cxx")
# Testing/Core: the check macros and the equivalence harness (VTK-free, shared with the core tests).
target_include_directories(TetSpanCxxTests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Core" "${PROJECT_SOURCE_DIR}/Plugin/Representations")
target_link_libraries(TetSpanCxxTests PRIVATE
  TetSpan::Filters TetSpan::Renderers TetSpanCore
  VTK::CommonCore VTK::CommonDataModel VTK::IOLegacy VTK::IOXML VTK::IOParallel
  VTK::FiltersGeneral VTK::FiltersExtraction VTK::FiltersSources VTK::RenderingCore VTK::RenderingVolume
  VTK::RenderingVolumeOpenGL2 VTK::RenderingOpenGL2 VTK::TestingRendering VTK::InteractionStyle
  VTK::ImagingCore VTK::IOExodus VTK::FiltersCore VTK::ParallelCore)
vtk_module_autoinit(TARGETS TetSpanCxxTests MODULES
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)

foreach (t IN LISTS all_tests)
  set(baseline "${TETSPAN_BASELINE_DIR}/${t}.png")
  add_test(NAME ${t}
    COMMAND TetSpanCxxTests ${t} -D "${TETSPAN_DATA_DIR}" -T "${TETSPAN_TEST_OUTPUT_DIR}"
            -V "${baseline}")
endforeach ()
set_tests_properties(${filter_tests} PROPERTIES LABELS "filters")
if (renderer_tests)
  set_tests_properties(${renderer_tests} PROPERTIES LABELS "renderers")
endif ()
