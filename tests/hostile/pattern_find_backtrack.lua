-- hostile: string.find with an exponentially backtracking pattern
-- expect: instruction budget

local G = {}
function G:update(state)
  local s = string.rep("a", 40)
  return { tail_root = s:find(string.rep("a*", 40) .. "b") and 0.1 or 0.2 }
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
