# Test executables, one or more per folder (tests/<folder>/CMakeLists.txt). Labels: unit (fast, always),
# gl (OSMesa golden images), broad (needs ../shared/data/broad; registered only when it exists), headmotion (needs
# ../shared/data/headmotion, likewise).
find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(riftlab_tests_main STATIC support/tests_main.cpp)
target_include_directories(riftlab_tests_main PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(riftlab_tests_main PUBLIC Catch2::Catch2 riftlab_tracker)
target_compile_definitions(riftlab_tests_main PUBLIC
    RIFTLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RIFTLAB_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders"
    RIFTLAB_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
    RIFTLAB_BROAD_DIR="${RIFTLAB_BROAD_DIR}")

# riftlab_add_tests(NAME LABELS "unit;..." SOURCES ... LIBS ... [RESOURCE_LOCK name]): one Catch2 executable, each
# TEST_CASE a ctest test; tests with the same RESOURCE_LOCK never run at the same time (ctest -j).
function(riftlab_add_tests name)
    cmake_parse_arguments(T "" "RESOURCE_LOCK" "LABELS;SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE riftlab_tests_main riftlab_warnings ${T_LIBS})
    set(lock)
    if(T_RESOURCE_LOCK)
        set(lock RESOURCE_LOCK ${T_RESOURCE_LOCK})
    endif()
    catch_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" ${lock} DISCOVERY_TIMEOUT 60)
endfunction()

# The test folders mirror the source folders (tests/tracker/fusion tests tracker/fusion, ...); reliability and fuzz
# cut across them, support is the shared main and matchers.
foreach(folder tracker/fusion tracker/log tracker/predict tracker/dk1 render app reliability)
    add_subdirectory(${folder})
endforeach()
