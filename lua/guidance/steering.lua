--- Course-to-tail-root steering shared by the path-following laws.
---
--- Course is the direction of the centre of mass's velocity (falling back to
--- the body pitch when the vehicle is at rest). A proportional–derivative law
--- on the course error sets the tail-root deflection:
---
---     tail_root = turn_sign * (kp * wrap(course_d - course) - kd * omega)
---
--- clamped to the navigation limit (±60°).
---
--- The yaw-rate term is off by default: bending the spine swings the body
--- pitch at once (the reaction of the fluid and the tail), so omega is large
--- while the tail moves and damping on it fights the turn it asked for.
---
--- Sign convention: joint angles are positive counter-clockwise, nose to tail.
--- A positive tail-root deflection bends the body into a C that opens to the
--- right of a vehicle swimming nose first, which turns it clockwise; so a
--- counter-clockwise course demand needs a negative deflection: turn_sign = -1.
local M = {}

--- The navigation limit of the tail root, rad (the seed's ±60°).
M.TAIL_ROOT_LIMIT = math.pi / 3
M.TURN_SIGN = -1

--- Wraps an angle to [-pi, pi).
function M.wrap(a)
  return (a + math.pi) % (2 * math.pi) - math.pi
end

function M.clamp(x, lo, hi)
  if x < lo then return lo end
  if x > hi then return hi end
  return x
end

--- The vehicle's course, rad.
function M.course(state)
  if state.speed > 1e-9 then
    return state.course
  end
  return state.theta
end

local Steering = {}
Steering.__index = Steering

--- opts: kp (rad tail per rad course error, default 1.0), kd (s, default 0),
--- limit (rad, default and at most the navigation limit), turn_sign (default -1),
--- ramp_time (s, default: the sample time).
function M.new(opts)
  opts = opts or {}
  local self = setmetatable({
    kp = opts.kp or 1.0,
    kd = opts.kd or 0.0,
    limit = opts.limit or M.TAIL_ROOT_LIMIT,
    turn_sign = opts.turn_sign or M.TURN_SIGN,
    ramp_time = opts.ramp_time,
  }, Steering)
  assert(self.kp >= 0 and self.kd >= 0, "steering: kp and kd must be >= 0")
  assert(self.limit > 0 and self.limit <= M.TAIL_ROOT_LIMIT, "steering: limit must lie in (0, pi/3]")
  assert(self.turn_sign == 1 or self.turn_sign == -1, "steering: turn_sign must be 1 or -1")
  return self
end

--- The command that steers `state` towards the course `desired` (rad).
function Steering:command(state, desired)
  local err = M.wrap(desired - M.course(state))
  local demand = self.kp * err - self.kd * state.omega
  local tail = M.clamp(self.turn_sign * demand, -self.limit, self.limit)
  return { tail_root = tail, ramp_time = self.ramp_time }
end

return M
