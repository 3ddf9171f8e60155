---@meta
-- LuaLS type stubs for biofish mission scripts. Point your editor's
-- Lua language server at this folder ("workspace.library": ["lua/types"]) to
-- get completion for the mission table, the guidance state and the biofish API.
-- Angles are in rad, lengths in m, times in s, all in the inertial frame
-- unless stated. The full format is in docs/lua.md.

---@alias biofish.Point number[] # { x, y }, m

---@class biofish.Segment
---@field index integer   # 1-based: the segment from waypoints[index] to waypoints[index + 1]
---@field from biofish.Point
---@field to biofish.Point
---@field course number   # path angle alpha_k, rad
---@field length number   # m

---@class biofish.Path
local Path = {}
---Along-track and cross-track distance (positive left of the path) of (x, y) on the active segment.
---@param x number
---@param y number
---@return number along_track
---@return number cross_track
function Path:project(x, y) end
---The point `distance` m ahead of the projection of (x, y) along the path (carried round corners).
---@param x number
---@param y number
---@param distance number
---@return number x
---@return number y
function Path:lookahead(x, y, distance) end
---@return biofish.Segment
function Path:segment() end
---1-based index of the waypoint steered to.
---@return integer
function Path:waypoint_index() end
---@return boolean
function Path:finished() end
---@return biofish.Point[]
function Path:waypoints() end
---Advances past every waypoint (x, y) has reached; true if the target changed.
---Not allowed on the mission path (`state.path`), which the vehicle advances.
---@param x number
---@param y number
---@return boolean
function Path:update(x, y) end

---@class biofish.Network
local Network = {}
---Evaluates the network (mapminmax, layers, reverse mapminmax) in Rust.
---@param inputs number[]
---@return number[]
function Network:eval(inputs) end
---@return integer
function Network:n_inputs() end
---@return integer
function Network:n_outputs() end
---@return string[]  # the names of the inputs, in order (the file's `inputs`)
function Network:input_names() end

---@class biofish.Switching
---@field kind "circle_of_acceptance"|"along_track"
---@field radius? number  # m, circle of acceptance
---@field margin? number  # m, along track

-- biofish.State: generated from the output schema by `cargo xtask docs`, do not edit
---What guidance sees at every sample (docs/outputs.md lists every output).
---@class biofish.State
---@field t number # Simulation time from the start of the run, s
---@field x number # Centre of mass, inertial x, m
---@field y number # Centre of mass, inertial y, m
---@field theta number # Heading: the body axis against the inertial x axis, counter-clockwise positive (the body pitch of the seed), rad
---@field u number # Centre-of-mass velocity along the body axis (forward), m/s
---@field v number # Centre-of-mass velocity across the body axis (to port), m/s
---@field omega number # Yaw rate d(theta)/dt, counter-clockwise positive, rad/s
---@field speed number # Centre-of-mass speed, m/s
---@field joint_torque number[] # Actuated joint torque Q1..Q6, N.m
---@field tail_angle number[] # Passive tail joint angle q7..q16, rad
---@field force_x number # Total fluid force, inertial x, N
---@field force_y number # Total fluid force, inertial y, N
---@field moment number # Fluid moment about the centre of mass, N.m
---@field power number # Actuator power, sum of Q_i dq_i/dt, W
---@field wake_vortices integer # Number of free vortices in the wake
---@field cross_track_error number # Mission: signed distance from the active leg, positive left of the path, m
---@field waypoint_index integer # Mission: index of the waypoint steered to (1-based)
---@field tail_root_angle number # Tail-root deflection theta_6 against the body frame, rad
---@field energy number # Actuator energy spent so far, J
---@field spine_angle number[] # Actuated joint angle q1..q6, rad
---@field vx number # Centre-of-mass velocity, inertial x, m/s
---@field vy number # Centre-of-mass velocity, inertial y, m/s
---@field course number # Direction of the velocity, atan2(vy, vx), rad
---@field gamma_total number # Bound plus wake circulation (zero by Kelvin's theorem), m2/s
---@field along_track number # Mission: along-track distance on the active leg, m
---@field finished boolean # Mission: the last waypoint has been reached
---@field current_u number # Ambient current, inertial x (an input of BioFish.fmu), m/s
---@field current_v number # Ambient current, inertial y (an input of BioFish.fmu), m/s
---@field sample_time number # s between guidance calls
---@field segment biofish.Segment # the active segment
---@field path biofish.Path # the mission path (read only)
-- end of biofish.State

---@class biofish.CStart
---@field theta_max number      # rad, |theta_max| <= 80 deg
---@field duration? number      # Delta T_a, s (default 2.0)

---@class biofish.Undulate
---@field amplitude number      # tail-root amplitude, rad, |.| <= 60 deg
---@field frequency number      # Hz, > 0

---What guidance returns: exactly one of tail_root, joint_angles, cstart, undulate; or nil to keep the last command.
---@class biofish.Command
---@field tail_root? number     # rad, |.| <= 60 deg
---@field ramp_time? number     # s, > 0, with tail_root (default: sample_time)
---@field joint_angles? number[] # q1..q6, rad, |sum| <= 80 deg
---@field cstart? biofish.CStart
---@field undulate? biofish.Undulate

---@class biofish.Guidance
---@field update fun(self: biofish.Guidance, state: biofish.State): biofish.Command|nil

---The table a mission file returns. Any other key is a vehicle parameter
---(SimConfig): mass, inertia, com_fraction, chord, span, fluid_density, panels,
---dt, tail_stiffness, tail_damping, initial_x, initial_y, drag, coupling,
---servo_frequency; an unknown key is an error.
---@class biofish.Mission
---@field name? string
---@field duration number            # s of simulated time
---@field sample_time? number        # s between guidance calls (default 0.5)
---@field waypoints biofish.Point[]  # at least 2
---@field switching? biofish.Switching # default: circle of acceptance, 1 m
---@field guidance biofish.Guidance
---@field initial_speed? number      # m/s
---@field initial_heading? number    # rad

---@class biofish
biofish = {}

---Logs a message (arguments joined by tabs) with the simulation time. `print` does the same.
---@param ... any
function biofish.log(...) end

biofish.path = {}
---@param waypoints biofish.Point[]
---@param switching? biofish.Switching
---@return biofish.Path
function biofish.path.new(waypoints, switching) end

biofish.ann = {}
---Loads a weights file (format biofish-mlp-1) relative to the script folder.
---@param path string
---@return biofish.Network
function biofish.ann.load(path) end
---@param text string
---@return biofish.Network
function biofish.ann.from_json(text) end
