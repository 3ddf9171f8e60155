-- The fish on the shipped square waypoint course (its own mission guidance,
-- lua/missions/square_los.lua, inside BioFish.fmu) with CurrentModel.fmu as
-- the sea: a cross-current zone 2 m < y < 4 m and a battery drawing the
-- fish's actuator power. Runs in `biofish cosim` and, exported with
-- `--export-ssp`, in libcosim (tests/python/test_cosim_libcosim.py).
return {
  name = "course",
  fmus = {
    {
      name = "fish",
      path = "../../target/fmu/BioFish.fmu",
      parameters = { dt = 0.0025, mission_script = "lua/missions/square_los.lua" },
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
  connections = {
    { from = "fish.y", to = "sea.y" },
    { from = "fish.power", to = "sea.power" },
    { from = "sea.current_u", to = "fish.current_u" },
    { from = "sea.current_v", to = "fish.current_v" },
  },
  step = 0.05,
  stop = 20,
  algorithm = "jacobi",
  record = {
    "fish.x", "fish.y", "fish.theta", "fish.speed", "fish.power",
    "fish.cross_track_error", "fish.waypoint_index",
    "sea.current_u", "sea.current_v", "sea.energy", "sea.state_of_charge",
  },
  plots = {
    trajectory = { "fish.x", "fish.y" },
    variables = { "fish.speed", "fish.cross_track_error", "sea.current_v", "sea.state_of_charge" },
  },
}
