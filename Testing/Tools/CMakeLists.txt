# Smoke tests of the command-line tools on the Blunt Fin at 64x64. The checks are done by
# tetspan_tools_check.py (real assertions on exit status, statistics and image metrics).
# vtk-bunyk opens an offscreen GLX window: scripts/run-tests.sh runs ctest under xvfb-run.
set(python /usr/bin/python3)
set(check "${CMAKE_CURRENT_SOURCE_DIR}/tetspan_tools_check.py")
set(out "${TETSPAN_TEST_OUTPUT_DIR}")
set(bluntfin
  --xyz "${TETSPAN_DATA_DIR}/bluntfinxyz.bin" --q "${TETSPAN_DATA_DIR}/bluntfinq.bin"
  --scalar Density --size 64x64 --view 0,0,0)

add_test(NAME TetSpanToolsRenderMidPoint
  COMMAND ${python} ${check} render "${out}/tools_bluntfin_midpoint.json" --min-intersections 1000
    -- $<TARGET_FILE:tetspan-render> ${bluntfin} --algorithm koyamada --sampling midpoint
    --repeat 2 --out "${out}/tools_bluntfin_midpoint.png"
    --stats "${out}/tools_bluntfin_midpoint.json")
add_test(NAME TetSpanToolsRenderExact
  COMMAND ${python} ${check} render "${out}/tools_bluntfin_exact.json" --min-intersections 1000
    -- $<TARGET_FILE:tetspan-render> ${bluntfin} --algorithm koyamada --sampling exact
    --out "${out}/tools_bluntfin_exact.png" --stats "${out}/tools_bluntfin_exact.json")
add_test(NAME TetSpanToolsRenderVTKBunyk
  COMMAND ${python} ${check} render "${out}/tools_bluntfin_vtk_bunyk.json" --vtk
    -- $<TARGET_FILE:tetspan-render> ${bluntfin} --algorithm vtk-bunyk
    --out "${out}/tools_bluntfin_vtk_bunyk.png" --stats "${out}/tools_bluntfin_vtk_bunyk.json")
# Melting Cells and Koyamada frame by frame in one process (tetspan_ratios.py's measurement).
add_test(NAME TetSpanToolsRenderInterleave
  COMMAND ${python} ${check} render "${out}/tools_bluntfin_interleave.json"
    --min-intersections 1000
    -- $<TARGET_FILE:tetspan-render> ${bluntfin} --algorithm mc --interleave koyamada --repeat 3
    --out "${out}/tools_bluntfin_interleave.png" --stats "${out}/tools_bluntfin_interleave.json")
