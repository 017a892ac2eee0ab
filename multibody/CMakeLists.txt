# Generic multibody code, below robot and human: the URDF reader and the in-memory model it
# fills, the model-to-Simbody builder, joint servos, F/T and IMU sensors, mass centres and the
# Eigen <-> SimTK conversions.
add_library(duet_multibody
  src/urdf_model.cpp
  src/builder.cpp
  src/joint_servo.cpp
  src/sensors.cpp
  src/kinematics.cpp
  src/articulated_tree.cpp)
add_library(duet::multibody ALIAS duet_multibody)
target_include_directories(duet_multibody PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(duet_multibody
  PUBLIC duet_common ${Simbody_LIBRARIES} Eigen3::Eigen
  PRIVATE PkgConfig::URDFDOM)
duet_warnings(duet_multibody)
set_target_properties(duet_multibody PROPERTIES EXPORT_NAME multibody)
