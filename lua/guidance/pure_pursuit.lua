--- Pure pursuit: steer the course straight at a target point.
---
--- Without `lookahead` the target is the active waypoint itself (the classic
--- pure-pursuit guidance law); with it, the carrot `lookahead` metres ahead of
--- the vehicle's projection along the path (carried round corners).
---
---     course_d = atan2(y_t - y, x_t - x)
---
--- Reference: T. I. Fossen, Handbook of Marine Craft Hydrodynamics and Motion
--- Control, Wiley 2011, §10.3.1 (pure pursuit).
local steering = require("guidance.steering")

local M = {}
M.__index = M

--- opts: lookahead (m, > 0, optional) and the steering options.
function M.new(opts)
  opts = opts or {}
  assert(opts.lookahead == nil or (type(opts.lookahead) == "number" and opts.lookahead > 0),
    "pure_pursuit: lookahead must be a number > 0 or nil")
  return setmetatable({ lookahead = opts.lookahead, steer = steering.new(opts) }, M)
end

--- The point aimed at, m.
function M:target(state)
  if self.lookahead then
    return state.path:lookahead(state.x, state.y, self.lookahead)
  end
  local to = state.segment.to
  return to[1], to[2]
end

function M:update(state)
  local tx, ty = self:target(state)
  return self.steer:command(state, math.atan(ty - state.y, tx - state.x))
end

return M
