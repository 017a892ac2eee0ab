# libFuzzer harnesses (-DDUET_FUZZ=ON, clang; cmake/DuetHardening.cmake): one executable per
# reader, fuzz_<name>, seeded from corpus/<name>/. scripts/fuzz.sh builds and runs them.
# Each links the lowest library that holds its reader, so that it builds (and can run) early.
function(duet_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  duet_warnings(fuzz_${name})
  set_property(GLOBAL APPEND PROPERTY DUET_FUZZ_TARGETS fuzz_${name})
endfunction()

duet_fuzzer(urdf LIBS duet_multibody)
# The footstep reader alone (experiments/src/config_footsteps.cpp needs only the robot's types).
duet_fuzzer(footsteps SOURCES ${PROJECT_SOURCE_DIR}/experiments/src/config_footsteps.cpp
            LIBS duet_robot yaml-cpp)
target_include_directories(fuzz_footsteps PRIVATE ${PROJECT_SOURCE_DIR}/experiments/include
                           ${PROJECT_SOURCE_DIR}/coupling/include ${PROJECT_SOURCE_DIR}/human/include)
duet_fuzzer(config LIBS duet_experiments)
duet_fuzzer(grid LIBS duet_experiments)
duet_fuzzer(sweep_json LIBS duet_experiments)
duet_fuzzer(metrics_json LIBS duet_experiments)

get_property(duet_fuzz_targets GLOBAL PROPERTY DUET_FUZZ_TARGETS)
add_custom_target(fuzzers DEPENDS ${duet_fuzz_targets})
