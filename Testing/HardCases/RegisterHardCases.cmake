# Writes OUT: one ctest test HardCase.<name> per line of `EXE --list` (the case table of
# TestHardCases.cxx). Run after every build of TestHardCases (see CMakeLists.txt).
execute_process(COMMAND "${EXE}" --list OUTPUT_VARIABLE names RESULT_VARIABLE rc)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "${EXE} --list failed (${rc})")
endif ()
string(REGEX MATCHALL "[^\n]+" names "${names}")
if (NOT names)
  message(FATAL_ERROR "${EXE} --list printed no case")
endif ()
set(content "")
foreach (name IN LISTS names)
  string(APPEND content "add_test(HardCase.${name} \"${EXE}\" ${name})\n"
    "set_tests_properties(HardCase.${name} PROPERTIES LABELS \"core;hardcases\" TIMEOUT 240)\n")
endforeach ()
file(WRITE "${OUT}.tmp" "${content}")
file(RENAME "${OUT}.tmp" "${OUT}")
