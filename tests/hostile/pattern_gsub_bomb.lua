-- hostile: string.gsub growing its result beyond the memory limit
-- expect: memory limit

local G = {}
function G:update(state)
  local s = string.rep("x", 1 << 16)
  local big = string.rep("y", 1 << 12)
  s:gsub(".", big)
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
