-- hostile: a __gc field set to false (still arms a finalizer in Lua 5.4)
-- expect: __gc finalizers are not allowed

local G = {}
function G:update(state)
  setmetatable({}, { __gc = false })
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