# --orbit: the camera turned before each frame. Two frames turned by 30 degrees each end at the
# view (20, 60, 0) of the thesis's model, reached through Camera::Orbit directly: the same image
# up to rounding (float EXR, 1e-6), for the core and for VTK's ray caster; the view (20, -60, 0),
# the turn the other way, is far from it.
foreach(kind core vtk)
  if(kind STREQUAL "core")
    set(algorithm --algorithm koyamada --sampling exact)
    set(vtk_flag "")
  else()
    set(algorithm --algorithm vtk-bunyk)
    set(vtk_flag --vtk)
  endif()
  set(scene --xyz "${TETSPAN_DATA_DIR}/bluntfinxyz.bin" --q "${TETSPAN_DATA_DIR}/bluntfinq.bin"
    --scalar Density --size 64x64 ${algorithm})
  add_test(NAME TetSpanToolsRenderOrbit_${kind}
    COMMAND ${python} ${check} render "${out}/tools_orbit_${kind}.json" ${vtk_flag}
      -- $<TARGET_FILE:tetspan-render> ${scene} --view 20,0,0 --orbit 30 --repeat 2
      --out "${out}/tools_orbit_${kind}.exr" --stats "${out}/tools_orbit_${kind}.json")
  foreach(phi 60 -60)
    add_test(NAME TetSpanToolsRenderView_${kind}_${phi}
      COMMAND ${python} ${check} render "${out}/tools_view_${kind}_${phi}.json" ${vtk_flag}
        -- $<TARGET_FILE:tetspan-render> ${scene} --view 20,${phi},0
        --out "${out}/tools_view_${kind}_${phi}.exr" --stats "${out}/tools_view_${kind}_${phi}.json")
    set_tests_properties(TetSpanToolsRenderView_${kind}_${phi} PROPERTIES
      FIXTURES_SETUP TetSpanToolsView_${kind})
  endforeach()
  set_tests_properties(TetSpanToolsRenderOrbit_${kind} PROPERTIES
    FIXTURES_SETUP TetSpanToolsOrbit_${kind})
  add_test(NAME TetSpanToolsCompareOrbit_${kind}
    COMMAND ${python} ${check} compare-within $<TARGET_FILE:tetspan-compare>
      "${out}/tools_orbit_${kind}.exr" "${out}/tools_view_${kind}_60.exr" 1e-6)
  add_test(NAME TetSpanToolsCompareOrbitReversed_${kind}
    COMMAND ${python} ${check} compare-apart $<TARGET_FILE:tetspan-compare>
      "${out}/tools_orbit_${kind}.exr" "${out}/tools_view_${kind}_-60.exr" 0.01)
  set_tests_properties(TetSpanToolsCompareOrbit_${kind} TetSpanToolsCompareOrbitReversed_${kind}
    PROPERTIES FIXTURES_REQUIRED "TetSpanToolsOrbit_${kind};TetSpanToolsView_${kind}")
  set_tests_properties(TetSpanToolsRenderOrbit_${kind} TetSpanToolsRenderView_${kind}_60
    TetSpanToolsRenderView_${kind}_-60 TetSpanToolsCompareOrbit_${kind}
    TetSpanToolsCompareOrbitReversed_${kind} PROPERTIES LABELS "tools" TIMEOUT 300)
endforeach()

# A 32x32 image for the size-mismatch check.
add_test(NAME TetSpanToolsRenderSmall
  COMMAND ${python} ${check} render "${out}/tools_bluntfin_32.json"
    -- $<TARGET_FILE:tetspan-render> --xyz "${TETSPAN_DATA_DIR}/bluntfinxyz.bin"
    --q "${TETSPAN_DATA_DIR}/bluntfinq.bin" --size 32x32 --sampling equidistant:0.05
    --out "${out}/tools_bluntfin_32.png" --stats "${out}/tools_bluntfin_32.json")

add_test(NAME TetSpanToolsCompareSelf
  COMMAND ${python} ${check} compare-self $<TARGET_FILE:tetspan-compare>
    "${out}/tools_bluntfin_midpoint.png")
# MidPoint and Exact sampling of the same scene agree closely but not exactly.
add_test(NAME TetSpanToolsCompareMidPointExact
  COMMAND ${python} ${check} compare-close $<TARGET_FILE:tetspan-compare>
    "${out}/tools_bluntfin_midpoint.png" "${out}/tools_bluntfin_exact.png" 40)
add_test(NAME TetSpanToolsCompareSizeMismatch
  COMMAND ${python} ${check} compare-size $<TARGET_FILE:tetspan-compare>
    "${out}/tools_bluntfin_midpoint.png" "${out}/tools_bluntfin_32.png")

set_tests_properties(TetSpanToolsRenderMidPoint PROPERTIES FIXTURES_SETUP TetSpanToolsMidPoint)
set_tests_properties(TetSpanToolsRenderExact PROPERTIES FIXTURES_SETUP TetSpanToolsExact)
set_tests_properties(TetSpanToolsRenderSmall PROPERTIES FIXTURES_SETUP TetSpanToolsSmall)
set_tests_properties(TetSpanToolsCompareSelf PROPERTIES FIXTURES_REQUIRED TetSpanToolsMidPoint)
set_tests_properties(TetSpanToolsCompareMidPointExact PROPERTIES
  FIXTURES_REQUIRED "TetSpanToolsMidPoint;TetSpanToolsExact")
