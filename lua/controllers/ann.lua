--- Networks in MATLAB's conventions (mapminmax to [-1, 1], tanh, tanh,
--- linear), evaluated in Rust from a JSON weights file (format in
--- docs/lua.md and src/control/ann.rs).
---
---     local ann = require("controllers.ann")
---     local net = ann.load("data/navigation_test.json")
---     local y = net:eval({ 0.1, 0.0, 0.3 })[1]
---
--- ann.new builds a guidance object that feeds state fields to a network and
--- sends its first output as the tail-root command.
local M = {}
M.__index = M

local LIMIT = math.pi / 3

--- A network from a weights file under the script folder.
function M.load(path)
  return biofish.ann.load(path)
end

--- A network from JSON text.
function M.from_json(text)
  return biofish.ann.from_json(text)
end

--- opts: network (a path or a network), inputs (a list of state field names
--- or functions of the state), ramp_time (s, optional), limit (rad, default
--- and at most 60°).
function M.new(opts)
  opts = opts or {}
  local net = opts.network
  if type(net) == "string" then
    net = biofish.ann.load(net)
  end
  assert(net, "controllers.ann: `network` is required")
  assert(type(opts.inputs) == "table" and #opts.inputs == net:n_inputs(),
    "controllers.ann: `inputs` must list one entry per network input")
  local limit = opts.limit or LIMIT
  assert(limit > 0 and limit <= LIMIT, "controllers.ann: limit must lie in (0, pi/3]")
  return setmetatable({ net = net, inputs = opts.inputs, ramp_time = opts.ramp_time, limit = limit }, M)
end

function M:update(state)
  local x = {}
  for i, input in ipairs(self.inputs) do
    if type(input) == "function" then
      x[i] = input(state)
    else
      x[i] = state[input]
      assert(type(x[i]) == "number", "controllers.ann: state has no number `" .. tostring(input) .. "`")
    end
  end
  local y = self.net:eval(x)[1]
  return { tail_root = math.max(-self.limit, math.min(self.limit, y)), ramp_time = self.ramp_time }
end

return M
