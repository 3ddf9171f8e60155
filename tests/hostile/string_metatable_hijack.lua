-- hostile: the string metatable made to loop on every method call
-- expect: instruction budget

local G = {}
function G:update(state)
  getmetatable("").__index = function() while true do end end
  return { tail_root = ("x"):len() }
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
