# riftlab_base: what every part of riftlab shares and that belongs to none of them: Expected<T> / Error
# (base/expected.hpp). Header-only, the standard library only.
add_library(riftlab_base INTERFACE)
target_include_directories(riftlab_base INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(riftlab_base INTERFACE cxx_std_20)