set_tests_properties(TetSpanToolsCompareSizeMismatch PROPERTIES
  FIXTURES_REQUIRED "TetSpanToolsMidPoint;TetSpanToolsSmall")
set_tests_properties(
  TetSpanToolsRenderMidPoint TetSpanToolsRenderExact TetSpanToolsRenderVTKBunyk
  TetSpanToolsRenderInterleave TetSpanToolsRenderSmall TetSpanToolsCompareSelf TetSpanToolsCompareMidPointExact
  TetSpanToolsCompareSizeMismatch
  PROPERTIES LABELS "tools" TIMEOUT 300)

# --refine: the Blunt Fin refined twice per axis (8x the tets) renders.
add_test(NAME TetSpanToolsRenderRefined
  COMMAND ${python} ${check} render "${out}/tools_bluntfin_refined.json" --min-intersections 1000
    -- $<TARGET_FILE:tetspan-render> ${bluntfin} --refine 2
    --out "${out}/tools_bluntfin_refined.png" --stats "${out}/tools_bluntfin_refined.json")

set_tests_properties(TetSpanToolsRenderRefined PROPERTIES LABELS "tools" TIMEOUT 300)

# --crop: a box around the whole mesh changes nothing (the same floats); the half x < 0.24 of the
# Blunt Fin is far from the whole image; inverted bounds are refused with a message.
set(crop_scene --xyz "${TETSPAN_DATA_DIR}/bluntfinxyz.bin" --q "${TETSPAN_DATA_DIR}/bluntfinq.bin"
  --scalar Density --size 64x64 --view 30,40,0 --algorithm koyamada --sampling exact)
foreach(crop none all half)
  if(crop STREQUAL "none")
    set(crop_flag "")
  elseif(crop STREQUAL "all")
    set(crop_flag --crop -100,100,-100,100,-100,100)
  else()
    set(crop_flag --crop -100,0.24,-100,100,-100,100)
  endif()
  add_test(NAME TetSpanToolsRenderCrop_${crop}
    COMMAND ${python} ${check} render "${out}/tools_crop_${crop}.json" --min-intersections 100
      -- $<TARGET_FILE:tetspan-render> ${crop_scene} ${crop_flag}
      --out "${out}/tools_crop_${crop}.exr" --stats "${out}/tools_crop_${crop}.json")
  set_tests_properties(TetSpanToolsRenderCrop_${crop} PROPERTIES
    FIXTURES_SETUP TetSpanToolsCrop LABELS "tools" TIMEOUT 300)
endforeach()
add_test(NAME TetSpanToolsCompareCropAll
  COMMAND ${python} ${check} compare-within $<TARGET_FILE:tetspan-compare>
    "${out}/tools_crop_all.exr" "${out}/tools_crop_none.exr" 0)
add_test(NAME TetSpanToolsCompareCropHalf
  COMMAND ${python} ${check} compare-apart $<TARGET_FILE:tetspan-compare>
    "${out}/tools_crop_half.exr" "${out}/tools_crop_none.exr" 0.01)
add_test(NAME TetSpanToolsCropInverted
  COMMAND $<TARGET_FILE:tetspan-render> ${crop_scene} --crop 0,1,1,0,0,1)
set_tests_properties(TetSpanToolsCropInverted PROPERTIES LABELS "tools"
  PASS_REGULAR_EXPRESSION "--crop must be XMIN,XMAX")
set_tests_properties(TetSpanToolsCompareCropAll TetSpanToolsCompareCropHalf PROPERTIES
  FIXTURES_REQUIRED TetSpanToolsCrop LABELS "tools" TIMEOUT 300)
