# Tests of components/sim_lrf: the emulated Hokuyo UST-10LX (ray casting, SCIP 2.0 server,
# the Waltz gait).
dtr_add_test(sim_lrf SOURCES sim_lrf_test.cpp DEPS dtr::sim_lrf LABELS leg_tracker TIMEOUT 120)
