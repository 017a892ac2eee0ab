add_executable(duet main.cpp cmd_render.cpp progress.cpp)
target_link_libraries(duet PRIVATE duet_experiments duet_human duet_render CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
duet_warnings(duet)
target_sources(duet PRIVATE cmd_sweep.cpp cmd_protocol.cpp cmd_plot.cpp)  # experiments commands
