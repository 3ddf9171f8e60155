-- hostile: a pcall around a runaway loop, itself in a loop
-- expect: instruction budget

local G = {}
function G:update(state)
  while true do
    pcall(function() while true do end end)
  end
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
