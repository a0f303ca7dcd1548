# Neck model (eq. 13), torso model (eqs. 14-16) and the double-integration baseline.
target_sources(riftlab_tracker PRIVATE neck_model.cpp torso_model.cpp)
