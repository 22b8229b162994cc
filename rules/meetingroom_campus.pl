% ω-NUDGE on a MeetingRoom campus: 2 buildings of 4 floors, the thesis's open case.
% To reach a room in another building the agent rides down to the ground floor, walks to
% the entrance, crosses to the next building, and then goes on as in one building.
% Every option ends on its sub-goal and learns from scratch inside `nudge train`.
% Train it on the fast schedule, which the campus needs (docs/results.md):
%     nudge train rules/meetingroom_campus.pl --preset fast --steps 2000000

:- env meetingroom with n_buildings = 2, n_floors = 4, max_steps = 150.

:- type agent = [agent].

:- valuation on_target_floor(agent).
:- valuation not_on_target_floor(agent).
:- valuation below_target(agent).
:- valuation above_target(agent).
:- valuation in_elevator(agent).
:- valuation at_target(agent).
:- valuation in_target_building(agent).
:- valuation not_in_target_building(agent).
:- valuation on_ground_floor(agent).
:- valuation not_on_ground_floor(agent).
:- valuation in_entrance(agent).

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
:- option to_ground_floor(agent) over [north, east, south, west, next, prev]
    until on_ground_floor(agent)
    within 10
    with hidden = [64, 64], extrinsic = 1.0.
:- option to_entrance(agent) over [north, east, south, west, next, prev]
    until in_entrance(agent)
    within 40
    with hidden = [64, 64], extrinsic = 1.0.
:- option switch_building(agent) over [north, east, south, west, next, prev]
    until in_target_building(agent)
    within 10
    with hidden = [64, 64], extrinsic = 1.0.

% in the target building: as in one building
to_target(X) :- on_target_floor(X).
to_elevator(X) :- in_target_building(X), below_target(X).
to_elevator(X) :- in_target_building(X), above_target(X).
switch_floor(X) :-
    in_elevator(X),
    in_target_building(X),
    not_on_target_floor(X).
% in another building: down to the ground floor, out through the entrance, across
to_elevator(X) :- not_in_target_building(X), not_on_ground_floor(X).
to_ground_floor(X) :-
    in_elevator(X),
    not_in_target_building(X),
    not_on_ground_floor(X).
to_entrance(X) :- not_in_target_building(X), on_ground_floor(X).
switch_building(X) :- in_entrance(X), not_in_target_building(X).
