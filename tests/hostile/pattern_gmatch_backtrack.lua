-- hostile: string.gmatch whose every step backtracks
-- expect: instruction budget

local G = {}
function G:update(state)
  local s = string.rep("a", 30)
  for w in s:gmatch(string.rep("a*", 30) .. "b") do end
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
