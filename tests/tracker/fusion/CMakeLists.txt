riftlab_add_tests(riftlab_fusion_tests LABELS "unit"
    SOURCES test_fusion.cpp test_calibration.cpp test_orientation_eval.cpp test_display.cpp)
# `eval stability` against the truth: properties of the measurement on simulated heads.
riftlab_add_tests(riftlab_stability_eval_tests LABELS "unit" SOURCES test_stability_eval.cpp)
if(RIFTLAB_HAVE_BROAD)
    riftlab_add_tests(riftlab_fusion_broad_tests LABELS "broad" SOURCES test_fusion_broad.cpp LIBS riftlab_log)
else()
    message(STATUS "riftlab: BROAD data not found at ${RIFTLAB_BROAD_DIR}; fusion accuracy tests not registered")
endif()
