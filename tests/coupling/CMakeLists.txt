deal_ii_pickup_tests()

# The serial and the 2-rank variant of a test share one executable, and each
# builds it before running: under ctest -j one can start it while the other
# relinks it ("Text file busy", seen once in CI on 2026-12-17). A shared lock
# keeps them apart.
foreach(_variant release "mpirun=2.release")
  if(TEST "coupling/coupling_sweep_01.${_variant}")
    set_tests_properties("coupling/coupling_sweep_01.${_variant}"
      PROPERTIES RESOURCE_LOCK coupling_sweep_01)
  endif()
endforeach()
