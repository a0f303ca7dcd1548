# Simulated head and DK1 sensors (deterministic, seeded).
add_library(riftlab_tracker_sim STATIC random.cpp head_motion.cpp imu_model.cpp trajectory.cpp)
riftlab_tracker_defaults(riftlab_tracker_sim)
