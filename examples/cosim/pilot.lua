-- The guidance as its own unit: BioFishPilot.fmu flies lua/missions/default.lua
-- and sends joint-angle setpoints to BioFish.fmu, which sends its pose and
-- velocities back, every 0.1 s (guidance still samples every 0.5 s, the
-- mission's sample time). The same course as `biofish run
-- lua/missions/default.lua`, up to the sample and hold at the communication
-- points (docs/fmu.md, "BioFishPilot.fmu"). The fish steps at the mission's
-- dt, the seed's 2.5 ms. At a 0.5 s step the held setpoints jerk the spine
-- (the tail root ends at its 60° limit, 1.4 m off the last leg); at 0.1 s
-- the fish ends 0.016 m off it.
-- CurrentModel.fmu is the sea, as in course.lua: a uniform current with a tide,
-- a cross-current zone 2 m < y < 4 m, and a battery drawing the fish's power.
-- Runs in `biofish cosim` and, exported with `--export-ssp`, in libcosim
-- (tests/python/test_cosim_libcosim.py).
local connections = {}
for _, name in ipairs({ "x", "y", "theta", "u", "v", "omega", "speed", "tail_root_angle" }) do
  connections[#connections + 1] = { from = "fish." .. name, to = "pilot." .. name }
end
for _, c in ipairs({
  { from = "fish.y", to = "sea.y" },
  { from = "fish.power", to = "sea.power" },
  { from = "sea.current_u", to = "fish.current_u" },
  { from = "sea.current_v", to = "fish.current_v" },
}) do
  connections[#connections + 1] = c
end
for i = 1, 6 do
  local q = "joint_angle[" .. i .. "]"
  connections[#connections + 1] = { from = "pilot." .. q, to = "fish." .. q }
end
return {
  name = "pilot",
  fmus = {
    {
      name = "fish",
      path = "../../target/fmu/BioFish.fmu",
      parameters = { dt = 0.0025, initial_speed = 1.14 },
    },
    {
      name = "pilot",
      path = "../../target/fmu/BioFishPilot.fmu",
      parameters = { mission_script = "lua/missions/default.lua" },
    },
    {
      name = "sea",
      path = "../../target/fmu/CurrentModel.fmu",
      parameters = {
        uniform_u = 0.05, tide_amplitude = 0.05, tide_period = 20,
        zone_y_min = 2, zone_y_max = 4, zone_v = -0.3,
        battery_capacity = 2000,
      },
    },
  },
  connections = connections,
  step = 0.1,
  stop = 20,
  algorithm = "jacobi",
  record = {
    "fish.x", "fish.y", "fish.theta", "fish.speed", "fish.tail_root_angle",
    "pilot.cross_track_error", "pilot.waypoint_index",
    "sea.current_u", "sea.current_v", "sea.state_of_charge",
  },
  plots = {
    trajectory = { "fish.x", "fish.y" },
    variables = { "fish.speed", "fish.tail_root_angle", "pilot.cross_track_error", "sea.current_v" },
  },
}
