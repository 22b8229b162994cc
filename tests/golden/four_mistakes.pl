% expect: 14:17: error[E101]: undefined predicate `on_targt_floor/1`
% expect: 15:19: error[E102]: `below_target` takes 1 argument, but 2 are given
% expect: 16:34: error[E004]: missing `.` at the end of the clause
% expect: 17:33: error[E105]: unknown constant `02`
% A misspelled predicate, a wrong arity, a missing full stop and a `02` token:
% four located diagnostics in one run.
:- env meetingroom.
:- type agent = [agent].
:- valuation on_target_floor(agent).
:- valuation below_target(agent).
:- option to_target(agent) over [north, east, south, west].
:- option to_elevator(agent) over [north, east, south, west].

to_target(X) :- on_targt_floor(X).
to_elevator(X) :- below_target(X, X).
to_elevator(X) :- below_target(X)
to_target(X) :- on_target_floor(02), on_target_floor(X).
