% expect: no diagnostics
/* Every construct of the language, used correctly: this file must stay clean.
   A three-level hierarchy: the meta policy picks `errand`, which picks options. */
:- env meetingroom with n_buildings = 2, n_floors = 3, floor_shape = [11, 11],
    walls_fixed = false, goal = "target".

:- type agent = [agent].

:- valuation on_target_floor(agent).
:- valuation below_target(agent).
:- valuation above_target(agent).
:- valuation in_elevator(agent).
:- valuation in_target_building(agent) = "nudge_dsl.envs.meetingroom.valuations".
:- valuation wall_north(agent) = "nudge_dsl.envs.meetingroom.valuations:wall_north".
:- valuation is_stuck(agent) = "golden_valuations.py".
:- valuation far(agent) = "golden_valuations.py:far_from_target".

:- option to_target(agent) over [north, east, south, west]
    with hidden = [16, 16], checkpoint = "../../rules/pretrained/to_target.pt", frozen = true.
:- option to_elevator(agent) over [north, east, south, west]
    with frozen = [actor, terminator].
:- option errand(agent) over [to_target, to_elevator, next, prev].
:- action ride_up(agent) = next.

% Derived predicates chain into other rules.
off_floor(X) :- in_target_building(X), not on_target_floor(X).
must_climb(X) :- off_floor(X), below_target(X).
must_descend(X) :- off_floor(X), \+ below_target(X), above_target(X).
changing_floor(X) :- must_climb(X).
changing_floor(X) :- must_descend(X).

0.9 :: errand(X) :- changing_floor(X), in_target_building(X).
errand(X) :- is_stuck(X), far(X), not wall_north(X).  % a trailing comment
0.25 :: ride_up(X) :- in_elevator(X), must_climb(X).
ride_up(agent) :- in_elevator(agent), below_target(agent).
