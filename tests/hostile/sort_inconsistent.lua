-- hostile: table.sort with an inconsistent comparator
-- expect: invalid order function

local G = {}
function G:update(state)
  local t = {}
  for i = 1, 200 do t[i] = (i * 7919) % 200 end
  table.sort(t, function(a, b) return true end)
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
