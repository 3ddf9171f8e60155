-- The seed's Eq. 40 navigation law with the trained network (lua/ann/), sampled
-- every dT4 = 0.5 s.
return {
  name = "ann_navigation",
  dt = 0.0025, -- s, the seed's step; see default.lua
  duration = 20.0,
  sample_time = 0.5,
  initial_speed = 1.14,
  waypoints = { { 0, 0 }, { 6, 0 }, { 6, 4 } },
  guidance = require("guidance.ann_navigation").new({ horizon = 2.0 }),
}
