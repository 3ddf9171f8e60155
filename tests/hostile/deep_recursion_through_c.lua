-- hostile: recursion through a library function (gsub calling itself)
-- expect: stack overflow|C stack|instruction budget

local G = {}
function G:update(state)
  local function f(s) return (s:gsub(".", f)) end
  f(string.rep("x", 10))
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
