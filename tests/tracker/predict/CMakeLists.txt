# Prediction, sim, neck/torso and Tracker tests. Unit tests are fast; the BROAD acceptance bounds carry
# the label broad and are registered only when the data is there.
riftlab_add_tests(predict_tests LABELS "unit"
    SOURCES test_savitzky_golay.cpp test_pose_history.cpp test_predictor.cpp test_body.cpp test_sim.cpp test_trajectory.cpp
            test_tracker.cpp
    LIBS riftlab_tracker)

if(RIFTLAB_HAVE_BROAD)
    riftlab_add_tests(predict_broad_tests LABELS "broad"
        SOURCES test_broad_prediction.cpp
        LIBS riftlab_tracker riftlab_log)
else()
    message(STATUS "riftlab: predict_broad_tests left out (no BROAD data at ${RIFTLAB_BROAD_DIR})")
endif()
