# Neck model (eq. 13), torso model (eqs. 14-16) and the double-integration baseline.
add_library(riftlab_tracker_body STATIC neck_model.cpp torso_model.cpp)
riftlab_tracker_defaults(riftlab_tracker_body)
