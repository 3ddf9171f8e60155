-- hostile: a to-be-closed variable whose __close loops
-- expect: instruction budget

local G = {}
function G:update(state)
  local x <close> = setmetatable({}, { __close = function() while true do end end })
  return nil
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
