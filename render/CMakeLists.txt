# Headless rendering (OSMesa); the full renderer builds on OffscreenContext.
add_library(duet_render
  src/offscreen_context.cpp)
add_library(duet::render ALIAS duet_render)
target_include_directories(duet_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(duet_render PUBLIC duet_common)
# Debian's libOSMesa exports the GL API itself (glClear, glReadPixels, ...): no -lGL needed.
target_link_libraries(duet_render PRIVATE PkgConfig::OSMESA)
duet_warnings(duet_render)
set_target_properties(duet_render PROPERTIES EXPORT_NAME render)
