# footfall._core: the compiled whole-body tick, built by scikit-build-core (pyproject.toml).
#
# Eigen comes from the cmeel-eigen wheel and nanobind from its wheel (both build
# requirements); DAQP's C solver from its source distribution on PyPI, fetched with pip at
# configure time. Nothing of theirs is kept in this repository.
cmake_minimum_required(VERSION 3.18)
project(footfall_core LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)

# cmeel's chatter on stderr (its optional argcomplete) is shown only if the command fails.
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m cmeel cmake
  OUTPUT_VARIABLE CMEEL_PREFIX OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_VARIABLE CMEEL_ERROR RESULT_VARIABLE CMEEL_RESULT)
if(NOT CMEEL_RESULT EQUAL 0)
  message(FATAL_ERROR "python -m cmeel cmake failed: ${CMEEL_ERROR}")
endif()
# One prefix per cmeel.prefix on Python's path, ':'-separated.
string(REPLACE ":" ";" CMEEL_PREFIXES "${CMEEL_PREFIX}")
list(PREPEND CMAKE_PREFIX_PATH ${CMEEL_PREFIXES})
find_package(Eigen3 3.4 CONFIG REQUIRED)

execute_process(
  COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_VARIABLE nanobind_ROOT OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
find_package(nanobind CONFIG REQUIRED)

# The build machine's instruction set by default (AVX2 and FMA where it has them), since
# footfall is built where it runs; a wheel for other machines sets e.g. x86-64.
set(FOOTFALL_CORE_ARCH "native" CACHE STRING "-march of footfall._core and DAQP")

# DAQP's sdist holds its complete C solver (csrc/); pip prepares its metadata with
# setuptools and Cython, which are build requirements for that reason.
set(DAQP_VERSION 0.11.0)
set(DAQP_DIR "${CMAKE_BINARY_DIR}/_daqp/daqp-${DAQP_VERSION}")
if(NOT EXISTS "${DAQP_DIR}/csrc/src/daqp.c")
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -m pip download "daqp==${DAQP_VERSION}" --no-binary :all:
            --no-deps --no-build-isolation --disable-pip-version-check --quiet
            -d "${CMAKE_BINARY_DIR}/_daqp"
    COMMAND_ERROR_IS_FATAL ANY)
  file(ARCHIVE_EXTRACT INPUT "${CMAKE_BINARY_DIR}/_daqp/daqp-${DAQP_VERSION}.tar.gz"
       DESTINATION "${CMAKE_BINARY_DIR}/_daqp")
endif()
file(GLOB DAQP_SOURCES "${DAQP_DIR}/csrc/src/*.c")
add_library(daqp STATIC ${DAQP_SOURCES})
target_include_directories(daqp PUBLIC "${DAQP_DIR}/csrc/include")
# DAQP's own flags (its setup.py), for the same instruction set
target_compile_options(daqp PRIVATE -O3 -fassociative-math -fno-signed-zeros -fno-trapping-math
                                    "-march=${FOOTFALL_CORE_ARCH}")
set_target_properties(daqp PROPERTIES POSITION_INDEPENDENT_CODE ON)

nanobind_add_module(_core NB_STATIC src/core/module.cpp src/core/wbc.cpp src/core/daqp_qp.cpp
                    src/core/bind_reduced.cpp src/core/walking.cpp src/core/running.cpp
                    src/core/running_preview.cpp src/core/joystick.cpp
                    src/core/point_mass.cpp src/core/quaternion.cpp src/core/rigid_body.cpp
                    src/core/whole_body_qp.cpp src/core/constraint_attractor.cpp
                    src/core/bind_whole_body.cpp src/core/polynomial.cpp
                    src/core/swing.cpp)
# The reduced models' ticks round as NumPy's element-wise operations do (no fused
# multiply-adds), so that a run does not depend on which of them computed a tick; so do the
# constraint attractors' bounds, which a caller may compare with its own (3.9)–(3.12), and the
# polynomials that the reduced models evaluate.
set_source_files_properties(src/core/walking.cpp src/core/running.cpp
                            src/core/running_preview.cpp src/core/joystick.cpp
                            src/core/point_mass.cpp
                            src/core/constraint_attractor.cpp src/core/polynomial.cpp
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_link_libraries(_core PRIVATE Eigen3::Eigen daqp)
# Pinocchio's algorithms are compiled from the `pin` wheel's headers (and Boost's, from its
# cmeel-boost dependency), not linked from its library: that library was built for another
# instruction set, and its data structures' layout follows Eigen's alignment for it. The
# definitions are those Pinocchio's CMake package gives its users (its joint variant needs
# Boost.MPL lists of 30 types); its package is not used, since it would link the library.
find_path(PINOCCHIO_INCLUDE_DIR pinocchio/algorithm/aba.hpp PATHS ${CMEEL_PREFIXES}
          PATH_SUFFIXES include NO_DEFAULT_PATH REQUIRED)
find_path(BOOST_INCLUDE_DIR boost/variant.hpp PATHS ${CMEEL_PREFIXES} PATH_SUFFIXES include
          NO_DEFAULT_PATH REQUIRED)
set_source_files_properties(src/core/rigid_body.cpp PROPERTIES
  INCLUDE_DIRECTORIES "${PINOCCHIO_INCLUDE_DIR};${BOOST_INCLUDE_DIR}"
  COMPILE_DEFINITIONS "BOOST_MPL_LIMIT_LIST_SIZE=30;BOOST_MPL_LIMIT_VECTOR_SIZE=30;BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS;BOOST_FUSION_INVOKE_MAX_ARITY=12")
target_compile_definitions(_core PRIVATE FOOTFALL_DAQP_VERSION="${DAQP_VERSION}")
target_compile_options(_core PRIVATE -O3 "-march=${FOOTFALL_CORE_ARCH}")
install(TARGETS _core LIBRARY DESTINATION footfall)
