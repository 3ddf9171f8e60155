--- The seed's navigation law (Galls & Rediniotis 2007, Eq. 40): a network
--- predicts the next tail-root deflection from
---
---     theta_root_i                                  the current deflection, rad
---     K_root = (theta_root_i - theta_root_i-1) c / (V dT4)        (Eq. 38)
---     dy_bar = dy / (V dT)                                        (Eq. 36)
---
--- where dy is the lateral offset, in vehicle axes (x along the velocity, or
--- along the body's heading for a network whose third input is named
--- `dy_bar_body`; y to its left), of the point the vehicle should reach at
--- t_i+1. dT is the mission's sample time (the seed samples every dT4 = 0.5 s
--- to dT3 = 1.5 s).
---
--- One network per dT: the same inputs need another deflection at another
--- dT (docs/training.md), so without a `network` option the law loads
--- `ann/navigation_dt<dT>.json` (dT as %g writes it: 0.5, 0.75, 1, 1.25, 1.5,
--- the shipped ones) for the mission's `sample_time` at its first update, and
--- stops the mission with a clear error if there is none for that dT.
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
--- network from biofish.ann; default: the shipped network for the mission's
--- sample_time, `networks .. "_dt" .. sample_time .. ".json"`), networks (the
--- prefix of those files, default "ann/navigation"), dt4 (s, default 0.5), chord (m, default 1),
--- horizon (sample intervals ahead, default 1), lookahead (m, default 0),
--- dy_limit (default 1.1), min_speed (m/s, default 0.05), limit (rad,
--- default and at most 60°).
function M.new(opts)
  opts = opts or {}
  local net = opts.network
  if type(net) == "string" then
    net = biofish.ann.load(net)
  end
  local self = setmetatable({
    networks = opts.networks or "ann/navigation",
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
  assert(type(self.networks) == "string", "ann_navigation: `networks` must be a file prefix")
  self.fixed = net ~= nil -- a `network` option serves every sample time
  if self.fixed then
    self:use(net)
  end
  assert(self.dt4 > 0 and self.chord > 0 and self.horizon > 0 and self.min_speed > 0,
    "ann_navigation: dt4, chord, horizon and min_speed must be > 0")
  assert(self.lookahead >= 0 and self.dy_limit > 0,
    "ann_navigation: lookahead must be >= 0 and dy_limit > 0")
  assert(self.limit > 0 and self.limit <= steering.TAIL_ROOT_LIMIT,
    "ann_navigation: limit must lie in (0, pi/3]")
  return self
end

--- Steer with `net` (3 inputs, 1 output); its third input's name says the
--- axes of dy: `dy_bar_body` body axes, anything else velocity axes.
function M:use(net)
  assert(type(net) == "userdata" and net.n_inputs ~= nil,
    "ann_navigation: `network` must be a weights file or a network from biofish.ann")
  assert(net:n_inputs() == 3 and net:n_outputs() == 1,
    "ann_navigation: the network must have 3 inputs and 1 output")
  self.net = net
  self.body_axes = net:input_names()[3] == "dy_bar_body"
end

--- The shipped network for sample time `dt` (loaded once).
function M:network_for(dt)
  if self.net == nil or self.net_dt ~= dt then
    local file = string.format("%s_dt%g.json", self.networks, dt)
    local ok, net = pcall(biofish.ann.load, file)
    if not ok then
      error(string.format("ann_navigation: no navigation network for sample_time = %g s (%s: %s); "
        .. "the shipped ones are for 0.5, 0.75, 1, 1.25 and 1.5 s, or give `network`",
        dt, file, tostring(net):match("[^\n]*")), 0)
    end
    self:use(net)
    self.net_dt = dt
  end
  return self.net
end

--- The network inputs {theta_root_i, K_root, dy_bar} at `state`.
function M:inputs(state)
  local v = math.max(state.speed, self.min_speed)
  local dt = state.sample_time
  local d = math.max(self.horizon * v * dt, self.lookahead)
  local tx, ty = state.path:lookahead(state.x, state.y, d)
  local chi = self.body_axes and state.theta or steering.course(state)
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
  local net = self.fixed and self.net or self:network_for(state.sample_time)
  local out = net:eval(self:inputs(state))[1]
  local next_root = steering.clamp(out, -self.limit, self.limit)
  self.previous, self.current = self.current, next_root
  return { tail_root = next_root, ramp_time = self.dt4 }
end

return M
