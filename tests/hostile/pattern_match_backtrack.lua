-- hostile: string.match with nested lazy captures over a long subject
-- expect: instruction budget

local G = {}
function G:update(state)
  local s = string.rep("ab", 5000)
  string.match(s, string.rep("(.-)", 30) .. "x")
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
