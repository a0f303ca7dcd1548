# riftlab_app_platform: where the GL context comes from (OSMesa headless, GLFW window) and the ImGui renderer backend on
# riftlab's glad loader, and the desktop window's drawing thread. riftlab_render never includes anything from here.
pkg_check_modules(RIFTLAB_PLATFORM_OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(RIFTLAB_PLATFORM_IMGUI REQUIRED IMPORTED_TARGET imgui)

add_library(riftlab_app_platform STATIC osmesa_context.cpp window.cpp imgui_gl_backend.cpp overlay_demo.cpp
            desktop_thread.cpp)
target_include_directories(riftlab_app_platform PUBLIC ${PROJECT_SOURCE_DIR})
# libOSMesa is opened at run time (osmesa_context.cpp), not linked: only its header is used here. The package
# depends on libosmesa6 by name (cmake/riftlab_install.cmake), as dpkg-shlibdeps cannot see a dlopen.
target_include_directories(riftlab_app_platform PRIVATE ${RIFTLAB_PLATFORM_OSMESA_INCLUDE_DIRS})
target_link_libraries(riftlab_app_platform PUBLIC riftlab_app_common riftlab_render PkgConfig::RIFTLAB_PLATFORM_IMGUI
                      Threads::Threads PRIVATE ${CMAKE_DL_LIBS} riftlab_warnings)
if(RIFTLAB_WITH_GLFW)
    find_package(glfw3 3.3 REQUIRED)
    target_link_libraries(riftlab_app_platform PUBLIC glfw)
    target_compile_definitions(riftlab_app_platform PUBLIC RIFTLAB_HAVE_GLFW)
    # app/common/keys.hpp's GLFW codes against GLFW's own (compile-time checks only).
    target_sources(riftlab_app_platform PRIVATE keys_glfw.cpp)
endif()
