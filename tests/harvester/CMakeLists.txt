# particles_mmf2_01 runs about 3-4 minutes alone but took 600-1200+ s beside
# the other tests on a machine with a third job running (it timed out at
# 1200 s in a fresh-clone run on 2026-12-15): the limit only has to catch a
# hang.
set(TEST_TIME_LIMIT 2400)
deal_ii_pickup_tests()
ferroslosh_disable_lammps_tests("particles_*")
