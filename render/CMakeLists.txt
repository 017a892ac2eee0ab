# Headless rendering: OSMesa context, the renderer (Simbody decorations -> shaded frames),
# PNG (libpng) and MP4 (ffmpeg CLI) output; and the live view (Simbody's Visualizer, live_view.h).
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
# The overlay's font (Debian's fonts-dejavu-core).
find_file(DUET_FONT_FILE DejaVuSans.ttf
  PATHS /usr/share/fonts/truetype/dejavu /usr/share/fonts/TTF /usr/share/fonts/dejavu
  NO_DEFAULT_PATH REQUIRED)

add_library(duet_render
  src/offscreen_context.cpp
  src/capture.cpp
  src/meshes.cpp
  src/font.cpp
  src/renderer.cpp
  src/camera.cpp
  src/lighting.cpp
  src/floor_shadows.cpp
  src/items.cpp
  src/overlay.cpp
  src/video.cpp
  src/live_view.cpp)
add_library(duet::render ALIAS duet_render)
target_include_directories(duet_render PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(duet_render PUBLIC duet_common ${Simbody_LIBRARIES})
# Debian's libOSMesa exports the GL API itself (glClear, glReadPixels, ...): no -lGL needed.
target_link_libraries(duet_render PRIVATE PkgConfig::OSMESA PkgConfig::LIBPNG PkgConfig::FREETYPE)
target_compile_definitions(duet_render PRIVATE DUET_FONT_FILE="${DUET_FONT_FILE}")
# Where the live view finds simbody-visualizer (Debian: .../simbody/libexec).
list(GET Simbody_VIZ_DIR 0 DUET_SIMBODY_VIZ_DIR)
set_property(SOURCE src/live_view.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  DUET_SIMBODY_VIZ_DIR="${DUET_SIMBODY_VIZ_DIR}")
duet_warnings(duet_render)
set_target_properties(duet_render PROPERTIES EXPORT_NAME render)
