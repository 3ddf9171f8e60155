-- The swimming start the seed compares its fast start with (Fig. 17b): from
-- 0.11 c/s along -x, the tail root undulates continuously (30°, 1 Hz) until
-- the speed is steady.
local Swim = {}
function Swim.update(_, state)
  if state.t < 0.25 then
    return nil
  end
  if not Swim.started then
    Swim.started = true
    return { undulate = { amplitude = math.rad(30), frequency = 1.0 } }
  end
  return nil
end
return {
  name = "seed_acceleration_1_swim",
  dt = 0.0025, -- the seed's step, as the training data
  -- far-wake amalgamation at the library's default (the training runs keep every
  -- vortex; docs/training.md gives what the merging changes in these cases)
  duration = 20.0,
  sample_time = 0.25,
  initial_speed = 0.11,
  initial_heading = math.pi,
  waypoints = { { 0, 0 }, { -30, 0 } },
  guidance = Swim,
}
