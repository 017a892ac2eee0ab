add_library(duet_experiments
  src/standing.cpp
  src/bench.cpp
  src/trial.cpp
  src/trial_cues.cpp
  src/robot_recorder.cpp
  src/follower_recorder.cpp
  src/step_matching.cpp
  src/trial_geometry.cpp
  src/trial_events.cpp
  src/timeseries.cpp
  src/trial_outputs.cpp
  src/trial_folder.cpp
  src/columns.cpp
  src/steps.cpp
  src/provenance.cpp
  src/config.cpp
  src/config_keys.cpp
  src/config_listing.cpp
  src/config_footsteps.cpp
  src/metrics.cpp
  src/metrics_channels.cpp
  src/metrics_comfort.cpp
  src/metrics_confidence.cpp
  src/metrics_json.cpp
  src/signal_helpers.cpp
  src/sweep.cpp
  src/sweep_folder.cpp
  src/slurm.cpp
  src/slurm_status.cpp
  src/protocol.cpp
  src/protocol_population.cpp
  src/questionnaire.cpp
  src/interrupt.cpp)
add_library(duet::experiments ALIAS duet_experiments)
target_include_directories(duet_experiments PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# SHA-256 of the model file in summary.json's provenance (OpenSSL's EVP digest, Debian's libssl-dev).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(duet_experiments PUBLIC duet_coupling PRIVATE nlohmann_json::nlohmann_json yaml-cpp
                      OpenSSL::Crypto)
# summary.json's duet_version when the CLI has not set it (tests that run trials in-process).
set_property(SOURCE src/provenance.cpp APPEND PROPERTY COMPILE_DEFINITIONS DUET_PROJECT_VERSION="${PROJECT_VERSION}")
duet_warnings(duet_experiments)
set_target_properties(duet_experiments PROPERTIES EXPORT_NAME experiments)
