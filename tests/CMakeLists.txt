find_package(GTest REQUIRED)
find_package(mujoco REQUIRED)  # independent engine, tests only
include(GoogleTest)
pkg_check_modules(DUET_TEST_LIBPNG REQUIRED IMPORTED_TARGET libpng)

set(DUET_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# duet_test(<name> LABEL unit|sim|cli [CLI] [LIBS <target>...]): the one way to register a test.
# <name>.cpp is a GoogleTest file; every TEST in it becomes a ctest test with the label:
#   unit  fast checks of laws, models and parsers (`ctest -L unit`: well under a minute)
#   sim   simulated trials, walks and the coupled follower (seconds to a minute per file)
#   cli   runs the built `duet` executable (CLI marks the dependency on it)
#   slurm submits to a running Slurm (scripts/local-slurm.sh start); fails when there is none
#   visual  the live view in Simbody's Visualizer under Xvfb (xvfb; ffmpeg's x11grab)
# (python/CMakeLists.txt adds the analysis package's tests with the label python.)
# Tests include "support/duet_test_support.h" for what they share.
function(duet_test name)
  cmake_parse_arguments(T "CLI" "LABEL" "LIBS" ${ARGN})
  if(NOT T_LABEL MATCHES "^(unit|sim|cli|slurm|visual)$")
    message(FATAL_ERROR "duet_test(${name}): LABEL must be unit, sim, cli, slurm or visual")
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE duet_experiments GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    DUET_TEST_DATA="${DUET_TEST_DATA}" DUET_CLI="$<TARGET_FILE:duet>")
  if(T_CLI)
    add_dependencies(${name} duet)
  endif()
  duet_warnings(${name})
  if(T_LABEL STREQUAL "slurm")
    # One local Slurm node: its tests take turns (ctest -j2 would share the node's CPUs).
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${T_LABEL} RESOURCE_LOCK slurm)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${T_LABEL})
  endif()
endfunction()

# Models, kinematics, sensors and the laws, each against an oracle.
duet_test(test_model_facts LABEL unit)
duet_test(test_builder_vs_mujoco LABEL unit LIBS mujoco::mujoco)
duet_test(test_mujoco_twin LABEL sim LIBS duet_mujoco_twin)
duet_test(test_kinematics LABEL unit)
duet_test(test_sensors LABEL unit)
duet_test(test_footsteps LABEL unit)
duet_test(test_preview_control LABEL unit)
duet_test(test_leg_ik LABEL unit)
duet_test(test_leading LABEL unit)
duet_test(test_config LABEL unit)
duet_test(test_upper_body LABEL unit)
duet_test(test_upper_body_reemc LABEL unit)
duet_test(test_open_posture LABEL unit)
duet_test(test_human_anthropometry LABEL unit)
duet_test(test_follower LABEL unit)
duet_test(test_questionnaire LABEL unit)
# The test calls GL itself, and duet_render keeps OSMesa private, so it links OSMesa too.
duet_test(test_render_offscreen LABEL unit LIBS duet_render PkgConfig::OSMESA)

# Simulations: standing, walking, the controllers on the robot, the follower, trials, metrics.
duet_test(test_standing LABEL sim)
duet_test(test_walking LABEL sim)
duet_test(test_stabilizer LABEL sim)
duet_test(test_upper_body_coupled LABEL sim)
duet_test(test_partner LABEL sim)
duet_test(test_coupled_dynamics LABEL sim)
duet_test(test_contact_state LABEL sim)
duet_test(test_trial LABEL sim CLI)
duet_test(test_metrics LABEL unit)
duet_test(test_metrics_sim LABEL sim)
duet_test(test_render_scene LABEL sim LIBS duet_render)

# The executable end to end: bad input, the follower's model export, sweeps, the protocol,
# plots (python/duet_analysis) and rendering (ffmpeg, ffprobe).
duet_test(test_bad_input LABEL cli CLI LIBS nlohmann_json::nlohmann_json)
duet_test(test_human_body LABEL cli CLI)
duet_test(test_sweep LABEL cli CLI)
duet_test(test_protocol LABEL cli CLI)
duet_test(test_plot LABEL cli CLI)
duet_test(test_cli_outputs LABEL cli CLI LIBS nlohmann_json::nlohmann_json)
duet_test(test_render_cli LABEL cli CLI LIBS PkgConfig::DUET_TEST_LIBPNG nlohmann_json::nlohmann_json)
# duet trial --visualize: Simbody's Visualizer window under Xvfb, screenshots by x11grab.
duet_test(test_visualize LABEL visual CLI LIBS PkgConfig::DUET_TEST_LIBPNG nlohmann_json::nlohmann_json)
# Sweeps and protocols through sbatch on a real (local, one-node) Slurm.
duet_test(test_slurm LABEL slurm CLI)
# Injected faults: a diverging simulation in a trial and in a sweep (docs/reliability.md).
duet_test(test_faults LABEL cli CLI)
# Interrupted runs (SIGINT, SIGTERM) and a full disk (a small tmpfs: root) (docs/reliability.md).
duet_test(test_interrupt LABEL cli CLI)

# A downstream project finds the installed package and links against it.
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_check
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_install.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600 LABELS cli)
