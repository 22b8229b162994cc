% Two levels of options for MeetingRoom: the logic meta policy decides whether to change
% floors or to reach the target; `change_floor` (neural) sequences the trip to the
% elevator and the ride, each itself a neural option over actions.
:- env meetingroom with n_buildings = 1, n_floors = 4, max_steps = 100.
:- type agent = [agent].
:- valuation on_target_floor(agent).
:- valuation not_on_target_floor(agent).

:- option to_target(agent) over [north, east, south, west, next, prev].
:- option to_elevator(agent) over [north, east, south, west, next, prev].
:- option switch_floor(agent) over [north, east, south, west, next, prev].
:- option reach_target(agent) over [to_target].
:- option change_floor(agent) over [to_elevator, switch_floor].

reach_target(X) :- on_target_floor(X).
change_floor(X) :- not_on_target_floor(X).
