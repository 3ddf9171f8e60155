-- Burst-and-coast speed keeping on a straight line: a C-start whenever the
-- vehicle falls 0.1 m/s below 1.2 m/s, line-of-sight steering in between.
return {
  name = "burst_coast",
  dt = 0.0025, -- s, the seed's step; see default.lua
  duration = 20.0,
  sample_time = 0.5,
  initial_speed = 0.8,
  waypoints = { { 0, 0 }, { 30, 0 } },
  guidance = require("guidance.speed_schedule").new({
    inner = require("guidance.los").new({ lookahead = 2.0 }),
    target_speed = 1.2,
    band = 0.1,
    theta_max = math.rad(40),
    duration = 2.0,
    coast = 1.0,
  }),
}
