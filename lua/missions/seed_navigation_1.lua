-- The seed's navigation case 1 (Galls & Rediniotis 2007, Fig. 14): the trained
-- Eq. 40 law on a lane-change path, sampled every dT = dT4 = 0.5 s. Its twin
-- seed_navigation_1_slow.lua samples every dT3 = 1.5 s on the same path, with
-- the same network, for the same time.
return {
  name = "seed_navigation_1",
  dt = 0.0025, -- the seed's step, as the training data
  -- far-wake amalgamation at the library's default (the training runs keep every
  -- vortex; docs/training.md gives what the merging changes in these cases)
  duration = 12.0,
  sample_time = 0.5,
  initial_speed = 1.14,
  waypoints = { { 0, 0 }, { 5, 0 }, { 9, 3 }, { 13, 3 } },
  switching = require("path.switching").along_track({ margin = 0.5 }),
  guidance = require("guidance.ann_navigation").new({ horizon = 2.0 }),
}
