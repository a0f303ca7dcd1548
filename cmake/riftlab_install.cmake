# Installing riftlab (cmake --install BUILD [--prefix P]) and packaging it (cpack -G DEB; scripts/package.sh).
# Layout under the prefix (GNUInstallDirs):
#   bin/riftlab, bin/riftlab-bench
#   share/riftlab/{shaders,assets}    found at run time as <executable>/../share/riftlab (render/data_dir.hpp)
#   lib/udev/rules.d/70-riftlab-dk1.rules   (RIFTLAB_UDEV_RULE; udev reads /usr/lib and /usr/local/lib/udev/rules.d;
#                                           below 73: systemd applies uaccess in 73-seat-late.rules)
#   share/doc/riftlab/                README.md, docs/, copyright, changelog.gz
#   share/man/man1/riftlab.1.gz, riftlab-<subcommand>[-<subcommand>].1.gz, riftlab-bench.1.gz (help2man, when found)
include(GNUInstallDirs)
# `install` / cpack's preinstall step do not build `all` (the 140-odd test targets): scripts/package.sh builds what
# is installed (riftlab, riftlab-bench, riftlab_man, riftlab_changelog) and packages it.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

# --- riftlab --version: the version and the git revision, regenerated at every build, rewritten only on change ---
find_package(Git QUIET)
set(RIFTLAB_VERSION_CPP ${PROJECT_BINARY_DIR}/generated/riftlab_version.cpp)
set(riftlab_version_cmd ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION}
    -DGIT=${GIT_EXECUTABLE} -DOUT=${RIFTLAB_VERSION_CPP} -P ${PROJECT_SOURCE_DIR}/cmake/riftlab_version.cmake)
execute_process(COMMAND ${riftlab_version_cmd})  # so the file exists before the first build
add_custom_target(riftlab_version BYPRODUCTS ${RIFTLAB_VERSION_CPP} COMMAND ${riftlab_version_cmd}
                  COMMENT "riftlab --version: git revision" VERBATIM)
target_sources(riftlab PRIVATE ${RIFTLAB_VERSION_CPP})
add_dependencies(riftlab riftlab_version)

# --- man pages from --help (help2man), one per subcommand; skipped with a message when help2man is missing ---
# Off by default in sanitizer and fuzz builds (they are not installed, and need not run riftlab while building).
set(riftlab_man_default ON)
if(RIFTLAB_SANITIZE OR RIFTLAB_FUZZ)
    set(riftlab_man_default OFF)
endif()
option(RIFTLAB_MAN_PAGES "Generate man pages from --help with help2man (skipped when help2man is not found)"
       ${riftlab_man_default})
set(RIFTLAB_MAN_DIR ${PROJECT_BINARY_DIR}/man)
if(RIFTLAB_MAN_PAGES)
    find_program(RIFTLAB_HELP2MAN help2man)
    find_program(RIFTLAB_GZIP gzip)
    if(NOT RIFTLAB_HELP2MAN OR NOT RIFTLAB_GZIP)
        message(STATUS "riftlab: help2man or gzip not found: no man pages are built or installed "
                       "(apt-get install help2man, or scripts/setup.sh)")
    else()
        set(bench_arg "")
        if(TARGET riftlab-bench)
            set(bench_arg -DRIFTLAB_BENCH=$<TARGET_FILE:riftlab-bench>)
        endif()
        add_custom_command(
            OUTPUT ${RIFTLAB_MAN_DIR}/stamp
            COMMAND ${CMAKE_COMMAND} -DRIFTLAB=$<TARGET_FILE:riftlab> ${bench_arg} -DHELP2MAN=${RIFTLAB_HELP2MAN}
                    -DGZIP=${RIFTLAB_GZIP} -DVERSION=${PROJECT_VERSION} -DOUT_DIR=${RIFTLAB_MAN_DIR}
                    -DUDEV_RULE=${RIFTLAB_UDEV_RULE} -P ${PROJECT_SOURCE_DIR}/cmake/riftlab_manpages.cmake
            DEPENDS riftlab $<$<TARGET_EXISTS:riftlab-bench>:riftlab-bench>
                    ${PROJECT_SOURCE_DIR}/cmake/riftlab_manpages.cmake ${PROJECT_SOURCE_DIR}/cmake/riftlab_man_sections.cmake
            COMMENT "Generating man pages from --help (help2man)"
            VERBATIM)
        add_custom_target(riftlab_man ALL DEPENDS ${RIFTLAB_MAN_DIR}/stamp)
        install(DIRECTORY ${RIFTLAB_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1.gz"
                PATTERN wrappers EXCLUDE)
    endif()
endif()

# --- files ---
install(TARGETS riftlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET riftlab-bench)
    install(TARGETS riftlab-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/riftlab/shaders)
install(DIRECTORY assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/riftlab/assets PATTERN udev EXCLUDE)
install(FILES assets/udev/${RIFTLAB_UDEV_RULE} DESTINATION lib/udev/rules.d)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
# Debian's copyright and changelog.gz (policy 12.5, 12.7); the changelog's date honours SOURCE_DATE_EPOCH.
string(TIMESTAMP RIFTLAB_CHANGELOG_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
set(RIFTLAB_MAINTAINER "riftlab maintainers <maintainers@users.noreply.riftlab.example>")
configure_file(cmake/debian/changelog.in ${PROJECT_BINARY_DIR}/debian/changelog @ONLY)
add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/debian/changelog.gz
                   COMMAND gzip -9n -c ${PROJECT_BINARY_DIR}/debian/changelog
                           > ${PROJECT_BINARY_DIR}/debian/changelog.gz
                   DEPENDS ${PROJECT_BINARY_DIR}/debian/changelog VERBATIM)
add_custom_target(riftlab_changelog ALL DEPENDS ${PROJECT_BINARY_DIR}/debian/changelog.gz)
install(FILES cmake/debian/copyright ${PROJECT_BINARY_DIR}/debian/changelog.gz DESTINATION ${CMAKE_INSTALL_DOCDIR})

# --- cpack -G DEB: riftlab_<version>_amd64.deb, dependencies from the binaries (dpkg-shlibdeps) ---
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME riftlab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${RIFTLAB_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "head tracking and stereo rendering for the Oculus Rift DK1")
# The extended description: cpack puts the summary first and indents these lines; an empty line becomes " .".
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "riftlab reads an Oculus Rift DK1 over USB HID, estimates and predicts the head
orientation (LaValle et al., ICRA 2014) and renders a distortion-corrected
stereo test scene, in a window or headless (OSMesa), with a tuning UI. Without
a headset it runs on a built-in DK1 emulator fed by a simulated head.

This package installs the riftlab and riftlab-bench programs, their shaders
and scene, man pages, and a udev rule (70-riftlab-dk1.rules) that gives the
user at the seat and the plugdev group access to the DK1. After installing,
replug the DK1 and run `riftlab info`: it names the DK1's hidraw node and
says whether it opens, and what to do when it does not.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Loaded with dlopen (app/platform/osmesa_context.cpp), so dpkg-shlibdeps does not see it: named here, merged with
# the computed dependencies.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libosmesa6")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS udev)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_SOURCE_DIR}/cmake/debian/postinst
    ${PROJECT_SOURCE_DIR}/cmake/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
    WORLD_READ WORLD_EXECUTE)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/package)
include(CPack)
