# The MuJoCo twin of the coupled standing scene and MuJoCo's own humanoid, for `duet bench`'s
# side-by-side figures. Only the CLI and the tests link it: robot, human, coupling and
# experiments do not depend on MuJoCo.
find_package(mujoco REQUIRED)
# MuJoCo's humanoid (Debian's libmujoco-samples), the machine's calibration; "" if absent.
find_file(DUET_MUJOCO_HUMANOID humanoid.xml PATHS /usr/share/mujoco/model/humanoid NO_DEFAULT_PATH)
if(NOT DUET_MUJOCO_HUMANOID)
  set(DUET_MUJOCO_HUMANOID "")
  message(STATUS "duet: no MuJoCo humanoid.xml (libmujoco-samples); duet bench will say so")
endif()

add_library(duet_mujoco_twin src/mjcf_writer.cpp src/twin.cpp)
target_include_directories(duet_mujoco_twin PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(duet_mujoco_twin PUBLIC duet_experiments PRIVATE mujoco::mujoco)
target_compile_definitions(duet_mujoco_twin PRIVATE DUET_MUJOCO_HUMANOID="${DUET_MUJOCO_HUMANOID}")
duet_warnings(duet_mujoco_twin)
