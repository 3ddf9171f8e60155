--- Waypoint switching rules for a mission's `switching` field (and for
--- biofish.path.new). The geometry runs in Rust (src/control/path.rs).
local M = {}

--- Reached inside a circle of `radius` metres about the waypoint (default 1).
--- A vehicle passing wider than the radius keeps steering to the waypoint.
function M.circle(opts)
  opts = opts or {}
  return { kind = "circle_of_acceptance", radius = opts.radius or 1.0 }
end

--- Reached once the along-track distance comes within `margin` metres of the
--- segment's end (default 0: the perpendicular through the waypoint). Never misses.
function M.along_track(opts)
  opts = opts or {}
  return { kind = "along_track", margin = opts.margin or 0.0 }
end

return M
