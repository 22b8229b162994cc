% The six actions of a MeetingRoom campus (4 buildings of 4 floors) as heads, with no
% rules: the flat neural PPO baseline of campus4.toml chooses among them from the raw
% observation (`--meta neural`). A logic policy has nothing to read here.

:- env meetingroom with n_buildings = 4, n_floors = 4, max_steps = 150.

:- type agent = [agent].

:- action north(agent) = north.
:- action east(agent) = east.
:- action south(agent) = south.
:- action west(agent) = west.
:- action next(agent) = next.
:- action prev(agent) = prev.
