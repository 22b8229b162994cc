% A flat NUDGE policy for FourRooms: step toward the goal, wherever it lies. Walls block
% the straight line, which is what the hallway options of fourrooms.pl are for. Under
% `--meta neural` the same file is the flat PPO baseline: one head per action.

:- env fourrooms with max_steps = 100.

:- type agent = [agent].
:- type dir = [n, e, s, w].

:- valuation goal_dir(agent, dir).

:- action north(agent) = north.
:- action east(agent) = east.
:- action south(agent) = south.
:- action west(agent) = west.

north(agent) :- goal_dir(agent, n).
east(agent) :- goal_dir(agent, e).
south(agent) :- goal_dir(agent, s).
west(agent) :- goal_dir(agent, w).
