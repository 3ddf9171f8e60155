-- hostile: table.move over 2^62 indices
-- expect: instruction budget

local G = {}
function G:update(state)
  table.move({}, 1, 1 << 62, 2)
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
