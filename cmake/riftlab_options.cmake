# Warnings and sanitizers, linked PRIVATE by every riftlab target (never global add_definitions).
add_library(riftlab_warnings INTERFACE)
target_compile_options(riftlab_warnings INTERFACE -Wall -Wextra -Wshadow)

# Fuzzing (tests/fuzz, docs/reliability.md): clang's libFuzzer. Every library gets coverage instrumentation
# (fuzzer-no-link) and ASan+UBSan; only the fuzz executables link the libFuzzer driver (-fsanitize=fuzzer).
if(RIFTLAB_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "RIFTLAB_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ "
                            "-DCMAKE_C_COMPILER=clang (or the 'fuzz' preset)")
    endif()
    if(NOT RIFTLAB_SANITIZE)
        set(RIFTLAB_SANITIZE "address,undefined")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(RIFTLAB_SANITIZE)
    message(STATUS "riftlab: sanitizers ${RIFTLAB_SANITIZE}")
    add_compile_options(-fsanitize=${RIFTLAB_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=${RIFTLAB_SANITIZE})
endif()

# Where the BROAD data is, for tests and benchmarks (never copied into the tree).
if(EXISTS "${RIFTLAB_BROAD_DIR}/README.md")
    set(RIFTLAB_HAVE_BROAD ON)
    message(STATUS "riftlab: BROAD data found at ${RIFTLAB_BROAD_DIR}")
else()
    set(RIFTLAB_HAVE_BROAD OFF)
    message(STATUS "riftlab: no BROAD data at ${RIFTLAB_BROAD_DIR}: the tests that need it are left out")
endif()
