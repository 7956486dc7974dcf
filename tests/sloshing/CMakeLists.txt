# sloshing_stability_extremes_01 runs 10 s of the shaken harvester tank: about
# 4 minutes alone, 452 s beside three other jobs, and it timed out at deal.II's
# default 600 s in a fresh-clone run on 2026-12-16 beside the particle MMF2
# test and a benchmark run. The limit only has to catch a hang.
set(TEST_TIME_LIMIT 1800)
deal_ii_pickup_tests()
