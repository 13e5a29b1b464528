# The benchmarks (they print figures; not ctest tests), one folder per component, added here
# and only here when DTR_BUILD_BENCHMARKS is ON. Each needs the targets it names: a DTR_ONLY
# build leaves out a benchmark whose component it left out.
set(DTR_BENCHMARKS
  dds            # bench_security: the cost of DDS Security (docs/security.md)
  ft_sensor      # bench_ft_sensor: arrival -> published latency, CPU (docs/ft_sensor.md)
  joint_servo    # bench_joint_servo (docs/joint_servo.md)
  leg_tracker    # bench_leg_tracker: time per scan pair, accuracy (docs/leg_tracker.md)
  admittance     # bench_admittance: the step (docs/admittance.md)
  coach          # bench_coach_journal: the inbox
  face           # face_bench (docs/face.md)
  record         # bench_mcap_writer, bench_record, bench_replay_regression (docs/tools.md)
  launch         # bench_wrench_hop: one-way wrench latency, loopback and board to board
  e2e)           # bench_e2e: the sensor-to-drive path with every executable (docs/performance.md)
# What each folder needs (beyond dtr::common and dtr::dds).
set(_needs_dds dtr::dds)
set(_needs_ft_sensor dtr::ft_core dtr::sim_ft dtr-ft-sensor)
set(_needs_joint_servo dtr::joint_servo_core dtr::sim_drives)
set(_needs_leg_tracker dtr::leg_tracker_core dtr::sim_lrf)
set(_needs_admittance dtr::admittance_core)
set(_needs_coach dtr::coach_node)
set(_needs_face dtr::face_core dtr-face)
set(_needs_record dtr::record_core dtr::replay_core dtr::dds_tools)
set(_needs_launch dtr::dds)
set(_needs_e2e dtr-launch dtr::admittance_core dtr::ft_core dtr::joint_servo_core dtr::sim_drives)
foreach(dir IN LISTS DTR_BENCHMARKS)
  set(_have TRUE)
  foreach(t IN LISTS _needs_${dir})
    if(NOT TARGET ${t})
      set(_have FALSE)
    endif()
  endforeach()
  if(_have)
    add_subdirectory(${dir})
  endif()
endforeach()
