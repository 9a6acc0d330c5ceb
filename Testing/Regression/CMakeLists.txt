# Images held to stored references: the standard scenes (Blunt Fin, Combustor, LOX Post, SPX;
# MidPoint and Equidistant at view V1, Exact at V4; 240x240) rendered by every algorithm and
# memory variant through tetspan-render must match Data/Baseline/Reference to 1e-6 per float
# channel. `tetspan_image_matrix.py render` / `compare` run the full matrix (both views, 240 and
# 600, every sampling mode) for a change's A/B.
add_test(NAME TestTetSpanReferenceImages
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/tetspan_image_matrix.py" check
    --bin $<TARGET_FILE:tetspan-render> --compare $<TARGET_FILE:tetspan-compare>
    --refs "${TETSPAN_BASELINE_DIR}/Reference" --out "${TETSPAN_TEST_OUTPUT_DIR}/reference"
    --jobs 2)
set_tests_properties(TestTetSpanReferenceImages PROPERTIES LABELS "renderers;regression"
  TIMEOUT 900)
