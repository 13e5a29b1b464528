# Admittance controller (dtr-admittance): motion generator (eq. 4), admittance law (eq. 1-3),
# URDF kinematics, partner safety and the stability guard. Equations and decisions:
# docs/admittance.md and ../shared/design/SYSTEM.md section 4.
# Strict: every key below is required and no other key is allowed.

urdf: robot.urdf           # robot model (relative paths are relative to this file)
figures: figures           # figure database directory (dtr-figure-db generate)
lesson: lesson.yaml        # lesson plan; `dtr-admittance --lesson FILE` overrides it

mode: velocity             # velocity (eq. 1, CiA 402 CSV, default) | torque (eq. 3, CST)
rate_hz: 1000              # nominal loop rate (the loop runs on each dtr/ft/wrench sample)
max_dt_s: 0.005            # a longer gap between steps is integrated as this long
wrench_sign: partner_on_robot   # dtr/ft/wrench carries the ATI convention of dtr-ft-sensor
                                # (docs/ft_sensor.md): the wrench the partner applies to the
                                # robot, negated into Fi of eq. 1 | robot_on_partner (= Fi)
fd_mode: clamp             # Fd of eq. 1 (docs/paper-map.md): clamp = clamp(Fi, fd), the guidance-
                           # force limit (the robot guides along Xd' and yields beyond the range) |
                           # setpoint = clamp(Mh Xd'', fd), the force guiding the nominal partner
                           # (stability.partner_mass_kg) along Xd': yields to Fi - Kf Fd by 1/Kd

# Per axis of X = [x, y, phi, q1, q2, q3, q4]:
#   interaction: Fi enters eq. 1 (else Fi = Fd = 0: the axis tracks Xd')
#   fd: [min, max] guidance-force range, Fd = clamp(Fi, min, max) (N or N m; section IV-A)
#   kd, kf: gains until dtr/coach/gains sets them (coach baseline at G = 0.5: eq. 14-15)
#   gains_from_message: the coach's gains apply to this axis
#   stop_deceleration: ramp to zero on a stop (m/s^2 or rad/s^2)
axes:
  x:   {interaction: true,  fd: [-60, 32], kd: 123.75, kf: 0.99, gains_from_message: true,  stop_deceleration: 1.0}
  y:   {interaction: true,  fd: [-34, 34], kd: 123.75, kf: 0.99, gains_from_message: true,  stop_deceleration: 1.0}
  phi: {interaction: true,  fd: [-10, 10], kd: 93.75,  kf: 0.99, gains_from_message: true,  stop_deceleration: 2.0}
  q1:  {interaction: false, fd: [0, 0],    kd: 500,    kf: 1.0,  gains_from_message: false, stop_deceleration: 0.5}
  q2:  {interaction: false, fd: [0, 0],    kd: 20,     kf: 1.0,  gains_from_message: false, stop_deceleration: 2.0}
  q3:  {interaction: false, fd: [0, 0],    kd: 20,     kf: 1.0,  gains_from_message: false, stop_deceleration: 2.0}
  q4:  {interaction: false, fd: [0, 0],    kd: 20,     kf: 1.0,  gains_from_message: false, stop_deceleration: 2.0}

gain_rate:                 # a new gain moves toward its target at most this fast
  kd_per_s: 100            # (N s/m)/s
  kf_per_s: 1.0            # 1/s

safety:
  wrench_timeout_s: 0.02        # stale dtr/ft/wrench (20 samples missed): stop (STOP_STALE_INPUT); at most
                                # the servo's command deadline (docs/admittance.md "The wrench deadline")
  joint_state_timeout_s: 0.1    # stale dtr/joints/state (25 cycles missed): stop (STOP_STALE_INPUT)
  hard_limit_factor: 1.25       # |Fi| > 1.25 x the range end: stop (STOP_FORCE_LIMIT)
  hard_limit_hold_s: 0.01       #   ... held this long
  scale_start_ratio: 0.7        # time scaling: full speed up to 0.7 x the range end,
  scale_zero_ratio: 1.05        #   figure halted at 1.05 x
  scale_rate_down_per_s: 10.0   #   how fast the speed factor may fall / rise (1/s)
  scale_rate_up_per_s: 1.0
  scale_lookahead_s: 0.1        #   the ratio looks ahead 0.1 s along its rising rate
  position_margin_m: 0.002      # mu_s: q1 this close to its limit is at the limit
  position_margin_rad: 0.02     # q2..q4
  auto_clear_s: 0               # 0: own stops clear only on an operator reset
  require_drives_enabled: true  # hold at zero unless every drive is operation enabled

stability:                      # guard on new gains: closed-loop poles of Fig. 2
  enabled: true
  partner_mass_kg: 70           # Mh (x, y)
  partner_inertia_kgm2: 2.0     # partner about the vertical axis (phi)
  robot_time_constant_s: 0.02   # drive velocity-loop lag
  loop_delay_s: 0.002           # sensor to command (first-order Pade)
  min_decay_rate: 0.0           # every pole: Re < -min_decay_rate (1/s)
  prior_kh: [1000, 1000, 50]    # partner stiffness until estimated (N/m, N/m, N m/rad)
  prior_dh: [200, 200, 10]      # partner damping (N s/m, N s/m, N m s/rad)
  forgetting: 0.995             # RLS forgetting factor per leg-track sample
  min_updates: 200              # leg samples before the estimate replaces the prior
  min_confidence: 0.5           # leg-track confidence for an update
  kh_max: 500000                # estimates clamped to Fig. 2's ranges
  dh_max: 1200

output:
  couple_state_decimation: 10   # dtr/couple/state every 10 steps (100 Hz)
  health_period_s: 0.5
