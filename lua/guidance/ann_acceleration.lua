--- The seed's acceleration law (Galls & Rediniotis 2007, Eq. 42):
--- theta_max = h(dV, V), a network trained on the C-starts of its Fig. 12
--- (tail root +theta_max, -theta_max, +theta_max/2, 0 over dTa), used by the
--- seed's four-step procedure:
---
---   1. at t_i, the speed change needed: dV = target_speed - V;
---   2. theta_max = h(dV, V) from the network (limited to [0, 80°]);
---   3. the C-start from t_i to t_i + dTa;
---   4. advance, and return to 1.
---
--- Steps 1–3 run only inside the window [start, stop) and when dV exceeds
--- `band`; a fixed `theta_max` replaces the network (the seed's acceleration
--- case 1 sets 80°). Outside a burst the `inner` guidance steers (a straight
--- spine without one); after a burst the inner law's memory of its last
--- commands is reset (`inner:reset()`), since the C-start leaves the tail root
--- at 0.
local M = {}
M.__index = M

local CSTART_LIMIT = math.rad(80)

--- opts: network (a weights file or a network, 2 inputs {dV, V} in m/s, output
--- theta_max in rad) or theta_max (rad); target_speed (m/s) or delta_v (m/s,
--- the change asked for at the first burst); inner (guidance, optional);
--- start (s, default 0), stop (s, default: never), duration (dTa, s, default
--- 2.0), band (m/s, default 0.05), max_bursts (default: no limit).
function M.new(opts)
  opts = opts or {}
  local net = opts.network
  if type(net) == "string" then
    net = biofish.ann.load(net)
  end
  assert(opts.theta_max or net, "ann_acceleration: give `network` or `theta_max`")
  if net then
    assert(net:n_inputs() == 2 and net:n_outputs() == 1,
      "ann_acceleration: the network must have 2 inputs (dV, V) and 1 output")
  end
  assert(opts.target_speed or opts.delta_v or opts.theta_max,
    "ann_acceleration: give `target_speed` or `delta_v`")
  local self = setmetatable({
    net = net,
    theta_max = opts.theta_max,
    target_speed = opts.target_speed,
    delta_v = opts.delta_v,
    inner = opts.inner,
    start = opts.start or 0.0,
    stop = opts.stop or math.huge,
    duration = opts.duration or 2.0,
    band = opts.band or 0.05,
    max_bursts = opts.max_bursts or math.huge,
    burst_end = -math.huge,
    bursts = 0,
    in_burst = false,
  }, M)
  assert(self.duration > 0 and self.band >= 0, "ann_acceleration: duration > 0 and band >= 0")
  return self
end

--- Step 2: theta_max for a speed change dv at speed v, rad.
function M:burst_angle(dv, v)
  local theta = self.theta_max or self.net:eval({ dv, v })[1]
  return math.max(0.0, math.min(CSTART_LIMIT, theta))
end

function M:update(state)
  local t = state.t
  if t < self.burst_end - 1e-9 then
    return nil -- step 3: the burst runs its course
  end
  if self.in_burst then
    self.in_burst = false
    if self.inner and self.inner.reset then
      self.inner:reset()
    end
  end
  if t >= self.start - 1e-9 and t < self.stop and self.bursts < self.max_bursts then
    -- Step 1: the speed change needed.
    local dv
    if self.target_speed then
      dv = self.target_speed - state.speed
    else
      dv = self.delta_v or 0.0
    end
    if dv > self.band or (self.theta_max and not self.target_speed and not self.delta_v) then
      local theta = self:burst_angle(dv, state.speed)
      self.bursts = self.bursts + 1
      self.burst_end = t + self.duration
      self.in_burst = true
      self.last_theta_max = theta
      biofish.log(string.format("C-start %d: V = %.3f m/s, dV = %.3f m/s, theta_max = %.1f deg",
        self.bursts, state.speed, dv, math.deg(theta)))
      return { cstart = { theta_max = theta, duration = self.duration } }
    end
  end
  if self.inner then
    return self.inner:update(state)
  end
  return { tail_root = 0.0 }
end

return M
