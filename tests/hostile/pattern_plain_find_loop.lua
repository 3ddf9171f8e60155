-- hostile: plain find of a near-miss needle in a loop
-- expect: instruction budget

local G = {}
function G:update(state)
  local s = string.rep("a", 1 << 20)
  local p = string.rep("a", 1 << 19) .. "b"
  while true do s:find(p, 1, true) end
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
