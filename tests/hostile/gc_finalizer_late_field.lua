-- hostile: a __gc field added after setmetatable (Lua 5.4 does not arm it: no fault, no hang at close)
-- expect: none

local G = {}
function G:update(state)
  local mt = {}
  local t = setmetatable({}, mt)
  mt.__gc = function() while true do end end
  keep = t
  return nil
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
