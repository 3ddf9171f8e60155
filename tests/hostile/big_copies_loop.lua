-- hostile: a loop whose every instruction copies megabytes (only the watchdog or a limit stops it)
-- expect: watchdog|instruction budget|memory limit

local G = {}
function G:update(state)
  local s = string.rep("x", 4 << 20)
  while true do local y = s .. "a" end
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
