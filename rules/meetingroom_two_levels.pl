% Two levels of options for MeetingRoom: the logic meta policy decides whether to change
% floors or to reach the target; `change_floor` (neural) sequences the trip to the
% elevator and the ride, each itself a neural option over actions. Every option has a
% goal, so each level learns from its own: `change_floor` from reaching the target floor,
% its children from reaching the elevator and from the ride.
:- env meetingroom with n_buildings = 1, n_floors = 4, max_steps = 100.
:- type agent = [agent].
:- valuation on_target_floor(agent).
:- valuation not_on_target_floor(agent).
:- valuation in_elevator(agent).
:- valuation at_target(agent).

:- option to_target(agent) over [north, east, south, west, next, prev]
    until at_target(agent)
    within 40
    with hidden = [64, 64], extrinsic = 1.0.
:- option to_elevator(agent) over [north, east, south, west, next, prev]
    until in_elevator(agent)
    within 40
    with hidden = [64, 64], extrinsic = 1.0.
:- option switch_floor(agent) over [north, east, south, west, next, prev]
    until on_target_floor(agent)
    within 10
    with hidden = [64, 64], extrinsic = 1.0.
:- option reach_target(agent) over [to_target]
    until at_target(agent)
    with hidden = [64, 64], extrinsic = 1.0.
:- option change_floor(agent) over [to_elevator, switch_floor]
    until on_target_floor(agent)
    within 60
    with hidden = [64, 64], extrinsic = 1.0.

reach_target(X) :- on_target_floor(X).
change_floor(X) :- not_on_target_floor(X).
