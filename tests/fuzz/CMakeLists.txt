# libFuzzer harnesses (-DDUET_FUZZ=ON, clang; cmake/DuetHardening.cmake): one executable per
# reader, fuzz_<name>, seeded from corpus/<name>/. scripts/fuzz.sh builds and runs them.
set(DUET_FUZZ_HARNESSES urdf config footsteps grid sweep_json metrics_json)
foreach(name IN LISTS DUET_FUZZ_HARNESSES)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE duet_experiments)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  duet_warnings(fuzz_${name})
endforeach()
list(TRANSFORM DUET_FUZZ_HARNESSES PREPEND fuzz_ OUTPUT_VARIABLE duet_fuzz_targets)
add_custom_target(fuzzers DEPENDS ${duet_fuzz_targets})
