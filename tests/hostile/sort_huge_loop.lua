-- hostile: sorting a large table again and again
-- expect: instruction budget

local G = {}
function G:update(state)
  local t = {}
  for i = 1, 100000 do t[i] = (i * 7919) % 100000 end
  while true do table.sort(t) end
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
