# nao_coop_native: ONE pybind11 module (the closure, the chain's dynamics, the study's paths, the
# control cycle, the integrator and the torque distribution), installed into the install
# space's site-packages; nao_coop_kinematics and nao_coop_dynamics import it. Its C++ is split
# into translation units of about equal cost, so that make compiles them in parallel.
cmake_minimum_required(VERSION 3.16)
project(nao_coop_native LANGUAGES CXX)

find_package(ament_cmake REQUIRED)
find_package(ament_cmake_python REQUIRED)  # ament_get_python_install_dir
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)

# The venv's wheels: pybind11, and Pinocchio, Eigen, Boost and proxsuite under each
# site-packages' cmeel.prefix (the pin, cmeel-eigen and proxsuite wheels); a ROS install or
# CMAKE_PREFIX_PATH works too.
execute_process(
  COMMAND "${Python3_EXECUTABLE}" -m pybind11 --cmakedir
  OUTPUT_VARIABLE pybind11_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
execute_process(
  COMMAND "${Python3_EXECUTABLE}" -c
    "import os, sys; print(';'.join(p + '/cmeel.prefix' for p in sys.path if p and os.path.isdir(p + '/cmeel.prefix')))"
  OUTPUT_VARIABLE cmeel_prefixes OUTPUT_STRIP_TRAILING_WHITESPACE)
list(APPEND CMAKE_PREFIX_PATH ${cmeel_prefixes})
find_package(pybind11 3 CONFIG REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
find_path(PINOCCHIO_INCLUDE_DIR pinocchio/multibody.hpp REQUIRED)
find_library(PINOCCHIO_LIBRARY pinocchio_default REQUIRED)
find_path(BOOST_INCLUDE_DIR boost/serialization/serialization.hpp REQUIRED)
find_library(BOOST_SERIALIZATION_LIBRARY boost_serialization REQUIRED)
find_path(PROXSUITE_INCLUDE_DIR proxsuite/proxqp/dense/dense.hpp REQUIRED)

# Release flags as the setuptools build had them: -O2, no debug info, portable code (no
# -march=native: the build may run on another machine than the study).
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -g0 -DNDEBUG")
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Three object libraries, each with its own precompiled header: parsing Pinocchio's headers costs
# about 9 s of CPU per unit, pybind11's a few, so each is parsed once per build, not once per unit.
# The costliest units first in each list (make starts them in this order).
set(core_pinocchio  # the chain's mathematics on Pinocchio, no Python
  src/core/dynamics.cpp
  src/core/closure.cpp
  src/core/model_text.cpp
  src/core/path_evaluation.cpp
  src/core/pair_path.cpp
  src/core/pair_control.cpp
  src/core/integrator.cpp
  src/core/control_cycle.cpp
  src/core/chain.cpp)
set(core_eigen  # the torque distribution: Eigen and proxsuite, no Pinocchio
  src/core/distribution_rows_dynamic.cpp
  src/core/scheme_minors.cpp
  src/core/distribution_qp.cpp
  src/core/torque_distribution.cpp)
set(bindings  # pybind11, no Pinocchio
  src/bindings/bind_chain.cpp
  src/bindings/bind_closure.cpp
  src/bindings/bind_distribution.cpp
  src/bindings/bind_enums.cpp
  src/bindings/bind_pair.cpp
  src/bindings/module.cpp)

function(native_part name header)
  add_library(${name} OBJECT ${ARGN})
  target_include_directories(${name} SYSTEM PRIVATE
    ${PINOCCHIO_INCLUDE_DIR} ${BOOST_INCLUDE_DIR} ${PROXSUITE_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE Eigen3::Eigen pybind11::headers Python3::Module)
  target_compile_definitions(${name} PRIVATE
    PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
    BOOST_MPL_LIMIT_LIST_SIZE=30
    BOOST_MPL_LIMIT_VECTOR_SIZE=30
    BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS
    BOOST_FUSION_INVOKE_MAX_ARITY=12)
  target_compile_options(${name} PRIVATE -fwrapv -Wno-deprecated-declarations)
  target_precompile_headers(${name} PRIVATE ${header})
  set_target_properties(${name} PROPERTIES
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
endfunction()
native_part(native_core_pinocchio <pinocchio/multibody.hpp> ${core_pinocchio})
native_part(native_core_eigen <Eigen/Dense> ${core_eigen})
native_part(native_bindings <pybind11/numpy.h> ${bindings})

pybind11_add_module(nao_coop_native MODULE NO_EXTRAS
  $<TARGET_OBJECTS:native_core_pinocchio>
  $<TARGET_OBJECTS:native_core_eigen>
  $<TARGET_OBJECTS:native_bindings>)
target_link_libraries(nao_coop_native PRIVATE ${PINOCCHIO_LIBRARY} ${BOOST_SERIALIZATION_LIBRARY})
set_target_properties(nao_coop_native PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  # the installed module finds libpinocchio_default and libboost_serialization where it was linked
  INSTALL_RPATH_USE_LINK_PATH ON)

# into the install space's site-packages (colcon's environment hook puts it on PYTHONPATH)
ament_get_python_install_dir(python_install_dir)
install(TARGETS nao_coop_native LIBRARY DESTINATION "${python_install_dir}")

ament_package()
