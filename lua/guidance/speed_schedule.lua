--- Speed scheduling by burst and coast: while the vehicle is slower than
--- `target_speed - band`, request a C-start burst (tail root +theta_max,
--- -theta_max, +theta_max/2, 0 over `duration`, the seed's acceleration
--- maneuver), then coast at least `coast` seconds before the next one. Between
--- bursts the `inner` guidance steers.
---
--- theta_max is either fixed, or predicted by the seed's acceleration law
--- (Galls & Rediniotis 2007, Eq. 42), theta_max = h(dV, V), from a network
--- with inputs {dV, V} (m/s) and output theta_max (rad), limited to ±80°.
local M = {}
M.__index = M

local CSTART_LIMIT = math.rad(80)

--- opts: inner (a guidance object, required), target_speed (m/s, or a
--- function of t), band (m/s, default 0.05), theta_max (rad) or network (a
--- weights file or a network), duration (s, default 2.0 = the seed's dTa),
--- coast (s, default 1.0).
function M.new(opts)
  opts = opts or {}
  assert(opts.inner and opts.inner.update, "speed_schedule: `inner` guidance is required")
  assert(opts.target_speed, "speed_schedule: `target_speed` is required")
  local net = opts.network
  if type(net) == "string" then
    net = biofish.ann.load(net)
  end
  assert(opts.theta_max or net, "speed_schedule: give `theta_max` or `network`")
  if net then
    assert(net:n_inputs() == 2 and net:n_outputs() == 1,
      "speed_schedule: the network must have 2 inputs (dV, V) and 1 output")
  end
  local self = setmetatable({
    inner = opts.inner,
    target_speed = opts.target_speed,
    band = opts.band or 0.05,
    theta_max = opts.theta_max,
    net = net,
    duration = opts.duration or 2.0,
    coast = opts.coast or 1.0,
    burst_end = -math.huge,
    next_burst = -math.huge,
    bursts = 0,
  }, M)
  assert(self.duration > 0 and self.coast >= 0 and self.band >= 0,
    "speed_schedule: duration > 0, coast >= 0 and band >= 0")
  return self
end

function M:target(t)
  if type(self.target_speed) == "function" then
    return self.target_speed(t)
  end
  return self.target_speed
end

--- theta_max for a speed deficit dv at speed v, rad.
function M:burst_angle(dv, v)
  local theta = self.theta_max or self.net:eval({ dv, v })[1]
  return math.max(-CSTART_LIMIT, math.min(CSTART_LIMIT, theta))
end

function M:update(state)
  local t = state.t
  if t < self.burst_end then
    return nil -- the burst runs its course
  end
  local dv = self:target(t) - state.speed
  if dv > self.band and t >= self.next_burst then
    self.burst_end = t + self.duration
    self.next_burst = self.burst_end + self.coast
    self.bursts = self.bursts + 1
    biofish.log(string.format("burst %d: dV = %.3f m/s", self.bursts, dv))
    return { cstart = { theta_max = self:burst_angle(dv, state.speed), duration = self.duration } }
  end
  return self.inner:update(state)
end

return M
