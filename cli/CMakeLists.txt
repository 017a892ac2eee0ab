add_executable(duet main.cpp)
target_link_libraries(duet PRIVATE duet_experiments duet_human duet_render CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
duet_warnings(duet)
