% learned by a test

:- env meetingroom with n_buildings = 1, n_floors = 4, max_steps = 100.
:- type agent = [agent].
:- valuation on_target_floor(agent).
:- valuation not_on_target_floor(agent).
:- valuation below_target(agent).
:- valuation above_target(agent).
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

% to_target/1
0.93 :: to_target(X) :- on_target_floor(X).

% to_elevator/1
0.71 :: to_elevator(X) :- above_target(X).
0.12 :: to_elevator(X) :- below_target(X).

% switch_floor/1
0.98 :: switch_floor(X) :- in_elevator(X), not_on_target_floor(X).
