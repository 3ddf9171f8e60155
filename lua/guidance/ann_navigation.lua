--- The seed's navigation law (Galls & Rediniotis 2007, Eq. 40): a network
--- predicts the next tail-root deflection from
---
---     theta_root_i                                  the current deflection, rad
---     K_root = (theta_root_i - theta_root_i-1) c / (V dT4)        (Eq. 38)
---     dy_bar = dy / (V dT)                                        (Eq. 36)
---
--- where dy is the lateral offset, in vehicle axes (x along the velocity,
--- y to its left), of the point the vehicle should reach at t_i+1. dT is the
--- mission's sample time (the seed samples every dT4 = 0.5 s to dT3 = 1.5 s).
--- The law looks ahead along the path by d = max(horizon * V * dT, lookahead)
--- from the vehicle's projection on it; the point to reach at t_i+1, V * dT
--- away, lies on the line of sight to that target, so
---
---     dy_bar = (lateral offset of the target) / d
---
--- (with horizon = 1 and no lookahead: the target itself, dy / (V dT)). The
--- look-ahead grows with speed, as the seed's does. dy_bar is limited to
--- +-dy_limit, about the range of the training data.
---
--- The trained network is the inverse model: the training runs map
--- theta_root_i+1 to the displacement, and the network is fitted the other
--- way round, from the displacement wanted to the deflection (Eq. 40 as
--- written), so no search is needed at run time.
---
--- theta_root_i and theta_root_i-1 are this law's own last two commands
--- (what the training schedules prescribed). The output is limited to ±60°
--- and ramped over dT4, as in the training runs.
local steering = require("guidance.steering")

local M = {}
M.__index = M

--- opts: network (a path of a weights file under the script folder, or a
--- network from biofish.ann), dt4 (s, default 0.5), chord (m, default 1),
--- horizon (sample intervals ahead, default 1), lookahead (m, default 0),
--- dy_limit (default 1.1), min_speed (m/s, default 0.05), limit (rad,
--- default and at most 60°).
function M.new(opts)
  opts = opts or {}
  local net = opts.network
  if type(net) == "string" then
    net = biofish.ann.load(net)
  end
  assert(net ~= nil, "ann_navigation: `network` (a weights file or a network) is required")
  assert(net:n_inputs() == 3 and net:n_outputs() == 1,
    "ann_navigation: the network must have 3 inputs and 1 output")
  local self = setmetatable({
    net = net,
    dt4 = opts.dt4 or 0.5,
    chord = opts.chord or 1.0,
    horizon = opts.horizon or 1.0,
    lookahead = opts.lookahead or 0.0,
    dy_limit = opts.dy_limit or 1.1,
    min_speed = opts.min_speed or 0.05,
    limit = opts.limit or steering.TAIL_ROOT_LIMIT,
    previous = 0.0, -- theta_root_i-1
    current = 0.0,  -- theta_root_i
  }, M)
  assert(self.dt4 > 0 and self.chord > 0 and self.horizon > 0 and self.min_speed > 0,
    "ann_navigation: dt4, chord, horizon and min_speed must be > 0")
  assert(self.lookahead >= 0 and self.dy_limit > 0,
    "ann_navigation: lookahead must be >= 0 and dy_limit > 0")
  assert(self.limit > 0 and self.limit <= steering.TAIL_ROOT_LIMIT,
    "ann_navigation: limit must lie in (0, pi/3]")
  return self
end

--- The network inputs {theta_root_i, K_root, dy_bar} at `state`.
function M:inputs(state)
  local v = math.max(state.speed, self.min_speed)
  local dt = state.sample_time
  local d = math.max(self.horizon * v * dt, self.lookahead)
  local tx, ty = state.path:lookahead(state.x, state.y, d)
  local chi = steering.course(state)
  local dx, dy = tx - state.x, ty - state.y
  local lateral = -math.sin(chi) * dx + math.cos(chi) * dy
  local k_root = (self.current - self.previous) * self.chord / (v * self.dt4)
  local dy_bar = steering.clamp(lateral / d, -self.dy_limit, self.dy_limit)
  self.last_lookahead = d
  return { self.current, k_root, dy_bar }
end

--- Forget the last two commands (after another maneuver left the tail root at 0).
function M:reset()
  self.previous, self.current = 0.0, 0.0
end

function M:update(state)
  local out = self.net:eval(self:inputs(state))[1]
  local next_root = steering.clamp(out, -self.limit, self.limit)
  self.previous, self.current = self.current, next_root
  return { tail_root = next_root, ramp_time = self.dt4 }
end

return M
