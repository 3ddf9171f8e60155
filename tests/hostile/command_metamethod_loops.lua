-- hostile: a command table whose __index loops
-- expect: instruction budget|command

local G = {}
function G:update(state)
  return setmetatable({}, { __index = function() while true do end end, __pairs = function() while true do end end })
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
