# dtr-leg-tracker: two Hokuyo UST-10LX (SCIP 2.0 over TCP), leg detection and tracking.
# Strict: every key below is required and no other key is allowed. docs/leg_tracker.md
# explains each stage; units are SI (m, s, rad).

robot_urdf: robot.urdf        # file under config/ or an absolute path: the LRF mount poses
rate_hz: 40                   # expected scan rate (health reports the measured one)
health_period_s: 0.5
pairing_timeout_s: 0.03       # wait this long for the other sensor's scan before a step

# The sensors: NAME = mount frame in the URDF. `--lrf NAME=HOST[:PORT]` (once per sensor)
# replaces this list. Defaults: the simulated deployment on loopback (dtr-sim-lrf); on the
# robot the UST-10LX addresses (factory default 192.168.0.10:10940) go in the deployment file.
lrfs:
  - {frame: lrf_left_link, host: 127.0.0.1, port: 10940}
  - {frame: lrf_right_link, host: 127.0.0.1, port: 10941}

driver:
  connect_timeout_s: 1.0      # TCP connect
  reply_timeout_s: 1.0        # replies to QT, PP, VV, II, MD
  stream_timeout_s: 0.3       # no valid scan for this long: reconnect
  reconnect_min_s: 0.1        # back-off after a failure, doubling...
  reconnect_max_s: 2.0        # ...up to this
  expected_steps: 1081        # UST-10LX (AMIN..AMAX); 0 accepts any sensor
  shutdown_timeout_s: 0.3     # waiting for QT's reply on exit

tracker:
  # Points outside this polygon (base frame, vertices in order) are dropped: the space in
  # front of the robot where the partner's legs can be, beyond the base's edge (0.30 m).
  dance_area:
    - {x: 0.32, y: -1.0}
    - {x: 1.60, y: -1.0}
    - {x: 1.60, y: 1.0}
    - {x: 0.32, y: 1.0}

  segmentation:
    jump_distance: 0.04       # m: neighbours farther apart start a new segment, or farther
    jump_angle_factor: 4.0    #   than this many times range x angle increment (far points)
    max_gap_points: 2         # invalid steps tolerated inside a segment
    min_points: 4
    max_range: 3.0            # m

  legs:
    radius: 0.05              # m, expected leg (ankle/shin) radius in the scan plane
    radius_sigma: 0.01        # m, prior on it for the circle fit
    min_radius: 0.025         # m, fitted radius accepted
    max_radius: 0.10
    min_width: 0.015          # m, chord of a visible (maybe half hidden) leg
    max_width: 0.16           # m, chord of one leg
    max_pair_width: 0.34      # m, two touching legs: split at the junction
    point_sigma: 0.01         # m, range noise of one return
    max_fit_rms: 0.02         # m, circle-fit residual accepted
    straight_ratio: 0.8       # wide segments fitting a line this well are walls, not legs
    min_curvature_f: 12.0     # the circle must fit better than a line: F = (SS_line - SS_circle) /
                              #   (SS_circle / (n - 3)) at least this (0.1 % for a flat piece; 0: off)
    split_depth: 0.025        # m, junction depth between two touching legs

  tracking:
    acceleration_sigma: 1.0   # m/s^2/sqrt(Hz), constant-velocity model's white acceleration at rest,
    acceleration_sigma_per_speed: 0.0  # plus this per m/s of the leg's speed
    acceleration_sigma_max: 3.0   # manoeuvring (innovations larger than expected): up to this (0: off)
    maneuver_nis_span: 8.0    #   reached when the NIS average exceeds 2 (consistent) by this
    maneuver_gain: 0.3        #   moving-average gain of the NIS per update
    velocity_jerk_sigma: 15.0 # m/s^3/sqrt(Hz): the published velocity from a constant-acceleration filter
                              #   fed the same detections (0: from the constant-velocity filter)
    measurement_sigma: 0.0015 # m, floor of a detection's noise (centre from the arc's width)
    fit_sigma: 0.006          # m, noise of a detection from a circle fit (a partly hidden leg)
    initial_velocity_sigma: 1.0
    gate_chi2: 16.0           # squared Mahalanobis gate...
    gate_sigma_floor: 0.02    # m, ...with the innovation covariance at least this
    gate_distance: 0.30       # m, Euclidean gate
    guided_margin: 0.04       # m: a leg without a detection is refitted from the points
    guided_min_points: 5      #   within radius + margin of its prediction
    guided_sigma: 0.012       # m
    occluded_velocity_decay_s: 0.15 # s, a hidden leg's velocity decays (it is standing)
    max_occluded_s: 1.0       # s hidden behind something: then lost
    max_missing_s: 0.25       # s not seen although in view: then lost
    max_position_sigma: 0.30  # m (a leg hidden for max_occluded_s reaches ~0.15 m: that limit decides)
    max_leg_separation: 0.80  # m between the two legs of one person
    init_min_separation: 0.06 # m, a new pair of legs
    init_max_separation: 0.60
    expected_partner: [0.6, 0.0]  # m, base frame: where a partner is looked for
    init_max_distance: 0.7    # m from there
    initial_confidence: 0.3
    confidence_gain: 0.3      # per detection: c += gain (1 - c)
    occluded_decay_s: 1.0     # s, confidence time constant while hidden
    missing_decay_s: 0.15     # s, while unexplained
    max_scan_age_s: 0.1       # s, older scans are ignored
    no_scan_timeout_s: 0.3    # s without scans: legs lost ("no laser scans")
    max_dt_s: 0.5
    left_leg_side: negative_y # the partner faces the robot: their left leg is at -y

  # The base's odometry (twist from the three omni wheels' speeds in dtr/joints/state through
  # the URDF's wheel kinematics): each leg is also filtered in the odometry frame, where a
  # standing foot is still (stance / swing interacting-multiple-model filter), and the
  # published position and velocity come from it, back in the base frame. Without odometry
  # (no joint state, stale, not finite, or enabled: false) the base-frame filters above
  # publish and health says so.
  odometry:
    enabled: true
    max_age_s: 0.1            # s: an older joint state is missing odometry
    stance_sigma: 0.01        # m/sqrt(s): a standing foot's apparent random walk (odometry error)
    swing_jerk_sigma: 20.0    # m/s^3/sqrt(Hz): white jerk of a swinging foot
    mean_stance_s: 0.5        # s, mean time a foot stands (model switching)
    mean_swing_s: 0.3         # s, mean time a foot swings
    warmup_updates: 8         # detections in the odometry frame before its estimate is published

  # Fixed-lag smoother: dtr/legs carries the estimate of the step nearest to lag_s before the
  # newest scan, stamped with that step's time (its positions, velocities, states and
  # confidences), the positions and velocities smoothed with the detections up to the newest
  # scan (Rauch-Tung-Striebel over the filters' last steps). A live reader sees the legs
  # lag_s later, as does dtr-admittance (it applies a track at its first step after it
  # arrives). 0: the filters' output at the newest scan, as before (velocity 9.6 cm/s RMSE
  # on the benchmark; 0.05: 3.3 cm/s).
  smoother:
    lag_s: 0.05               # s, 0..0.1 (0.05: 2 scans at 40 Hz)
    frame: both               # base: the base-frame constant-acceleration filter's chain (needs no
                              #   odometry); odometry: the odometry-frame stance / swing IMM's (the
                              #   base one without odometry); both: the mean of the two
