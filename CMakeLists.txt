cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED
  HINTS ${DEAL_II_DIR} ../ ../../ $ENV{DEAL_II_DIR})

if(NOT CMAKE_BUILD_TYPE AND NOT DEAL_II_BUILD_TYPE MATCHES "^Debug$")
  # Release by default: the physics runs are long and the tests compare numbers,
  # not assertions. Configure with -DCMAKE_BUILD_TYPE=Debug for assertion checks.
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release" FORCE)
endif()

deal_ii_initialize_cached_variables()
project(ferroslosh CXX)

foreach(_feature P4EST TRILINOS MPI)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR
      "ferroslosh needs deal.II configured with DEAL_II_WITH_${_feature}=ON "
      "(Debian's libdeal.ii-dev is). Found deal.II at ${DEAL_II_PATH} without it.")
  endif()
endforeach()

file(GLOB_RECURSE FERROSLOSH_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/source/*.cc)
list(REMOVE_ITEM FERROSLOSH_SOURCES ${CMAKE_SOURCE_DIR}/source/main.cc)

# The particle scenes (chapter 4) run Debian's LAMMPS in-process through its
# C library interface (library.h; LAMMPS::lammps brings its include directory
# and LAMMPS_SMALLBIG; LAMMPS_LIB_MPI declares lammps_open on a communicator).
# Without it (-DFERROSLOSH_WITH_LAMMPS=OFF) the field, flow and harvester
# scenes build alone and a particle scene stops with a message.
option(FERROSLOSH_WITH_LAMMPS
  "Build the particle scenes (chapter 4) with LAMMPS' C library" ON)
if(FERROSLOSH_WITH_LAMMPS)
  find_package(LAMMPS QUIET)
  if(NOT TARGET LAMMPS::lammps)
    message(FATAL_ERROR
      "FERROSLOSH_WITH_LAMMPS=ON needs LAMMPS' C library (Debian: lammps "
      "liblammps-dev; contrib/setup installs them). Configure with "
      "-DFERROSLOSH_WITH_LAMMPS=OFF to build without the particle scenes.")
  endif()
else()
  foreach(_file particle_study particle_study_checkpoint particle_study_report
      particle_ladder)
    list(REMOVE_ITEM FERROSLOSH_SOURCES
      ${CMAKE_SOURCE_DIR}/source/particles/${_file}.cc)
  endforeach()
  message(STATUS "ferroslosh: built without LAMMPS, no particle scenes")
endif()

add_library(ferroslosh-lib STATIC ${FERROSLOSH_SOURCES})
target_include_directories(ferroslosh-lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(ferroslosh-lib PRIVATE
  FERROSLOSH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(FERROSLOSH_WITH_LAMMPS)
  target_compile_definitions(ferroslosh-lib PUBLIC FERROSLOSH_WITH_LAMMPS
    PRIVATE LAMMPS_LIB_MPI)
  target_link_libraries(ferroslosh-lib LAMMPS::lammps)
endif()
# CHOLMOD (SuiteSparse, a dependency of Debian's deal.II): the supernodal
# Cholesky factorisations of the condensed field (FieldCondensation).
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
target_include_directories(ferroslosh-lib PRIVATE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(ferroslosh-lib ${CHOLMOD_LIBRARY})
deal_ii_setup_target(ferroslosh-lib)

add_executable(harvester ${CMAKE_SOURCE_DIR}/source/main.cc)
target_link_libraries(harvester ferroslosh-lib)
deal_ii_setup_target(harvester)

enable_testing()
add_subdirectory(tests)
add_subdirectory(benchmarks)
