-- hostile: string.gsub with a backtracking pattern and a function replacement
-- expect: instruction budget

local G = {}
function G:update(state)
  local s = string.rep("a", 35)
  s:gsub(string.rep("a?", 35) .. string.rep("a", 35) .. "c", function() return "" end)
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
