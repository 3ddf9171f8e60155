-- Line-of-sight guidance round a 6 m square, switching waypoints along track.
return {
  name = "square_los",
  dt = 0.0025, -- s, the seed's step; see default.lua
  duration = 40.0,
  sample_time = 0.5,
  initial_speed = 1.14,
  waypoints = { { 0, 0 }, { 6, 0 }, { 6, 6 }, { 0, 6 }, { 0, 0 } },
  switching = require("path.switching").along_track({ margin = 0.5 }),
  guidance = require("guidance.los").new({ lookahead = 1.5 }),
}
