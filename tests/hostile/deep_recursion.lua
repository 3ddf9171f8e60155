-- hostile: unbounded non-tail recursion
-- expect: stack overflow|memory limit

local G = {}
function G:update(state)
  local function f(n) return 1 + f(n + 1) end
  return { tail_root = f(1) }
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
