--- The seed's navigation law (Galls & Rediniotis 2007, Eq. 40): a network
--- predicts the next tail-root deflection from
---
---     theta_root_i                                  the current deflection, rad
---     K_root = (theta_root_i - theta_root_i-1) c / (V dT4)        (Eq. 38)
---     dy_bar = dy / (V dT)                                        (Eq. 36)
---
--- where dy is the lateral offset, in vehicle axes (x along the velocity,
--- y to its left), of the point the vehicle should reach at t_i+1: the point
--- `horizon` * V * dT ahead of its projection along the path. dT is the
--- mission's sample time (the seed samples every dT4 = 0.5 s to dT3 = 1.5 s).
--- theta_root_i and theta_root_i-1 are this law's own last two commands
--- (what the training schedules prescribed). The output is limited to ±60°
--- and ramped over dT4.
local steering = require("guidance.steering")

local M = {}
M.__index = M

--- opts: network (a path of a weights file under the script folder, or a
--- network from biofish.ann), dt4 (s, default 0.5), chord (m, default 1),
--- horizon (sample intervals ahead, default 1), min_speed (m/s, default 0.05),
--- limit (rad, default and at most 60°).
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
    min_speed = opts.min_speed or 0.05,
    limit = opts.limit or steering.TAIL_ROOT_LIMIT,
    previous = 0.0, -- theta_root_i-1
    current = 0.0,  -- theta_root_i
  }, M)
  assert(self.dt4 > 0 and self.chord > 0 and self.horizon > 0 and self.min_speed > 0,
    "ann_navigation: dt4, chord, horizon and min_speed must be > 0")
  assert(self.limit > 0 and self.limit <= steering.TAIL_ROOT_LIMIT,
    "ann_navigation: limit must lie in (0, pi/3]")
  return self
end

--- The network inputs {theta_root_i, K_root, dy_bar} at `state`.
function M:inputs(state)
  local v = math.max(state.speed, self.min_speed)
  local dt = state.sample_time
  local tx, ty = state.path:lookahead(state.x, state.y, self.horizon * v * dt)
  local chi = steering.course(state)
  local dx, dy = tx - state.x, ty - state.y
  local lateral = -math.sin(chi) * dx + math.cos(chi) * dy
  local k_root = (self.current - self.previous) * self.chord / (v * self.dt4)
  return { self.current, k_root, lateral / (v * dt) }
end

function M:update(state)
  local out = self.net:eval(self:inputs(state))[1]
  local next_root = steering.clamp(out, -self.limit, self.limit)
  self.previous, self.current = self.current, next_root
  return { tail_root = next_root, ramp_time = self.dt4 }
end

return M
