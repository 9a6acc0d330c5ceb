# The hard-case suite of issue 8: plain C++ on the VTK-free core (no VTK), so that it also runs
# in the sanitizer build (scripts/run-sanitizers.sh). One ctest test per case: HardCase.<name>.
add_executable(TestHardCases TestHardCases.cxx)
add_executable(TestHardSoak TestHardSoak.cxx)
foreach (target IN ITEMS TestHardCases TestHardSoak)
  target_link_libraries(${target} PRIVATE TetSpanCoreInternal)
  target_include_directories(${target} PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/../Core")
  if (TETSPAN_ENABLE_SANITIZERS)
    # Smaller big-image case and a relaxed RSS check (ASan's quarantine holds freed memory).
    target_compile_definitions(${target} PRIVATE TETSPAN_HARDCASES_SANITIZED=1)
  endif ()
endforeach ()

# Keep in sync with Cases[] in TestHardCases.cxx (HardCase.list checks it).
set(TETSPAN_HARDCASES
  vertex_edge_parallel
  vertex_edge_perspective
  edge_on_faces
  degenerate_slivers
  degenerate_sliver_orientation
  degenerate_flat_caps
  degenerate_flat_quads
  degenerate_quad_sliver
  inverted_tets
  duplicate_unused_points
  unused_point_behind_eye
  nonconvex
  visibility_cycles
  large_coordinates
  tf_transparent
  tf_opaque
  tf_spike
  camera_on_face_plane
  camera_on_boundary_face
  camera_inside
  mesh_outside_view
  mesh_far_outside_view
  mesh_behind_camera
  image_1x1
  image_8192
  viewport_zoomed
  nan_inf_scalars
  nan_inf_points
  input_errors
  single_tet
  non_manifold
  non_manifold_faces)

# Cases that fail because of a known core bug or limitation (Testing/HardCases/RESULTS-hardcases.md
# has a reproduction for each). They stay registered but DISABLED (ctest reports them as
# "Not Run (Disabled)"); remove a name when the core is fixed. Run one by hand with
#   TestHardCases <name>      (TETSPAN_HARDCASES_ALGORITHMS=Koyamada,SBRC restricts the loop)
set(TETSPAN_KNOWN_FAILING_HARDCASES
  fuzz_known_failing             # Testing/Fuzz/known-failing/ is empty: every input found so far is fixed
  )
# Read by Testing/Fuzz (added after this directory).
set(TETSPAN_KNOWN_FAILING_HARDCASES "${TETSPAN_KNOWN_FAILING_HARDCASES}" PARENT_SCOPE)

foreach (name IN LISTS TETSPAN_HARDCASES)
  add_test(NAME HardCase.${name} COMMAND TestHardCases ${name})
  set_tests_properties(HardCase.${name} PROPERTIES LABELS "core;hardcases" TIMEOUT 240)
  if (name IN_LIST TETSPAN_KNOWN_FAILING_HARDCASES)
    set_tests_properties(HardCase.${name} PROPERTIES DISABLED TRUE)
  endif ()
endforeach ()

# The CMake list and the executable's case table must agree.
string(REPLACE ";" "\n" hardcases_expected "${TETSPAN_HARDCASES}")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/hardcases-expected.txt" "${hardcases_expected}\n")
add_test(NAME HardCase.list
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:TestHardCases>
    -DEXPECTED=${CMAKE_CURRENT_BINARY_DIR}/hardcases-expected.txt
    -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckCaseList.cmake)
set_tests_properties(HardCase.list PROPERTIES LABELS "core;hardcases")

add_test(NAME HardCase.soak COMMAND TestHardSoak)
set_tests_properties(HardCase.soak PROPERTIES LABELS "core;hardcases" TIMEOUT 240)
