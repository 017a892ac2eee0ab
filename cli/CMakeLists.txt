add_executable(duet main.cpp cmd_walk.cpp cmd_render.cpp progress.cpp)
target_link_libraries(duet PRIVATE duet_experiments duet_human duet_render duet_mujoco_twin CLI11::CLI11 nlohmann_json::nlohmann_json yaml-cpp)
duet_warnings(duet)
target_sources(duet PRIVATE cmd_sweep.cpp cmd_protocol.cpp cmd_status.cpp cmd_plot.cpp cmd_report.cpp python_child.cpp cmd_config.cpp)  # experiments commands

# duet --version: the project's version and the commit the build was configured from
# (`git describe --always --dirty` at configure time; "unknown" without git or outside a
# checkout). Only main.cpp sees it, so a new commit recompiles one file after reconfiguring.
set(DUET_GIT_COMMIT "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE duet_git_describe RESULT_VARIABLE duet_git_result
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(duet_git_result EQUAL 0 AND NOT duet_git_describe STREQUAL "")
    set(DUET_GIT_COMMIT "${duet_git_describe}")
  endif()
endif()
set_property(SOURCE main.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             DUET_VERSION="${PROJECT_VERSION}" DUET_GIT_COMMIT="${DUET_GIT_COMMIT}")

# duet report and duet plot run python/duet_analysis (python_child.cpp) with the interpreter found here: Debian's, where the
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
