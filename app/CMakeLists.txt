# riftlab (build/bin/riftlab): the application, one library per folder, each linking only the folders below it
# (the order scripts/ci/include_graph.py checks):
#   common < config < sources < plot < eval < ui | platform < demo < commands < cli < main.cpp
# The math lives in riftlab_tracker, the drawing in riftlab_render.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(RIFTLAB_IMGUI REQUIRED IMPORTED_TARGET imgui)

foreach(folder common config sources plot eval ui platform demo commands cli)
    add_subdirectory(${folder})
endforeach()

add_executable(riftlab main.cpp)
target_link_libraries(riftlab PRIVATE riftlab_app_cli riftlab_warnings)
