deal_ii_pickup_tests()
ferroslosh_disable_lammps_tests("particles_ladder_*")
ferroslosh_lock_variants()
