# particles_mmf2_01 runs about 4 minutes alone, longer beside other tests on
# a loaded machine: above deal.II's default limit of 600 s.
set(TEST_TIME_LIMIT 1200)
deal_ii_pickup_tests()
