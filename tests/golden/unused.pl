% expect: 10:9: warning[W203]: type `spare` is never used
% expect: 12:14: warning[W203]: valuation `in_elevator` is never used in a rule or goal
% expect: 13:11: warning[W204]: no rule derives the option head `to_target`, so it is never chosen
% expect: 15:11: warning[W204]: no rule derives the action head `go_down`, so it is never chosen
% expect: 17:43: warning[W201]: variable `Y` occurs only once in the rule
% expect: 18:1: warning[W202]: this rule repeats the rule on line 17
% Lints: declarations nobody uses, heads nobody derives, singleton variables.
:- env meetingroom.
:- type agent = [agent].
:- type spare = [s1].
:- valuation below_target(agent).
:- valuation in_elevator(agent).
:- option to_target(agent) over [north, south].
:- action go_up(agent) = next.
:- action go_down(agent) = prev.

go_up(X) :- below_target(X), below_target(Y).
go_up(X) :- below_target(X), below_target(_Ignored).
