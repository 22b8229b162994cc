% Imported from the NUDGE rule set meetingroom_options/.

:- env meetingroom.

:- type image = [img].

:- valuation on_target_floor(image).
:- valuation not_on_target_floor(image).
:- valuation in_target_building(image).
:- valuation not_in_target_building(image).
:- valuation left_of_target_building(image).
:- valuation right_of_target_building(image).
:- valuation on_ground_floor(image).
:- valuation not_on_ground_floor(image).
:- valuation at_entrance(image).
:- valuation north_of_entrance(image).

:- option opt0(image) over [north, east, south, west, next, prev].
:- option opt1_to_elevator(image) over [north, east, south, west, next, prev].
:- option opt2_to_entrance(image) over [north, east, south, west, next, prev].

opt0(X) :- on_target_floor(X).
opt1_to_elevator(X) :- not_on_target_floor(X), in_target_building(X).
opt1_to_elevator(X) :- not_in_target_building(X), not_on_ground_floor(X).
opt2_to_entrance(X) :-
    not_in_target_building(X),
    on_ground_floor(X),
    left_of_target_building(X).
opt2_to_entrance(X) :-
    not_in_target_building(X),
    on_ground_floor(X),
    right_of_target_building(X).
opt2_to_entrance(X) :- at_entrance(X), north_of_entrance(X).
