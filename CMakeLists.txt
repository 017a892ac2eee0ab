cmake_minimum_required(VERSION 3.20)
project(duet VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(DUET_BUILD_TESTS "Build duet's tests" ON)
# -DDUET_SANITIZE=address,undefined and -DDUET_FUZZ=ON (docs/reliability.md).
include(cmake/DuetHardening.cmake)

include(GNUInstallDirs)
set(DUET_MODEL_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/duet/models)

# The four packages the design names, plus the well-kept helpers (Debian packages only).
find_package(Simbody 3.7 REQUIRED CONFIG)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom tinyxml console_bridge)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

function(duet_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
endfunction()

# Header-only facts every module shares (the input-error type).
add_library(duet_common INTERFACE)
add_library(duet::common ALIAS duet_common)
set_target_properties(duet_common PROPERTIES EXPORT_NAME common)
target_include_directories(duet_common INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Debian builds Simbody without NDEBUG, and SimTK::CacheEntryInfo's layout depends on it
# (StateImpl.h): every translation unit that includes Simbody must leave NDEBUG undefined,
# or inline State code corrupts memory.
target_compile_options(duet_common INTERFACE -UNDEBUG)

add_subdirectory(multibody)
add_subdirectory(robot)
add_subdirectory(human)
add_subdirectory(coupling)
add_subdirectory(experiments)
add_subdirectory(render)
add_subdirectory(mujoco_twin)  # duet bench's MuJoCo side
add_subdirectory(cli)

if(DUET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(python)  # the study's analyses (pytest, ctest label python)
endif()
if(DUET_FUZZ)
  add_subdirectory(tests/fuzz)  # libFuzzer harnesses (scripts/fuzz.sh)
endif()

# ---- install: libraries, headers, CLI, models and a CMake package ----
install(DIRECTORY common/include/ multibody/include/ robot/include/ human/include/ coupling/include/
                  experiments/include/ render/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES robot/models/reemc.urdf DESTINATION ${DUET_MODEL_INSTALL_DIR})
install(TARGETS duet_common duet_multibody duet_robot duet_human duet_coupling duet_experiments duet_render
        EXPORT duetTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS duet RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT duetTargets NAMESPACE duet:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/duet)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/duetConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/duetConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/duet)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/duetConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/duetConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/duetConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/duet)
