-- hostile: string.rep of 1 GiB
-- expect: memory limit

local G = {}
function G:update(state)
  local s = string.rep("x", 1 << 30)
  return { tail_root = #s }
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
