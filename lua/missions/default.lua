-- The default mission (`biofish` with no arguments): line-of-sight guidance
-- round three sides of a rectangle, 20 s of simulated time at the seed's
-- starting speed of 1.14 m/s (about 23 m). It runs at the seed's Δt = 2.5 ms
-- (8000 steps, about 7 s of CPU on one thread: docs/performance.md). Set
-- dt = 0.01 for a quick look (2000 steps): the path then agrees with this
-- one to a few millimetres.
return {
  name = "default",
  duration = 20.0,
  sample_time = 0.5,
  dt = 0.0025,
  initial_speed = 1.14,
  initial_heading = 0.0,
  waypoints = { { 0, 0 }, { 8, 0 }, { 8, 6 }, { 0, 6 } },
  switching = require("path.switching").circle({ radius = 1.5 }),
  guidance = require("guidance.los").new({ lookahead = 2.0 }),
}
