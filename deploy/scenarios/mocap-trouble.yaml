# The motion capture at its worst: 1 % outliers of 0.5 m, random short dropouts, and a 0.5 s
# outage at 8 s.
mocap:
  outlier_probability: 0.01
  outlier_position_m: 0.5
  dropout_probability: 0.005
  dropout_gap_frames: [1, 5]
  dropouts: [{t0_s: 8.0, t1_s: 8.5}]
