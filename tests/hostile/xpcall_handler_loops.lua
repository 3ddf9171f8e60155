-- hostile: an xpcall whose message handler loops
-- expect: instruction budget

local G = {}
function G:update(state)
  while true do
    xpcall(error, function() while true do end end)
  end
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
