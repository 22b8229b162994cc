% ω-NUDGE for KeyDoor: fetch the key, open the door, reach the goal. Each stage is an
% option with a goal; the logic meta policy chooses the stage from what holds now.

:- env keydoor with width = 11, height = 7, max_steps = 150.

:- type agent = [agent].

:- valuation has_key(agent).
:- valuation door_open(agent).
:- valuation at_goal(agent).

:- option get_key(agent) over [north, east, south, west, pickup]
    until has_key(agent)
    within 40
    with hidden = [64, 64].
:- option open_door(agent) over [north, east, south, west, open]
    until door_open(agent)
    within 40
    with hidden = [64, 64].
:- option to_goal(agent) over [north, east, south, west]
    until at_goal(agent)
    within 40
    with hidden = [64, 64].

get_key(agent) :- not has_key(agent).
open_door(agent) :- has_key(agent), not door_open(agent).
to_goal(agent) :- door_open(agent).
