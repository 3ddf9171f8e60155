-- hostile: a __gc finalizer that loops forever, armed during a guidance call
-- expect: __gc finalizers are not allowed

local G = {}
function G:update(state)
  setmetatable({}, { __gc = function() while true do end end })
  return { tail_root = 0.1 }
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
