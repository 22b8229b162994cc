% Flat NUDGE policy for MeetingRoom (thesis Figure 4.3): 22 rules over the six
% primitive actions. Every predicate takes the one `agent` object, so unlike the
% reference rule set (where 12 wall rules were typed dead) every rule can fire.

:- env meetingroom with n_buildings = 1, n_floors = 4, max_steps = 100.

:- type agent = [agent].

:- valuation north_free(agent).
:- valuation east_free(agent).
:- valuation south_free(agent).
:- valuation west_free(agent).
:- valuation wall_north(agent).
:- valuation wall_east(agent).
:- valuation wall_south(agent).
:- valuation wall_west(agent).
:- valuation north_of_target(agent).
:- valuation east_of_target(agent).
:- valuation south_of_target(agent).
:- valuation west_of_target(agent).
:- valuation north_of_elevator(agent).
:- valuation east_of_elevator(agent).
:- valuation south_of_elevator(agent).
:- valuation west_of_elevator(agent).
:- valuation not_on_target_floor(agent).
:- valuation in_elevator(agent).
:- valuation below_target(agent).
:- valuation above_target(agent).

:- action north(agent) = north.
:- action east(agent) = east.
:- action south(agent) = south.
:- action west(agent) = west.
:- action north_to_target(agent) = north.
:- action east_to_target(agent) = east.
:- action south_to_target(agent) = south.
:- action west_to_target(agent) = west.
:- action north_to_elevator(agent) = north.
:- action east_to_elevator(agent) = east.
:- action south_to_elevator(agent) = south.
:- action west_to_elevator(agent) = west.
:- action next_upper_floor_to_target(agent) = next.
:- action prev_lower_floor_to_target(agent) = prev.
:- action north_bypass_wall(agent) = north.
:- action east_bypass_wall(agent) = east.
:- action south_bypass_wall(agent) = south.
:- action west_bypass_wall(agent) = west.

% Move wherever the way is free.
north(X) :- north_free(X).
east(X) :- east_free(X).
south(X) :- south_free(X).
west(X) :- west_free(X).

% Head for the target.
north_to_target(X) :- south_of_target(X).
east_to_target(X) :- west_of_target(X).
south_to_target(X) :- north_of_target(X).
west_to_target(X) :- east_of_target(X).

% Head for the elevator when the target is on another floor.
north_to_elevator(X) :- not_on_target_floor(X), south_of_elevator(X).
east_to_elevator(X) :- not_on_target_floor(X), west_of_elevator(X).
south_to_elevator(X) :- not_on_target_floor(X), north_of_elevator(X).
west_to_elevator(X) :- not_on_target_floor(X), east_of_elevator(X).

% Ride the elevator toward the target floor.
next_upper_floor_to_target(X) :- in_elevator(X), below_target(X).
prev_lower_floor_to_target(X) :- in_elevator(X), above_target(X).

% Walk around a wall that stands between the agent and the target.
north_bypass_wall(X) :- wall_west(X), east_of_target(X).
north_bypass_wall(X) :- wall_east(X), west_of_target(X).
south_bypass_wall(X) :- wall_west(X), east_of_target(X).
south_bypass_wall(X) :- wall_east(X), west_of_target(X).
east_bypass_wall(X) :- wall_north(X), south_of_target(X).
east_bypass_wall(X) :- wall_south(X), north_of_target(X).
west_bypass_wall(X) :- wall_north(X), south_of_target(X).
west_bypass_wall(X) :- wall_south(X), north_of_target(X).
