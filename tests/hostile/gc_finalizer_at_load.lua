-- hostile: a looping __gc finalizer armed while loading, which Lua would run as the state closes
-- expect-load: __gc finalizers are not allowed
setmetatable({}, { __gc = function() while true do end end })
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = { update = function() end } }
