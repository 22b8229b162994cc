% ω-NUDGE for MiniGrid's UnlockPickup: the box is behind a locked door. Fetch the key, open
% the door, put the key down (the agent carries one object at a time), pick up the box.
% `get_box` may drop too: a key put down in the doorway blocks the way until it is moved.

:- env gym("MiniGrid-UnlockPickup-v0")
    with features = "nudge_dsl.envs.minigrid:ObjectView".

:- type agent = [agent].
:- type thing = [key, door, box].

:- valuation holding(agent, thing).
:- valuation door_open(thing).
:- valuation carrying_nothing(agent).

:- option get_key(agent) over [left, right, forward, pickup]
    until holding(agent, key)
    within 60
    with hidden = [64, 64].
:- option open_door(agent) over [left, right, forward, toggle]
    until door_open(door)
    within 60
    with hidden = [64, 64].
:- option drop_key(agent) over [left, right, forward, drop]
    until carrying_nothing(agent)
    within 20
    with hidden = [64, 64].
:- option get_box(agent) over [left, right, forward, pickup, drop]
    until holding(agent, box)
    within 60
    with hidden = [64, 64].

get_key(agent) :- not holding(agent, key), not door_open(door).
open_door(agent) :- holding(agent, key), not door_open(door).
drop_key(agent) :- holding(agent, key), door_open(door).
get_box(agent) :- carrying_nothing(agent), door_open(door).
