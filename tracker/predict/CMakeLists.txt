# Prediction (paper sec. 7): pose history, Savitzky-Golay filters, predictors.
add_library(riftlab_tracker_predict STATIC savitzky_golay.cpp pose_history.cpp predictor.cpp)
riftlab_tracker_defaults(riftlab_tracker_predict)
