--- Lookahead-based line-of-sight (LOS) path following.
---
--- With the active segment's path angle alpha_k and the cross-track error e
--- (positive left of the path), the desired course is
---
---     course_d = alpha_k - atan(e / lookahead)
---
--- so the vehicle aims at the point `lookahead` metres ahead of its
--- projection on the path. Waypoints switch by the mission's `switching`.
--- The course error drives the tail root through `guidance.steering`.
---
--- Reference: T. I. Fossen, Handbook of Marine Craft Hydrodynamics and Motion
--- Control, Wiley 2011, §10.3.2, Eq. (10.73) with K_p = 1/lookahead.
local steering = require("guidance.steering")

local M = {}
M.__index = M

--- opts: lookahead (m, > 0, default 1.5) and the steering options
--- (kp, kd, limit, turn_sign, ramp_time).
function M.new(opts)
  opts = opts or {}
  local lookahead = opts.lookahead or 1.5
  assert(type(lookahead) == "number" and lookahead > 0, "los: lookahead must be a number > 0")
  return setmetatable({ lookahead = lookahead, steer = steering.new(opts) }, M)
end

--- The desired course, rad.
function M:desired_course(state)
  local _, cross = state.path:project(state.x, state.y)
  return state.segment.course - math.atan(cross / self.lookahead)
end

function M:update(state)
  return self.steer:command(state, self:desired_course(state))
end

return M
