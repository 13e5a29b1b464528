# dtr-ft-sensor: ATI Net F/T over RDT (docs/ft_sensor.md). Every key is required.
# Units: SI (N, N m, s, Hz, kg, m). --sensor HOST[:UDP_PORT] overrides sensor.host/udp_port.
sensor:
  host: 127.0.0.1              # the Net F/T (dtr-sim-ft on this machine in simulation)
  udp_port: 49152              # RDT
  rate_hz: 1000                # RDT output rate set on the sensor (its web page); filter design rate
  max_records_per_datagram: 1  # real-time stream (command 0x0002): one 36-byte record per datagram
  connect_timeout_s: 5.0       # start-up: the first record must arrive within this, else exit 1
  stream_timeout_s: 0.02       # a running stream silent this long is a fault (20 records); at most the
                               # servo's command deadline (docs/ft_sensor.md "Decisions")
  restart_interval_s: 0.1      # while silent: resend the start command (and a faulted wrench)

calibration:
  # counts per unit; 0 and 0 = read them with READCALINFO from tcp_port on the sensor's host
  counts_per_force: 0
  counts_per_torque: 0
  force_unit: N                # unit of counts_per_force: lbf, N, klbf, kN, kgf, gf
  torque_unit: N-m             # unit of counts_per_torque: lbf-in, lbf-ft, N-m, N-mm, kgf-cm, kN-m
  tcp_port: 49151
  timeout_s: 2.0

faults:
  # Calibrated range of the transducer (ATI Delta SI-660-60): |value| >= range = saturated.
  force_range_n: [660, 660, 1980]
  torque_range_nm: [60, 60, 60]
  malformed_limit: 3           # malformed datagrams in a row that make a fault (fewer: counted, dropped)
  recovery_records: 50         # good records in a row that clear a stream fault (50 ms)
  stop_repeat_s: 1.0           # while a fault lasts, repeat its stop request this often (0 = never):
                               # a late-joining reader can miss the latched one (Fast DDS #3822)

bias:
  at_startup: true             # tare over the first `samples` good records; nothing valid is published before
  samples: 100                 # SIGUSR1 takes a new tare over as many records

filter:
  cutoff_hz: 50                # 2nd-order Butterworth low-pass; 0 = off; [1, 0.45 rate_hz]

frames:
  urdf: robot.urdf             # relative: next to this file, else the config folder
  sensor_frame: ft_sensor_link # frame of the sensor's numbers (x forward, z up)
  output_frame: base_link      # frame of the published wrench (torque about its origin)

gravity:
  enabled: true
  payload: urdf                # urdf: mass and COM above the sensor from the URDF at q; config: below
  mass_kg: 0.0                 # payload: config only
  com_m: [0.0, 0.0, 0.0]       # payload: config only, in sensor_frame
  g: 9.80665

joint_state:
  # q from dtr/joints/state for the gravity compensation and the frame transform.
  timeout_s: 0.1               # older than this = missing
  when_missing: fault          # fault: wrench flagged + stop request (stale input); nominal: last q, else below
  nominal_positions: [0, 0, 0, 0, 0, 0, 0]   # wheel_1..3, q1..q4

health:
  period_s: 0.5
