add_executable(duet main.cpp cmd_render.cpp progress.cpp)
target_link_libraries(duet PRIVATE duet_experiments duet_human duet_render CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
duet_warnings(duet)
target_sources(duet PRIVATE cmd_sweep.cpp cmd_protocol.cpp cmd_plot.cpp cmd_report.cpp)  # experiments commands

# duet report runs python/duet_analysis with the interpreter found here: Debian's, where the
# analysis's packages install (python/README.md), before whatever python3 comes first on PATH;
# -DPython3_EXECUTABLE=... chooses another. The package is read from the source tree, else from
# its installed copy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter for the analysis")
endif()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(DUET_PYTHON ${Python3_EXECUTABLE})
else()
  set(DUET_PYTHON "")
  message(STATUS "duet: no Python 3 interpreter found; `duet report` will say so")
endif()
target_compile_definitions(duet PRIVATE
  DUET_PYTHON_EXECUTABLE="${DUET_PYTHON}"
  DUET_SOURCE_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python"
  DUET_INSTALL_PYTHON_DIR="${CMAKE_INSTALL_FULL_DATADIR}/duet/python")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/duet_analysis DESTINATION ${CMAKE_INSTALL_DATADIR}/duet/python
        PATTERN __pycache__ EXCLUDE)
