-- hostile: a backtracking pattern while loading
-- expect-load: instruction budget
local s = string.rep("a", 40)
s:find(string.rep("a*", 40) .. "b")
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = { update = function() end } }
