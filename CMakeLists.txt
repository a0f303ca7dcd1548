cmake_minimum_required(VERSION 3.25)
project(riftlab VERSION 0.1.0 LANGUAGES C CXX)

# One place for the language standard and the build defaults.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(RIFTLAB_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(RIFTLAB_BUILD_BENCH "Build riftlab-bench" ON)
option(RIFTLAB_GL_TESTS "Build the OSMesa golden-image tests (ctest label gl)" ON)
option(RIFTLAB_WITH_GLFW "Build the windowed demo (GLFW)" ON)
option(RIFTLAB_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(RIFTLAB_SANITIZE "" CACHE STRING "Sanitizers for every target: '', 'address,undefined' or 'thread'")
set(RIFTLAB_BROAD_DIR "${PROJECT_SOURCE_DIR}/../shared/data/broad" CACHE PATH
    "BROAD recordings (CC BY 4.0); tests and benchmarks that need them are registered only when it exists")
set(RIFTLAB_HEADMOTION_DIR "${PROJECT_SOURCE_DIR}/../shared/data/headmotion" CACHE PATH
    "Head-orientation traces (Nasrabadi et al. 2019, MIT); the test that needs them is registered only when it exists")

include(cmake/riftlab_options.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)

# The DK1 udev rule (assets/udev/): numbered below 73 because systemd applies TAG+="uaccess" in 73-seat-late.rules.
# Installed under this name; riftlab info and the permission error name it.
set(RIFTLAB_UDEV_RULE 70-riftlab-dk1.rules)
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/assets/udev/${RIFTLAB_UDEV_RULE})
    message(FATAL_ERROR "riftlab: assets/udev/${RIFTLAB_UDEV_RULE} is missing")
endif()

add_subdirectory(base)
add_subdirectory(tracker)
add_subdirectory(render)
add_subdirectory(app)
if(RIFTLAB_BUILD_BENCH)
    add_subdirectory(bench)
endif()
include(cmake/riftlab_install.cmake)  # cmake --install, man pages, --version's git revision, cpack -G DEB
if(RIFTLAB_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(RIFTLAB_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
