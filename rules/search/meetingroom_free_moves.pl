% The flat MeetingRoom search file with the four rules a user gives before searching: move
% where the way is free. `nudge search --keep-rules` keeps them and adds what it finds from
% the teacher (docs/search.md):
%   nudge train rules/meetingroom_flat.pl --meta neural --steps 1000000
%   nudge search rules/search/meetingroom_free_moves.pl --teacher runs/<that run> \
%       --negation --depth 2 --keep-rules -o searched.pl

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
:- action next(agent) = next.
:- action prev(agent) = prev.

north(X) :- north_free(X).
east(X) :- east_free(X).
south(X) :- south_free(X).
west(X) :- west_free(X).
