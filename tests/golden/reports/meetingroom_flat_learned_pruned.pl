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

% south/1
0.666667 :: south(X) :- south_free(X).

% west/1
1.0 :: west(X) :- west_free(X).

% east_to_target/1
0.619048 :: east_to_target(X) :- west_of_target(X).

% south_to_target/1
0.952381 :: south_to_target(X) :- north_of_target(X).

% north_to_elevator/1
0.571429 :: north_to_elevator(X) :-
    not_on_target_floor(X),
    south_of_elevator(X).

% east_to_elevator/1
0.904762 :: east_to_elevator(X) :- not_on_target_floor(X), west_of_elevator(X).

% west_to_elevator/1
0.52381 :: west_to_elevator(X) :- not_on_target_floor(X), east_of_elevator(X).

% next_upper_floor_to_target/1
0.857143 :: next_upper_floor_to_target(X) :- in_elevator(X), below_target(X).

% north_bypass_wall/1
0.809524 :: north_bypass_wall(X) :- wall_east(X), west_of_target(X).

% east_bypass_wall/1
0.761905 :: east_bypass_wall(X) :- wall_north(X), south_of_target(X).

% west_bypass_wall/1
0.714286 :: west_bypass_wall(X) :- wall_south(X), north_of_target(X).
