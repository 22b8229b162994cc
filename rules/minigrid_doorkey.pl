% ω-NUDGE for MiniGrid's DoorKey: fetch the key, open the locked door, reach the goal.
% Any MiniGrid id works through the object-centric ObjectView features and the MiniGrid
% valuation library (the `[minigrid]` extra); each stage is an option with a goal.

:- env gym("MiniGrid-DoorKey-6x6-v0")
    with features = "nudge_dsl.envs.minigrid:ObjectView".

:- type agent = [agent].
:- type thing = [key, door, goal].

:- valuation holding(agent, thing).
:- valuation door_open(thing).
:- valuation at(agent, thing).

:- option get_key(agent) over [left, right, forward, pickup]
    until holding(agent, key)
    within 40
    with hidden = [64, 64].
:- option open_door(agent) over [left, right, forward, toggle]
    until door_open(door)
    within 40
    with hidden = [64, 64].
:- option to_goal(agent) over [left, right, forward]
    until at(agent, goal)
    within 40
    with hidden = [64, 64].

get_key(agent) :- not holding(agent, key), not door_open(door).
open_door(agent) :- holding(agent, key), not door_open(door).
to_goal(agent) :- door_open(door).
