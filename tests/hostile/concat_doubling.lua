-- hostile: a string doubled until it does not fit
-- expect: memory limit

local G = {}
function G:update(state)
  local s = "x"
  while true do s = s .. s end
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
