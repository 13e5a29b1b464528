# Tests of components/canopen: codecs byte for byte, the CiA 402 state machine, the bus load,
# the SDO client, the python-can wire format, the virtual bus and the SocketCAN backend.
dtr_add_test(canopen_codec SOURCES codec_test.cpp DEPS dtr::canopen LABELS canopen TIMEOUT 60)
dtr_add_test(canopen_cia402 SOURCES cia402_test.cpp DEPS dtr::canopen LABELS canopen TIMEOUT 60)
dtr_add_test(canopen_bus_load SOURCES bus_load_test.cpp DEPS dtr::canopen LABELS canopen TIMEOUT 60)
if(TARGET dtr_sim_drives)  # the emulated drive is the SDO server
  dtr_add_test(canopen_sdo_client SOURCES sdo_client_test.cpp DEPS dtr::canopen dtr::sim_drives
    LABELS canopen TIMEOUT 60)
endif()
dtr_add_test(canopen_python_can_wire SOURCES python_can_wire_test.cpp
  DEPS dtr::canopen dtr::testing nlohmann_json::nlohmann_json Threads::Threads LABELS canopen TIMEOUT 60)
dtr_add_test(canopen_socketcan SOURCES socketcan_test.cpp DEPS dtr::canopen LABELS canopen TIMEOUT 60)
