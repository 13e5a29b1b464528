# Tests of components/ft_sensor (the RDT codec, the processing core, the dtr-ft-sensor
# process), with the emulated Net F/T of components/sim_ft. Everything on 127.0.0.1.
dtr_add_test(ft_rdt_protocol SOURCES rdt_protocol_test.cpp DEPS dtr::rdt
  LABELS ft_sensor TIMEOUT 60)
dtr_add_test(ft_low_pass_filter SOURCES low_pass_filter_test.cpp DEPS dtr::ft_core dtr::testing
  LABELS ft_sensor TIMEOUT 60)
dtr_add_test(ft_gravity_compensation SOURCES gravity_compensation_test.cpp
  DEPS dtr::ft_core dtr::testing LABELS ft_sensor TIMEOUT 60)
dtr_add_test(ft_core SOURCES ft_core_test.cpp DEPS dtr::ft_core dtr::testing
  LABELS ft_sensor TIMEOUT 60)
dtr_add_test(ft_sensor_config SOURCES ft_sensor_config_test.cpp DEPS dtr::ft_core dtr::sim_ft
  LABELS ft_sensor TIMEOUT 60)
dtr_add_test(ft_sensor_e2e SOURCES ft_sensor_e2e_test.cpp DEPS dtr::sim_ft dtr::ft_core dtr::dds
  LABELS ft_sensor TIMEOUT 240)
add_dependencies(test_ft_sensor_e2e dtr-ft-sensor)
