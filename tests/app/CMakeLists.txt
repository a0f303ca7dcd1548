# App tests: config file (round trip, every validation error), progress bar, --source parsing.
riftlab_add_tests(riftlab_app_tests LABELS "unit"
    SOURCES test_config.cpp test_progress.cpp
    LIBS riftlab_app_config)
