% A flat NUDGE policy for KeyDoor: rules over the six primitive actions that walk to the
% key, pick it up, walk to the door, open it and walk to the goal. Under `--meta neural`
% the same file is the flat PPO baseline: one head per action, on the same observation.

:- env keydoor with width = 11, height = 7, max_steps = 150.

:- type agent = [agent].
:- type dir = [n, e, s, w].

:- valuation has_key(agent).
:- valuation door_open(agent).
:- valuation on_key(agent).
:- valuation next_to_door(agent).
:- valuation key_dir(agent, dir).
:- valuation door_dir(agent, dir).
:- valuation goal_dir(agent, dir).

:- action north(agent) = north.
:- action east(agent) = east.
:- action south(agent) = south.
:- action west(agent) = west.
:- action pickup(agent) = pickup.
:- action open(agent) = open.

% the way to go: to the key, then to the door, then (through it) to the goal
way(D) :- not has_key(agent), key_dir(agent, D).
way(D) :- has_key(agent), not door_open(agent), door_dir(agent, D).
way(D) :- door_open(agent), goal_dir(agent, D).

north(agent) :- way(n).
east(agent) :- way(e).
south(agent) :- way(s).
west(agent) :- way(w).
pickup(agent) :- on_key(agent).
open(agent) :- has_key(agent), not door_open(agent), next_to_door(agent).
