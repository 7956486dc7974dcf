# The test suite, in the style of deal.II's user test suite (DESIGN.md):
#   harvester/NAME.prm  + NAME.output   a scene run by the harvester executable
#   <area>/NAME.cc      + NAME.output   a small program linked to ferroslosh-lib
#   NAME.mpirun=N.output                the same, run on N MPI ranks
# Each run's screen output is compared with the stored .output by numdiff
# (deal.II's run_test.sh: absolute 1e-6, relative 1e-8); outputs print the
# compared figures in units that make them O(1e-3 ... 1e3).
# Regenerate a stored output with contrib/regenerate_test_output and check it
# against the analytical value before committing.

set(TEST_LIBRARIES ferroslosh-lib)
# CI machines run as root; Open MPI refuses that unless told.
set(DEAL_II_MPIEXEC_PREFLAGS --allow-run-as-root --oversubscribe)
set(TEST_TARGET harvester)
include_directories(${CMAKE_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR})

# The serial and the N-rank variants of a test program share one
# executable, and each builds it before running: under ctest -j one can
# start it while another relinks it ("Text file busy", seen once in CI on
# 2026-12-17). A lock per program keeps its variants apart (the .prm tests
# run the harvester, built before ctest starts).
function(ferroslosh_lock_variants)
  file(GLOB _outputs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
    ${CMAKE_CURRENT_SOURCE_DIR}/*.mpirun=*.output)
  get_filename_component(_area ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  foreach(_output ${_outputs})
    string(REGEX REPLACE "\\.mpirun=.*$" "" _name ${_output})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.cc)
      foreach(_variant release debug)
        file(GLOB _variants RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/${_name}.mpirun=*.output)
        set(_tests "${_area}/${_name}.${_variant}")
        foreach(_v ${_variants})
          string(REGEX REPLACE "^.*\\.(mpirun=[0-9]+)\\.output$" "\\1" _n ${_v})
          list(APPEND _tests "${_area}/${_name}.${_n}.${_variant}")
        endforeach()
        foreach(_test ${_tests})
          if(TEST "${_test}")
            set_tests_properties("${_test}" PROPERTIES RESOURCE_LOCK ${_name})
          endif()
        endforeach()
      endforeach()
    endif()
  endforeach()
endfunction()

# A build without LAMMPS has no particle scenes: their tests are disabled
# (ctest lists them as not run), not failed.
function(ferroslosh_disable_lammps_tests _pattern)
  if(NOT FERROSLOSH_WITH_LAMMPS)
    get_filename_component(_area ${CMAKE_CURRENT_SOURCE_DIR} NAME)
    file(GLOB _outputs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
      ${CMAKE_CURRENT_SOURCE_DIR}/${_pattern}.output)
    foreach(_output ${_outputs})
      string(REGEX REPLACE "\\.output$" "" _name ${_output})
      foreach(_variant release debug)
        if(TEST "${_area}/${_name}.${_variant}")
          set_tests_properties("${_area}/${_name}.${_variant}" PROPERTIES
            DISABLED TRUE)
        endif()
      endforeach()
    endforeach()
  endif()
endfunction()

foreach(_area harvester core magnetic interface sloshing coupling particles)
  add_subdirectory(${_area})
endforeach()

# Tests that need a script around the executable.
find_program(PYTHON_WITH_VTK /usr/bin/python3)
set(_scripts ${CMAKE_CURRENT_SOURCE_DIR}/scripts)
add_test(NAME scripts/bad_input_exit_status
  COMMAND bash ${_scripts}/bad_input_exit_status.sh $<TARGET_FILE:harvester>
          ${CMAKE_CURRENT_SOURCE_DIR}/inputs)
add_test(NAME scripts/vtu_readback
  COMMAND ${PYTHON_WITH_VTK} ${_scripts}/vtu_readback.py $<TARGET_FILE:harvester>
          ${CMAKE_CURRENT_SOURCE_DIR}/inputs/vtu_readback.prm)
add_test(NAME scripts/magnet_pair_serial_vs_mpi
  COMMAND bash ${_scripts}/serial_vs_mpi.sh $<TARGET_FILE:harvester>
          ${CMAKE_SOURCE_DIR}/prm/magnet_pair.prm ${DEAL_II_MPIEXEC})
add_test(NAME scripts/interface_vtu_readback
  COMMAND ${PYTHON_WITH_VTK} ${_scripts}/interface_vtu_readback.py
          $<TARGET_FILE:harvester> ${CMAKE_SOURCE_DIR}/prm/vof_translation.prm)
add_test(NAME scripts/sweep_resume
  COMMAND bash ${_scripts}/sweep_resume.sh $<TARGET_FILE:harvester>
          ${CMAKE_CURRENT_SOURCE_DIR}/inputs/sweep_two_points.prm)
add_test(NAME scripts/checkpoint_resume
  COMMAND bash ${_scripts}/checkpoint_resume.sh $<TARGET_FILE:harvester>
          ${CMAKE_CURRENT_SOURCE_DIR}/harvester/harvester_config1_01.prm
          ${DEAL_II_MPIEXEC})
add_test(NAME scripts/free_oscillation
  COMMAND bash ${_scripts}/free_oscillation.sh $<TARGET_FILE:harvester>
          ${CMAKE_SOURCE_DIR}/prm/free_oscillation.prm
          ${CMAKE_SOURCE_DIR}/benchmarks/sloshing/frequency.py)
add_test(NAME scripts/hdf5_readback
  COMMAND ${PYTHON_WITH_VTK} ${_scripts}/hdf5_readback.py
          $<TARGET_FILE:harvester>
          ${CMAKE_CURRENT_SOURCE_DIR}/harvester/harvester_config1_01.prm
          ${DEAL_II_MPIEXEC})
add_test(NAME scripts/step_log
  COMMAND /usr/bin/python3 ${_scripts}/step_log.py $<TARGET_FILE:harvester>
          ${CMAKE_CURRENT_SOURCE_DIR}/harvester/tank_sloshing_subcycles_01.prm)
add_test(NAME scripts/particles_restart
  COMMAND bash ${_scripts}/particles_restart.sh $<TARGET_FILE:harvester>
          ${CMAKE_CURRENT_SOURCE_DIR}/harvester/particles_shear_ideal_01.prm
          ${DEAL_II_MPIEXEC})
if(NOT FERROSLOSH_WITH_LAMMPS)
  set_tests_properties(scripts/particles_restart PROPERTIES DISABLED TRUE)
endif()
set_tests_properties(scripts/bad_input_exit_status scripts/vtu_readback
  scripts/sweep_resume scripts/checkpoint_resume scripts/hdf5_readback
  scripts/particles_restart scripts/free_oscillation
  scripts/interface_vtu_readback scripts/step_log
  scripts/magnet_pair_serial_vs_mpi PROPERTIES
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
