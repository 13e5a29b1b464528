# dtr-replay (MCAP replayer and regression runner). Strict: every key is required.
wait_for_readers_s: 1.0   # publish: time for readers to match before the first sample (s), [0, 60]
linger_s: 1.0             # after the last sample: time for reliable readers to acknowledge (s), [0, 60]
loop_gap_s: 0.1           # --loop: pause between two passes, recording time (s), [0, 3600]
regression:
  # Cores that --regression runs (--cores overrides): coach (dtr::coach_node) and
  # admittance (dtr::admittance_core, stepped on the recorded dtr/admittance/inputs);
  # see docs/tools.md. A core the recording gives nothing to run on is noted, not compared.
  cores: [coach, admittance]
  # Fields not compared: bookkeeping of the writer (sequence, participant name) and the
  # student's name (the core scores a fresh student of its own).
  ignore_fields: [header.seq, header.source, student_id]
  coach_config: ""        # "" = the recording's coach.yaml attachment, else config/coach.yaml
  coach_mode: ""          # "" = the coach configuration's; pt or constant
  student: replay         # the fresh student's name in the core's temporary database
  admittance_config: ""   # "" = config/admittance.yaml (--admittance-config overrides)
  admittance_lesson: ""   # "" = the recording's lesson.yaml attachment, else the configuration's lesson (--lesson)
