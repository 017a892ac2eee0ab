# The follower's anthropometry (de Leva 1996 segment parameters); the body builds on it.
add_library(duet_human
  src/anthropometry.cpp
  src/body.cpp
  src/kinematics.cpp
  src/balance.cpp
  src/perception.cpp
  src/speech.cpp
  src/follower.cpp)
add_library(duet::human ALIAS duet_human)
target_include_directories(duet_human PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(duet_human PUBLIC duet_multibody)
# Where AnthropometryTable::deLeva1996() looks when DUET_DATA_DIR is unset: the source tree
# first (build-tree runs need no install), then the install prefix.
target_compile_definitions(duet_human PRIVATE
  DUET_SOURCE_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  DUET_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/duet/data")
duet_warnings(duet_human)

install(FILES data/anthropometry_deleva1996.csv DESTINATION ${CMAKE_INSTALL_DATADIR}/duet/data)
set_target_properties(duet_human PROPERTIES EXPORT_NAME human)
