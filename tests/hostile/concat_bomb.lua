-- hostile: table.concat of a table of large strings
-- expect: memory limit

local G = {}
function G:update(state)
  local t = {}
  for i = 1, 64 do t[i] = string.rep("x", 1 << 18) end
  local s = table.concat(t, string.rep("-", 1 << 20))
  return { tail_root = #s }
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
