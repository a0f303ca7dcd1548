# Warnings and sanitizers, linked PRIVATE by every riftlab target (never global add_definitions).
add_library(riftlab_warnings INTERFACE)
target_compile_options(riftlab_warnings INTERFACE -Wall -Wextra -Wshadow)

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
