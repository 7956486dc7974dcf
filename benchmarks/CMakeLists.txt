# Benchmarks are not part of the test suite (CI does not build them): each
# folder's run script builds its program with `make <name>` and writes its
# table under benchmarks/results/.
add_executable(magnetics_benchmark EXCLUDE_FROM_ALL
  ${CMAKE_CURRENT_SOURCE_DIR}/magnetics/magnetics_benchmark.cc)
target_link_libraries(magnetics_benchmark ferroslosh-lib)
deal_ii_setup_target(magnetics_benchmark)

add_executable(interface_benchmark EXCLUDE_FROM_ALL
  ${CMAKE_CURRENT_SOURCE_DIR}/interface/interface_benchmark.cc)
target_link_libraries(interface_benchmark ferroslosh-lib)
deal_ii_setup_target(interface_benchmark)
