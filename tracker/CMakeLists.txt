# riftlab_tracker: the pure, deterministic core. Eigen only: no hidapi, GL, threads, clocks, file IO or logging.
# One static library per folder, listing that folder's files; riftlab_tracker links them all (what callers link).
function(riftlab_tracker_defaults target)
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
    target_compile_features(${target} PUBLIC cxx_std_20)
    target_link_libraries(${target} PUBLIC riftlab_base Eigen3::Eigen PRIVATE riftlab_warnings)
endfunction()

foreach(area body calibration dk1 emulator fusion predict sim)
    add_subdirectory(${area})
endforeach()

# The Tracker facade (tracker.hpp): filter, display orientation, pose history, predictor, neck and torso models.
add_library(riftlab_tracker_facade STATIC tracker.cpp)
riftlab_tracker_defaults(riftlab_tracker_facade)
target_link_libraries(riftlab_tracker_facade PUBLIC riftlab_tracker_fusion riftlab_tracker_predict
                                                    riftlab_tracker_body)

add_subdirectory(eval)  # runs the filter and the facade over logs

add_library(riftlab_tracker INTERFACE)
target_link_libraries(riftlab_tracker INTERFACE riftlab_tracker_facade riftlab_tracker_body
    riftlab_tracker_calibration riftlab_tracker_dk1 riftlab_tracker_emulator riftlab_tracker_eval
    riftlab_tracker_fusion riftlab_tracker_predict riftlab_tracker_sim)

# Edges: logs on disk (zlib) and the DK1 over hidapi (threads). Separate targets so the core stays pure.
add_subdirectory(log)
add_subdirectory(hid)
