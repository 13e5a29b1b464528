# dtr-joint-servo: CANopen CiA 402 master of the seven drives (docs/joint_servo.md).
# Strict: every key is required, unknown keys are refused.

cycle_hz: 250               # SYNC rate (Hz); RPDOs before each SYNC, TPDOs after it
bitrate: 1000000            # CAN bit rate (bit/s), for the bus-load computation
bus_load_ceiling: 0.70      # refuse a configuration whose worst-case load is above this
buses:                      # default addresses; --bus overrides them in order
  - udp://239.74.163.2:43113

master:
  node_id: 127              # node id of the master's heartbeat (0x700 + id)
  heartbeat_ms: 4           # master heartbeat period, sent from the cycle (every cycle at 250 Hz; the drives watch it, 0x1016)

drives:
  mode: csv                 # csv (0x6060 = 9, velocity targets) or cst (10, torque targets)
  device_type: 0x00020192   # 0x1000: CiA 402 servo drive
  vendor_id: 0x00000DD7     # 0x1018:01, checked at boot
  product_code: 0x00000402  # 0x1018:02, checked at boot
  heartbeat_ms: 100         # 0x1017 written into each drive
  heartbeat_timeout_ms: 350 # the master declares a drive lost after this
  master_timeout_ms: 20     # 0x1016:01 in each drive: its consumer of the master heartbeat (5 heartbeats = the command deadline; docs/joint_servo.md)
  # The drives' own reactions (docs/joint_servo.md "Drive reactions"), written at boot and
  # read back: a dead master or a fault must leave the axes stopped by the drives themselves.
  abort_connection_option: 3 # 0x6007 on a lost master: 3 = quick stop (1 = fault)
  quick_stop_option: 6      # 0x605A: 6 = quick-stop ramp (0x6085), stay in quick stop active
  fault_reaction_option: 1  # 0x605E: 1 = slow-down ramp (0x6084) (2 = quick-stop ramp)
  tpdo_timeout_cycles: 5    # missing TPDOs for this many SYNC cycles = drive lost
  stale_feedback_cycles: 5  # position and velocity actual bit-for-bit unchanged for this many cycles
  stale_feedback_velocity: 0.02 # while the axis is commanded or measured above this (rad/s, m/s): stop

boot:
  bootup_timeout_s: 2.0     # NMT reset -> boot-up message
  sdo_timeout_s: 0.05       # per SDO request
  sdo_retries: 2
  transition_timeout_s: 0.5 # a CiA 402 transition not done in this time is refused

commands:
  timeout_s: 0.02           # no joint command for this long while enabled -> stop
  stop_mode: quick_stop     # quick_stop or zero_velocity
  resume_fresh_s: 0.2       # a fresh command stream must have run this long to (re-)enable
  resume_max_velocity: 0.05 # and command at most this |velocity| (rad/s, m/s)

pdo:
  rpdos:                    # applied by the drives on the next SYNC
    - objects: [controlword, target_velocity]
  tpdos:                    # sent by the drives after every SYNC
    - objects: [statusword, position_actual]
    - objects: [velocity_actual, torque_actual]

# Order wheel_1, wheel_2, wheel_3, q1, q2, q3, q4 (dtr/joints/*). Counts per unit: drive
# increments per rad (m for q1); rated torque: N m (N for q1) = 1000 per mille of 0x6077;
# max_velocity / max_torque clamp the commands (the URDF limits). quick_stop_deceleration
# (0x6085) and slow_down_deceleration (0x6084, the fault reaction ramp) in rad/s^2 (m/s^2 for
# q1), written x velocity_counts_per_unit (velocity units/s); the slow-down ramp equals the
# quick stop so that a faulted drive stops within the same v / deceleration as the others.
axes:
  - {name: wheel_1, bus: 0, node_id: 1, position_counts_per_unit: 100000, velocity_counts_per_unit: 100000, rated_torque: 30.0, max_velocity: 15.0, max_torque: 30.0, quick_stop_deceleration: 40.0, slow_down_deceleration: 40.0}
  - {name: wheel_2, bus: 0, node_id: 2, position_counts_per_unit: 100000, velocity_counts_per_unit: 100000, rated_torque: 30.0, max_velocity: 15.0, max_torque: 30.0, quick_stop_deceleration: 40.0, slow_down_deceleration: 40.0}
  - {name: wheel_3, bus: 0, node_id: 3, position_counts_per_unit: 100000, velocity_counts_per_unit: 100000, rated_torque: 30.0, max_velocity: 15.0, max_torque: 30.0, quick_stop_deceleration: 40.0, slow_down_deceleration: 40.0}
  - {name: q1, bus: 0, node_id: 4, position_counts_per_unit: 4000000, velocity_counts_per_unit: 4000000, rated_torque: 500.0, max_velocity: 0.2, max_torque: 500.0, quick_stop_deceleration: 3.0, slow_down_deceleration: 3.0}
  - {name: q2, bus: 0, node_id: 5, position_counts_per_unit: 200000, velocity_counts_per_unit: 200000, rated_torque: 150.0, max_velocity: 1.5, max_torque: 150.0, quick_stop_deceleration: 8.0, slow_down_deceleration: 8.0}
  - {name: q3, bus: 0, node_id: 6, position_counts_per_unit: 200000, velocity_counts_per_unit: 200000, rated_torque: 100.0, max_velocity: 1.5, max_torque: 100.0, quick_stop_deceleration: 8.0, slow_down_deceleration: 8.0}
  - {name: q4, bus: 0, node_id: 7, position_counts_per_unit: 200000, velocity_counts_per_unit: 200000, rated_torque: 80.0, max_velocity: 1.0, max_torque: 80.0, quick_stop_deceleration: 6.0, slow_down_deceleration: 6.0}
