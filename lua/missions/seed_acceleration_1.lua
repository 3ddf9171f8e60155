-- The seed's acceleration case 1 (Fig. 17): the fast start. From 0.11 c/s
-- along -x, the C-start with theta_max = 80° over dTa = 2 s from t = 0.25 s,
-- then a straight coast. seed_acceleration_1_swim.lua is the swimming start.
return {
  name = "seed_acceleration_1",
  dt = 0.0025, -- the seed's step, as the training data
  -- far-wake amalgamation at the library's default (the training runs keep every
  -- vortex; docs/training.md gives what the merging changes in these cases)
  duration = 6.0,
  sample_time = 0.25,
  initial_speed = 0.11,
  initial_heading = math.pi,
  waypoints = { { 0, 0 }, { -30, 0 } },
  guidance = require("guidance.ann_acceleration").new({
    theta_max = math.rad(80), start = 0.25, duration = 2.0, max_bursts = 1,
  }),
}
