# TetSpanCore: the VTK-free heart of TetSpan (flat arrays in, image out). Linked into the VTK
# modules and into the core tests and benchmarks, which need no window and no ParaView.
# include/ holds the public API (the vocabulary, the mesh, the camera, the transfer function and
# the renderer); everything else here is private to the core.
add_library(TetSpanCore STATIC
  TetSpanTypes.cxx
  TetSpanTopology.cxx
  TetSpanTransferFunction.cxx
  TetSpanTransferFunctionModel.cxx
  TetSpanIntegrator.cxx
  TetSpanIntegratorKernels.cxx
  TetSpanScene.cxx
  TetSpanScreen.cxx
  TetSpanRenderer.cxx
  TetSpanCalibrate.cxx
  TetSpanFrameDriver.cxx
  TetSpanAlgorithmRegistry.cxx
  TetSpanKoyamada.cxx
  TetSpanCrossingCache.cxx
  TetSpanInside.cxx
  TetSpanSBRC.cxx
  TetSpanMeltingCells.cxx
  TetSpanMeltingCellsPreprocess.cxx
  TetSpanMeltingCellsTile.cxx
  TetSpanMeltingCellsSec.cxx
  TetSpanMeltingCellsKernels.cxx
  TetSpanMeltingCellsKernels512.cxx
  TetSpanThreadPool.cxx)
target_include_directories(TetSpanCore
  PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_features(TetSpanCore PUBLIC cxx_std_17)
set_target_properties(TetSpanCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
find_package(Threads REQUIRED)
target_link_libraries(TetSpanCore PUBLIC Threads::Threads)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(TetSpanCore PRIVATE -Wall -Wextra $<$<CONFIG:Release>:-O3>)
endif ()
# The AVX2 kernels (Melting Cells' span steps, the Exact integrator's thin-piece batches): their
# files alone are compiled for AVX2 and chosen at run time by the CPU check (elsewhere the
# portable code runs). Without FMA and without contraction: each operation must round as the
# portable code's does, or the image would change.
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND CMAKE_SIZEOF_VOID_P EQUAL 8 AND
    CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(TetSpanMeltingCellsKernels.cxx TetSpanIntegratorKernels.cxx
    PROPERTIES COMPILE_OPTIONS "-mavx2;-ffp-contract=off")
  # Melting Cells' eight-lane kernels: AVX-512 implies FMA, which the no-contraction flag keeps
  # out of every product and sum. (GCC 12 warns of the undefined vectors inside its own AVX-512
  # intrinsics, _mm512_undefined_pd: not this file's variables; Clang has no such warning.)
  set(avx512_options -mavx512f -mavx512dq -mavx512vl -mavx512bw -ffp-contract=off
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  set_source_files_properties(TetSpanMeltingCellsKernels512.cxx
    PROPERTIES COMPILE_OPTIONS "${avx512_options}")
  target_compile_definitions(TetSpanCore PRIVATE TETSPAN_AVX2=1 TETSPAN_AVX512=1)
endif ()

# The core's private headers, for its own tests and benchmarks only (white-box tests of the
# Screen, the fill rule and the walk).
add_library(TetSpanCoreInternal INTERFACE)
target_include_directories(TetSpanCoreInternal INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(TetSpanCoreInternal INTERFACE TetSpanCore)
