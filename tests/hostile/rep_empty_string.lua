-- hostile: string.rep of an empty string 10^15 times, in a loop (the C loop runs n times)
-- expect: instruction budget

local G = {}
function G:update(state)
  while true do
    string.rep("", 1e15)
    string.rep("", 1e15, "")
  end
end
return { duration = 1, sample_time = 0.1, waypoints = { {0, 0}, {10, 0} }, guidance = G }
