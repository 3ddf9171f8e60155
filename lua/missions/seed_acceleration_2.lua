-- The seed's acceleration case 2 (Fig. 18): navigation with the trained Eq. 40
-- law, and from t = 5 s an acceleration by the Eq. 42 law (theta_max from the
-- speed change wanted, the four-step procedure) lasting dTa = 2 s; then the
-- navigation law brings the vehicle back to the path.
return {
  name = "seed_acceleration_2",
  dt = 0.0025, -- the seed's step, as the training data
  -- far-wake amalgamation at the library's default (the training runs keep every
  -- vortex; docs/training.md gives what the merging changes in these cases)
  duration = 20.0,
  sample_time = 0.5,
  initial_speed = 1.14,
  initial_heading = math.pi,
  waypoints = { { 0, 0 }, { -12, 0 }, { -12, 8 }, { -4, 8 } },
  switching = require("path.switching").along_track({ margin = 0.5 }),
  guidance = require("guidance.ann_acceleration").new({
    network = "ann/acceleration.json",
    target_speed = 2.0,
    start = 5.0,
    duration = 2.0,
    max_bursts = 1,
    inner = require("guidance.ann_navigation").new({ horizon = 2.0 }),
  }),
}
