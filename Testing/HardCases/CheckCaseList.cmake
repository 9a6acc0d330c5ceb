# Fails when the executable's case list differs from the CMake list TETSPAN_HARDCASES.
execute_process(COMMAND "${EXE}" --list OUTPUT_VARIABLE actual RESULT_VARIABLE rc)
file(READ "${EXPECTED}" expected)
if (NOT rc EQUAL 0 OR NOT actual STREQUAL expected)
  message(FATAL_ERROR "TestHardCases --list:\n${actual}\ndiffers from TETSPAN_HARDCASES:\n${expected}")
endif ()
