# Prediction (paper sec. 7): pose history, Savitzky-Golay filters, predictors; and the Tracker facade.
target_sources(riftlab_tracker PRIVATE savitzky_golay.cpp pose_history.cpp predictor.cpp ../tracker.cpp)
