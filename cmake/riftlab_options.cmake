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

# Shared data sets, for tests and benchmarks (never copied into the tree): HAVE_VAR is ON when DIR/README.md exists.
function(riftlab_find_data have_var dir what)
    if(EXISTS "${dir}/README.md")
        set(${have_var} ON PARENT_SCOPE)
        message(STATUS "riftlab: ${what} found at ${dir}")
    else()
        set(${have_var} OFF PARENT_SCOPE)
        message(STATUS "riftlab: no ${what} at ${dir}: the tests that need it are left out")
    endif()
endfunction()
riftlab_find_data(RIFTLAB_HAVE_BROAD "${RIFTLAB_BROAD_DIR}" "BROAD data")
# The head-orientation traces for `sim --trajectory`.
riftlab_find_data(RIFTLAB_HAVE_HEADMOTION "${RIFTLAB_HEADMOTION_DIR}" "head-motion traces")
