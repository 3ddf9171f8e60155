-- hostile: a table grown until the heap is full
-- expect: memory limit

local G = {}
function G:update(state)
  local t = {}
  local i = 0
  while true do
    i = i + 1
    t[i] = string.rep("x", 4096) .. i
  end
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
