% expect: 6:14: error[E108]: valuation `below_target` names no function and no environment
% expect: 7:26: error[E111]: action `next` needs an environment, and none is declared
% expect: 8:30: error[E111]: `go_up_fast` is not an option, and without an environment it cannot be an action
% Actions and env-named valuations need a declared environment.
:- type agent = [agent].
:- valuation below_target(agent).
:- action go_up(agent) = next.
:- option climb(agent) over [go_up_fast].
go_up(X) :- below_target(X).
climb(X) :- below_target(X).
