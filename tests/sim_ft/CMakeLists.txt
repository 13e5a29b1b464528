# Tests of components/sim_ft: the emulated Net F/T (RDT over UDP, READCALINFO over TCP) read
# with the real clients of dtr::ft_io, and the dtr-sim-ft process. Everything on 127.0.0.1.
dtr_add_test(ft_sim SOURCES sim_ft_test.cpp DEPS dtr::sim_ft dtr::ft_io
  LABELS ft_sensor TIMEOUT 120)
add_dependencies(test_ft_sim dtr-sim-ft)
