-- hostile: an error value whose __tostring loops
-- expect: error object is a table|instruction budget

local G = {}
function G:update(state)
  error(setmetatable({}, { __tostring = function() while true do end end }))
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
