# Gyro calibration (eq. 4), magnetometer hard / soft iron, the on-line hard-iron fit.
add_library(riftlab_tracker_calibration STATIC gyro_calibration.cpp mag_calibration.cpp online_hard_iron.cpp)
riftlab_tracker_defaults(riftlab_tracker_calibration)
