-- The seed's navigation case 2 (Fig. 15): a path of four turns, left and right,
-- followed by the trained Eq. 40 law sampled every 0.5 s; the flexible tail adds
-- speed with each turn, so the look-ahead (horizon * V * dT) grows and the
-- later turns start earlier.
return {
  name = "seed_navigation_2",
  dt = 0.0025, -- the seed's step, as the training data
  -- far-wake amalgamation at the library's default (the training runs keep every
  -- vortex; docs/training.md gives what the merging changes in these cases)
  duration = 20.0,
  sample_time = 0.5,
  initial_speed = 1.14,
  waypoints = { { 0, 0 }, { 5, 0 }, { 5, 4 }, { 10, 4 }, { 10, 8 }, { 15, 8 } },
  switching = require("path.switching").along_track({ margin = 0.5 }),
  guidance = require("guidance.ann_navigation").new({ horizon = 2.0 }),
}
