# Run at build time (cmake -P) by the riftlab_man target: one man page per command, from its --help (help2man):
# riftlab.1.gz, riftlab-<sub>.1.gz for each subcommand `riftlab --help` lists, riftlab-<sub>-<subsub>.1.gz for theirs
# (riftlab eval orientation: riftlab-eval-orientation.1.gz), and riftlab-bench.1.gz. The subcommands are read from
# the help text, so a new subcommand gets its page without editing this file.
# Every page also gets FILES, ENVIRONMENT, DEVICE ACCESS (the udev step), EXAMPLES and SEE ALSO (every other page)
# from cmake/riftlab_man_sections.cmake, through a help2man include file per page (wrappers/PAGE.h2m).
# Inputs: RIFTLAB (executable), RIFTLAB_BENCH (optional), HELP2MAN, GZIP, VERSION, OUT_DIR, UDEV_RULE.
file(REMOVE_RECURSE ${OUT_DIR})
file(MAKE_DIRECTORY ${OUT_DIR}/wrappers)
include(${CMAKE_CURRENT_LIST_DIR}/riftlab_man_sections.cmake)
if(NOT UDEV_RULE)
    message(FATAL_ERROR "riftlab_manpages.cmake: UDEV_RULE is not set")
endif()
string(REPLACE "%UDEV_RULE%" "${UDEV_RULE}" riftlab_man_common "${riftlab_man_common}")

# The include file of one page: the common sections, its examples, SEE ALSO naming every other page.
function(riftlab_man_include page out_file)
    set(examples "${riftlab_man_examples_generic}")
    if(DEFINED riftlab_man_examples_${page})
        set(examples "${riftlab_man_examples_${page}}")
    endif()
    set(see_also "")
    foreach(other IN LISTS riftlab_page_names)
        if(NOT other STREQUAL page)
            string(REPLACE "-" [=[\-]=] other_roff "${other}")
            if(see_also)
                string(APPEND see_also ",\n")
            endif()
            string(APPEND see_also [=[\fB]=] "${other_roff}" [=[\fR(1)]=])
        endif()
    endforeach()
    file(WRITE ${out_file} "${riftlab_man_common}[EXAMPLES]\n${examples}[SEE ALSO]\n${see_also}\n.PP\n"
         [=[The full documentation: \fI/usr/share/doc/riftlab/README.md\fR and \fI/usr/share/doc/riftlab/docs/\fR.]=]
         "\n")
endfunction()

# help2man names the page after the program it runs, so each subcommand runs through a wrapper of that name.
function(riftlab_man page program command_words description)
    set(wrapper ${OUT_DIR}/wrappers/${page})
    riftlab_man_include(${page} ${wrapper}.h2m)
    string(REPLACE ";" " " words "${command_words}")
    file(WRITE ${wrapper} "#!/bin/sh\nexec \"${program}\" ${words} \"$@\"\n")
    file(CHMOD ${wrapper} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
         WORLD_EXECUTE)
    execute_process(COMMAND ${HELP2MAN} --no-info --version-string=${VERSION} "--name=${description}"
                            --include=${wrapper}.h2m --output=${OUT_DIR}/${page}.1 ${wrapper}
                    RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "help2man failed for '${page}' (exit ${rc}): ${err}")
    endif()
    execute_process(COMMAND ${GZIP} -9nf ${OUT_DIR}/${page}.1 RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "gzip failed for ${page}.1")
    endif()
endfunction()

# The pages for `<command_words> --help` and the subcommands it lists (CLI11's "Subcommands:" block), recursively,
# appended to riftlab_pages as PAGE|WORDS (words ","-separated)|DESCRIPTION; the pages are made once all are known.
function(riftlab_man_tree page command_words description)
    string(REPLACE ";" "," words "${command_words}")
    list(APPEND riftlab_pages "${page}|${words}|${description}")
    execute_process(COMMAND ${RIFTLAB} ${command_words} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "'riftlab ${command_words} --help' failed (exit ${rc})")
    endif()
    string(REGEX REPLACE ".*\nSubcommands:\n" "" block "${help}")
    if(NOT block STREQUAL help)
        string(REGEX REPLACE "\n\n.*" "" block "${block}")
        string(REPLACE ";" "," block "${block}")  # CMake lists split at ";": a description keeps its sense with ","
        string(REPLACE "\n" ";" lines "${block}")
        foreach(line IN LISTS lines)
            if(line MATCHES "^  ([a-z][a-z0-9-]*) +(.+)$")
                set(sub ${CMAKE_MATCH_1})
                string(STRIP "${CMAKE_MATCH_2}" sub_description)
                riftlab_man_tree(${page}-${sub} "${command_words};${sub}" "${sub_description}")
            endif()
        endforeach()
    endif()
    set(riftlab_pages "${riftlab_pages}" PARENT_SCOPE)
endfunction()

set(riftlab_pages "")
riftlab_man_tree(riftlab "" "head tracking for the Oculus Rift DK1, and the lab to tune it")
set(riftlab_page_names "")
foreach(entry IN LISTS riftlab_pages)
    string(REGEX REPLACE "\\|.*" "" name "${entry}")
    list(APPEND riftlab_page_names ${name})
endforeach()
if(RIFTLAB_BENCH)
    list(APPEND riftlab_page_names riftlab-bench)
endif()
foreach(entry IN LISTS riftlab_pages)
    string(REGEX MATCH "^([^|]*)\\|([^|]*)\\|(.*)$" _ "${entry}")
    set(name "${CMAKE_MATCH_1}")
    set(description "${CMAKE_MATCH_3}")
    string(REPLACE "," ";" words "${CMAKE_MATCH_2}")
    riftlab_man(${name} ${RIFTLAB} "${words}" "${description}")
endforeach()
if(RIFTLAB_BENCH)
    riftlab_man(riftlab-bench ${RIFTLAB_BENCH} "" "riftlab's benchmarks (run them on Release builds)")
endif()
file(WRITE ${OUT_DIR}/stamp "")
