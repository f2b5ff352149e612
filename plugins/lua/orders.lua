-- The order library of docs/orders.md, in Lua. Every constant and formula is the contract's,
-- computed in its order; the livescript library (plugins/livescript/orders.live) gives the same
-- tasks.

local REACH = 0.4      -- m: a walk stops with the root this far from the object's centre
local WALK_FADE = 0.3  -- s: the walk's fade-out into the stand
local WALK_BOUND = 6   -- s: what a walk may take beyond twice its distance at the walk's speed

local sqrt = math.sqrt

local function walk_to(o)
  local object = o.object
  local character = live.character()
  local dx = object.position.x - character.position.x
  local dz = object.position.z - character.position.z
  local distance = sqrt(dx * dx + dz * dz)
  local d = live.clip("walk").root_displacement
  local speed = sqrt(d.x * d.x + d.z * d.z) / live.clip("walk").duration
  -- The walk ends itself once it stands at the goal: its end only bounds it.
  local walk_bound = WALK_BOUND + 2 * distance / speed
  if distance - REACH <= 0 then
    live.info("already within reach of " .. object.name)
    return
  end
  live.task{
    name = "walk", mcm = "locomotion", bones = {"all"},
    start = 0, ["end"] = walk_bound, priority = "medium", fade_out = WALK_FADE,
    params = {goal_object = object.name, stop_distance = REACH},
  }
  -- Under the walk, and what it fades into; the hips are left to nobody, so the root stays
  -- where the walk stopped, facing the object.
  live.task{
    name = "stand", mcm = "playback", bones = {"legs", "upper_body"},
    start = 0, priority = "low", params = {clip = "stand"},
  }
  -- Over both, the feet the walk and the stand plant are held where they landed.
  live.task{name = "plant", mcm = "plant", bones = {"legs"}, start = 0, priority = "high"}
end

live.order("walk to <object>", walk_to)
live.order("go to <object>", walk_to)

live.order("grasp <object>", function(o)
  -- The palm onto the face that looks at the character, turned against it (the effector is the
  -- palm's centre); the spine and the shoulder help the arm, the spine least. The fades carry
  -- the arm from the pose under it and back.
  live.task{
    name = "grasp", mcm = "ik", bones = {"spine", "right_arm"},
    start = 0, ["end"] = 3, priority = "high", fade_in = 0.5, fade_out = 0.5,
    params = {chain = {"Spine", "RightHand"}, goal_object = o.object.name, contact = "surface",
              effector_offset = {-0.085, 0, 0}, joint_weights = {0.1, 0.2, 0.5, 1, 1, 1},
              threshold = 0.005},
  }
end)

live.order("look at <object>", function(o)
  -- The head's forward axis aimed at the object from the eyes, the turn shared by the chest,
  -- the neck and the head, the head most.
  live.task{
    name = "look", mcm = "ik", bones = {"Chest", "head"},
    start = 0, ["end"] = 3, priority = "high", fade_in = 0.5, fade_out = 0.5,
    params = {chain = {"Chest", "Head"}, goal_object = o.object.name, aim_axis = {0, 0, 1},
              effector_offset = {0, 0.1, 0.05}, joint_weights = {0.2, 0.5, 1}},
  }
end)

-- The character turns its back to the seat, steps back onto it and stays seated.
local function sit_on(object)
  local character = live.character()
  -- The direction of travel: the sit clip steps backwards, towards the seat.
  local heading = live.atan2(object.position.x - character.position.x,
                             object.position.z - character.position.z)
  live.task{
    name = "sit", mcm = "playback", bones = {"all"},
    start = 0, priority = "medium",
    params = {clip = "sit", init_time = 0.6, root_motion = true, heading_deg = heading},
  }
end

live.order("sit down", function() sit_on(live.object("chair")) end)
live.order("sit on <object>", function(o) sit_on(o.object) end)

live.order("wave", function()
  live.task{
    name = "wave", mcm = "playback", bones = {"right_arm"},
    start = 0, ["end"] = 3.6, priority = "medium", fade_out = 0.4,
    params = {clip = "wave", cyclic = true, init_time = 0.4},
  }
end)
