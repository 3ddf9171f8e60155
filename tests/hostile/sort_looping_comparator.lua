-- hostile: table.sort whose comparator never returns
-- expect: instruction budget

local G = {}
function G:update(state)
  local t = { 3, 1, 2 }
  table.sort(t, function(a, b) while true do end end)
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
