% The flat baselines for KeyDoor: one action head per primitive action and no rules,
% for `--meta neural` (flat PPO over the actions, on the same observation).

:- env keydoor with width = 11, height = 7, max_steps = 150.

:- type agent = [agent].

:- action north(agent) = north.
:- action east(agent) = east.
:- action south(agent) = south.
:- action west(agent) = west.
:- action pickup(agent) = pickup.
:- action open(agent) = open.
