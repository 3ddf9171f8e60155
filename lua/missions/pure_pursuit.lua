-- Pure pursuit of a carrot 2 m ahead along a dog-leg path.
return {
  name = "pure_pursuit",
  dt = 0.0025, -- s, the seed's step; see default.lua
  duration = 20.0,
  sample_time = 0.5,
  waypoints = { { 0, 0 }, { 6, 0 }, { 10, 4 }, { 16, 4 } },
  switching = require("path.switching").circle({ radius = 1.0 }),
  guidance = require("guidance.pure_pursuit").new({ lookahead = 2.0 }),
}
