-- The seed's navigation case 1 at the slow sampling, dT = dT3 = 1.5 s (Fig. 14):
-- the same path, law, network and duration as seed_navigation_1.lua (dT =
-- dT4 = 0.5 s); only the sampling interval differs. The seed's case tests the
-- sampling-time sensitivity of one law: at 1.5 s its network overpredicts, runs
-- into the ±60° limits and oscillates about the path. Steering with the network
-- trained for 1.5 s (ann/navigation_dt1.5.json) instead removes that
-- overprediction (docs/reproduction/differences.md, difference 1).
return {
  name = "seed_navigation_1_slow",
  dt = 0.0025, -- the seed's step, as the training data
  -- far-wake amalgamation at the library's default (the training runs keep every
  -- vortex; docs/training.md gives what the merging changes in these cases)
  duration = 12.0,
  sample_time = 1.5,
  initial_speed = 1.14,
  waypoints = { { 0, 0 }, { 5, 0 }, { 9, 3 }, { 13, 3 } },
  switching = require("path.switching").along_track({ margin = 0.5 }),
  guidance = require("guidance.ann_navigation").new({
    horizon = 2.0, network = "ann/navigation_dt0.5.json",
  }),
}
