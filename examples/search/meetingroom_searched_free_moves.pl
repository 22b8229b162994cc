% Found by `nudge search` from the teacher run
%   /tmp/s27/teachers/meetingroom_flat-neural-seed0-20261222-095353
% on 10,000 of its states (seed 0), beam 5, depth 2, top 3 per head, with negation.
% Each rule's score is its soft F1 against the teacher's choice of its head.
% The search file's own rules of these heads are kept, above the found ones.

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

% north (north): the teacher's choice on 22.9% of the states; the search's rules, with any equal to a kept one, together score 0.530
% score 0.496, precision 0.408, coverage 0.632, fires on 35.5%
north(X) :- south_of_elevator(X).
% score 0.406, precision 0.489, coverage 0.347, fires on 16.3%
north(agent) :- not north_of_elevator(agent), not east_free(agent).
% score 0.350, precision 0.297, coverage 0.428, fires on 33.1%
north(X) :- north_free(X), not not_on_target_floor(X).

% east (east): the teacher's choice on 23.5% of the states; the search's rules, with any equal to a kept one, together score 0.558
% score 0.493, precision 0.397, coverage 0.652, fires on 38.6%
east(X) :- west_of_elevator(X).
% score 0.344, precision 0.469, coverage 0.271, fires on 13.6%
east(X) :- west_of_target(X), not not_on_target_floor(X).
% score 0.331, precision 0.418, coverage 0.274, fires on 15.4%
east(agent) :- not east_of_elevator(agent), not north_free(agent).

% south (south): the teacher's choice on 22.0% of the states; the search's rules, with any equal to a kept one, together score 0.546
% score 0.467, precision 0.483, coverage 0.453, fires on 20.6%
south(X) :- north_of_elevator(X), not_on_target_floor(X).
% score 0.358, precision 0.343, coverage 0.374, fires on 23.9%
south(X) :- north_of_target(X), not not_on_target_floor(X).

% west (west): the teacher's choice on 25.4% of the states; the search's rules, with any equal to a kept one, together score 0.532
% score 0.480, precision 0.394, coverage 0.616, fires on 39.7%
west(X) :- east_of_elevator(X).
% score 0.399, precision 0.392, coverage 0.405, fires on 26.2%
west(X) :- east_of_target(X), not not_on_target_floor(X).

% next (next): the teacher's choice on 2.3% of the states; the search's rules, with any equal to a kept one, together score 0.743
% score 0.743, precision 1.000, coverage 0.591, fires on 1.4%
next(X) :- in_elevator(X), below_target(X).

% prev (prev): the teacher's choice on 3.9% of the states; the search's rules, with any equal to a kept one, together score 0.569
% score 0.569, precision 1.000, coverage 0.397, fires on 1.5%
prev(X) :- in_elevator(X), above_target(X).
