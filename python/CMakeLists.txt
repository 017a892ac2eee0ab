# The study's analyses (python/duet_analysis), tested with pytest under ctest (label python):
#   ctest -L python
# Debian's interpreter, where python3-pandas, -scipy, -statsmodels, -matplotlib and -pytest install
# (scripts/install-deps.sh), is preferred over whatever python3 comes first on PATH (a pyenv or venv
# one lacks them); pass -DPython3_EXECUTABLE=/path/to/python3 to choose another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python 3 interpreter for the analysis tests")
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "duet: no Python 3 interpreter found; the python_analysis test is not registered")
  return()
endif()

add_test(NAME python_analysis
         COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_analysis PROPERTIES
  LABELS python
  TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;DUET_CLI=$<TARGET_FILE:duet>")
