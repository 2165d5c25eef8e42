cmake_minimum_required(VERSION 3.25)
project(emdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(EMDEM_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
# -fno-math-errno: sqrt without errno side effects, so the contact loop vectorises
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG -fno-math-errno")
if(EMDEM_NATIVE)
  string(APPEND CMAKE_CXX_FLAGS_RELEASE " -march=native")
endif()
add_compile_options(-Wall -Wextra)
# AddressSanitizer and UndefinedBehaviorSanitizer for the whole build (CI runs the tests so);
# any report ends the test that made it
option(EMDEM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(EMDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets of the readers (fuzz/, clang only; scripts/fuzz.sh): coverage for the
# fuzzer and the two sanitizers in every library they link
option(EMDEM_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang)" OFF)
if(EMDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "EMDEM_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

option(EMDEM_PYTHON "Build the Python module emdem._engine (python/engine.cpp, below)" ON)
# position-independent code, so the libraries link into the Python module too; no semantic
# interposition, so that calls within a library still inline as in an executable
if(EMDEM_PYTHON AND NOT EMDEM_SANITIZE AND NOT EMDEM_FUZZ)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
# voro++ (Debian voro++-dev) ships no CMake or pkg-config file
find_path(VORO_INCLUDE_DIR voro++/voro++.hh REQUIRED)
find_library(VORO_LIBRARY voro++ REQUIRED)

# The layers, lowest first. Each folder of src/emdem is one library that links only the layer
# before it (and through it the ones below); tests/test_layers fails on an include that points
# to a later layer.
set(EMDEM_LAYERS core util model geometry engine electric pack rigs io scenario)
set(below "")
foreach(layer IN LISTS EMDEM_LAYERS)
  file(GLOB layer_sources CONFIGURE_DEPENDS src/emdem/${layer}/*.cpp)
  if(layer_sources)
    add_library(emdem_${layer} STATIC ${layer_sources})
    set(scope PUBLIC)
  else()
    add_library(emdem_${layer} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(emdem_${layer} ${scope} src)
  if(below)
    target_link_libraries(emdem_${layer} ${scope} emdem_${below})
  endif()
  set(below ${layer})
endforeach()
target_link_libraries(emdem_core PUBLIC OpenMP::OpenMP_CXX fmt::fmt)
target_link_libraries(emdem_util PUBLIC tomlplusplus::tomlplusplus ZLIB::ZLIB)
target_link_libraries(emdem_electric PUBLIC Eigen3::Eigen)
target_include_directories(emdem_pack SYSTEM PRIVATE ${VORO_INCLUDE_DIR})
target_link_libraries(emdem_pack PUBLIC ${VORO_LIBRARY})
# everything, for the CLI and the tests
add_library(emdem_lib INTERFACE)
target_link_libraries(emdem_lib INTERFACE emdem_scenario)

add_executable(emdem apps/emdem/main.cpp)
target_link_libraries(emdem PRIVATE emdem_lib CLI11::CLI11)
# what `emdem --version` reports: the version, the commit the build came from and its flags
execute_process(COMMAND git describe --always --dirty WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE EMDEM_GIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT EMDEM_GIT)
  set(EMDEM_GIT "unknown")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" EMDEM_BUILD_UPPER)
target_compile_definitions(emdem PRIVATE EMDEM_VERSION="${PROJECT_VERSION}" EMDEM_GIT="${EMDEM_GIT}"
  EMDEM_FLAGS="${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${EMDEM_BUILD_UPPER}} native=${EMDEM_NATIVE}")

# The Python module emdem._engine (python/engine.cpp), written beside the readers in
# python/emdem so that `import emdem` finds it, for Debian's /usr/bin/python3, when Debian's
# pybind11 and the Python headers are there (scripts/bootstrap.sh installs them). Not in the
# sanitizer and fuzz builds: a module built so cannot be loaded by a plain interpreter.
if(EMDEM_PYTHON AND NOT EMDEM_SANITIZE AND NOT EMDEM_FUZZ)
  set(PYTHON_EXECUTABLE /usr/bin/python3)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    pybind11_add_module(_engine python/engine.cpp)
    target_link_libraries(_engine PRIVATE emdem_lib)
    set_target_properties(_engine PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_SOURCE_DIR}/python/emdem)
  else()
    message(WARNING "pybind11-dev missing: the Python module emdem._engine is left out (scripts/bootstrap.sh installs it)")
  endif()
endif()

# emdem-lammps (apps/emdem-lammps, docs/lammps.md): emdem's network on a LAMMPS run over MPI
# ranks, solved with hypre; built when Debian's liblammps-dev, an MPI and libhypre-dev are there
# (scripts/bootstrap.sh installs them), left out otherwise and in the sanitizer builds (MPI and
# LAMMPS are not built with the sanitizers)
option(EMDEM_LAMMPS "Build emdem-lammps when LAMMPS, MPI and hypre are found" ON)
if(EMDEM_LAMMPS AND NOT EMDEM_FUZZ AND NOT EMDEM_SANITIZE)
  find_package(MPI QUIET COMPONENTS CXX)
  find_package(LAMMPS CONFIG QUIET)
  find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre)
  find_library(HYPRE_LIBRARY HYPRE)
  if(MPI_CXX_FOUND AND LAMMPS_FOUND AND HYPRE_INCLUDE_DIR AND HYPRE_LIBRARY)
    add_executable(emdem-lammps apps/emdem-lammps/main.cpp apps/emdem-lammps/config.cpp
                   apps/emdem-lammps/gather.cpp apps/emdem-lammps/par_network.cpp)
    target_include_directories(emdem-lammps SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
    target_link_libraries(emdem-lammps PRIVATE emdem_lib LAMMPS::lammps MPI::MPI_CXX ${HYPRE_LIBRARY})
    set(EMDEM_HAVE_LAMMPS_DRIVER ON)
  else()
    message(STATUS "emdem-lammps left out: it needs liblammps-dev, an MPI and libhypre-dev (scripts/bootstrap.sh installs them)")
  endif()
endif()

option(EMDEM_TESTS "Build the tests" ON)
if(EMDEM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EMDEM_TESTS OR EMDEM_FUZZ)
  add_subdirectory(fuzz)
endif()

