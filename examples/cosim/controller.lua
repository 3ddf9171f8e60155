-- The same sea, with the controller in the system file: on_step generates
-- the spine's travelling wave and steers it towards each waypoint in turn
-- by a line-of-sight heading law, switching waypoints within 1.5 m, and
-- records the heading error and the distance to go. The callback runs at
-- every communication point (sample-and-hold over the 0.05 s step).
local waypoints = { { 6, 0 }, { 6, 6 }, { 0, 6 } }
local active = 1

local function wrap(a)
  return (a + math.pi) % (2 * math.pi) - math.pi
end

return {
  name = "controller",
  fmus = {
    { name = "fish", path = "../../target/fmu/BioFish.fmu", parameters = { dt = 0.0025 } },
    {
      name = "sea",
      path = "../../target/fmu/CurrentModel.fmu",
      parameters = { zone_y_min = 2, zone_y_max = 4, zone_v = -0.3, battery_capacity = 2000 },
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
  algorithm = "gauss_seidel",
  order = { "fish", "sea" },
  rollback = { min_step = 0.0125 },
  record = { "fish.x", "fish.y", "fish.theta", "fish.speed", "sea.current_v", "sea.energy" },
  derived = { "heading_error", "distance_to_go", "waypoint" },
  plots = {
    trajectory = { "fish.x", "fish.y" },
    variables = { "heading_error", "distance_to_go", "fish.speed", "sea.energy" },
  },
  on_step = function(t, sys)
    local x, y = sys:get("fish.x"), sys:get("fish.y")
    local wp = waypoints[active]
    local dx, dy = wp[1] - x, wp[2] - y
    local distance = math.sqrt(dx * dx + dy * dy)
    if distance < 1.5 and active < #waypoints then
      active = active + 1
    elseif distance < 1.5 then
      sys:stop("reached the last waypoint")
    end
    local err = wrap(math.atan(dy, dx) - sys:get("fish.theta"))
    local bias = math.max(-0.25, math.min(0.25, 0.5 * err))
    for i = 1, 6 do
      local wave = 0.15 * (i / 6) * math.sin(2 * math.pi * 1.0 * t - 0.7 * i)
      sys:set("fish.joint_angle[" .. i .. "]", wave - (i >= 4 and bias / 3 or 0))
    end
    sys:record("heading_error", err)
    sys:record("distance_to_go", distance)
    sys:record("waypoint", active)
  end,
}
