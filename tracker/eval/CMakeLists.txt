# Evaluation runners and metrics (pure: sequences in memory, no file IO): orientation, prediction and position
# (paper secs. 7-8), stability of the shown view.
add_library(riftlab_tracker_eval STATIC orientation_eval.cpp prediction_eval.cpp position_eval.cpp stability_eval.cpp)
riftlab_tracker_defaults(riftlab_tracker_eval)
target_link_libraries(riftlab_tracker_eval PUBLIC riftlab_tracker_facade riftlab_tracker_fusion riftlab_tracker_predict
                                                  riftlab_tracker_body)
