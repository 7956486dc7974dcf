deal_ii_pickup_tests()
ferroslosh_lock_variants()
