# TetSpanCore: the VTK-free heart of TetSpan (flat arrays in, image out). Linked into the VTK
# modules and into the core tests and benchmarks, which need no window and no ParaView.
add_library(TetSpanCore STATIC
  TetSpanTopology.cxx
  TetSpanTransferFunction.cxx
  TetSpanIntegrator.cxx
  TetSpanScene.cxx
  TetSpanScreen.cxx
  TetSpanRenderer.cxx
  TetSpanKoyamada.cxx
  TetSpanCrossingCache.cxx
  TetSpanInside.cxx
  TetSpanSBRC.cxx
  TetSpanMeltingCells.cxx
  TetSpanThreadPool.cxx)
target_include_directories(TetSpanCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_features(TetSpanCore PUBLIC cxx_std_17)
set_target_properties(TetSpanCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
find_package(Threads REQUIRED)
target_link_libraries(TetSpanCore PUBLIC Threads::Threads)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(TetSpanCore PRIVATE -Wall -Wextra $<$<CONFIG:Release>:-O3>)
endif ()
