-- The seed's navigation case 3 (Fig. 16): the U-turn. The vehicle starts at
-- the origin swimming along -x, turns at x/c = -3.27 and comes back along +x
-- on y/c = 0, steered by the trained Eq. 40 law sampled every 0.5 s.
return {
  name = "seed_navigation_3",
  dt = 0.0025, -- the seed's step, as the training data
  -- far-wake amalgamation at the library's default (the training runs keep every
  -- vortex; docs/training.md gives what the merging changes in these cases)
  duration = 15.0,
  sample_time = 0.5,
  initial_speed = 1.14,
  initial_heading = math.pi,
  waypoints = { { 0, 0 }, { -3.27, 0 }, { 8, 0 } },
  switching = require("path.switching").along_track({ margin = 0.0 }),
  guidance = require("guidance.ann_navigation").new({ horizon = 2.0 }),
}
