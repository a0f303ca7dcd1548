# Simulated head and DK1 sensors (deterministic, seeded).
target_sources(riftlab_tracker PRIVATE random.cpp head_motion.cpp imu_model.cpp trajectory.cpp)
