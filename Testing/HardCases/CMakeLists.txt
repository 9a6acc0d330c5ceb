# The hard-case suite: plain C++ on the VTK-free core (no VTK), so that it also runs in the
# sanitizer build (scripts/run-sanitizers.sh). One ctest test per case, HardCase.<name>; the
# list of cases is the case table of TestHardCases.cxx alone: after every build of the
# executable, `TestHardCases --list` writes the ctest registrations (RegisterHardCases.cmake),
# which ctest reads from this directory's TEST_INCLUDE_FILES.
add_executable(TestHardCases TestHardCases.cxx)
add_executable(TestHardSoak TestHardSoak.cxx)
foreach (target IN ITEMS TestHardCases TestHardSoak)
  target_link_libraries(${target} PRIVATE TetSpanCoreInternal)
  target_include_directories(${target} PRIVATE
    "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/../Core")
  if (TETSPAN_ENABLE_SANITIZERS)
    # Smaller big-image case; the soak test's heap model needs glibc's allocator.
    target_compile_definitions(${target} PRIVATE TETSPAN_HARDCASES_SANITIZED=1)
  endif ()
endforeach ()

set(hardcases_tests "${CMAKE_CURRENT_BINARY_DIR}/HardCases-tests.cmake")
add_custom_command(TARGET TestHardCases POST_BUILD
  COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:TestHardCases> -DOUT=${hardcases_tests}
    -P "${CMAKE_CURRENT_SOURCE_DIR}/RegisterHardCases.cmake"
  BYPRODUCTS "${hardcases_tests}"
  COMMENT "Registering the hard cases (TestHardCases --list)"
  VERBATIM)
# Before the first build there is no list yet: one failing test says so.
set(hardcases_include "${CMAKE_CURRENT_BINARY_DIR}/HardCases-include.cmake")
file(WRITE "${hardcases_include}"
  "if (EXISTS \"${hardcases_tests}\")\n"
  "  include(\"${hardcases_tests}\")\n"
  "else ()\n"
  "  add_test(HardCase.NOT_BUILT \"${CMAKE_COMMAND}\" -E false)\n"
  "endif ()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${hardcases_include}")

add_test(NAME HardCase.soak COMMAND TestHardSoak)
set_tests_properties(HardCase.soak PROPERTIES LABELS "core;hardcases" TIMEOUT 240)
