% expect: 6:9: error[E119]: type `nothing` has no constants
% expect: 7:19: error[E112]: unknown type `agnt`
% expect: 11:1: error[E115]: `near` is a valuation predicate; rules cannot derive it
% Declarations that name unknown types, empty types, and rules for valuations.
:- type agent = [agent].
:- type nothing = [].
:- valuation seen(agnt) = "golden_valuations.py:is_stuck".
:- valuation near(agent) = "golden_valuations.py:is_stuck".
:- valuation void(nothing) = "golden_valuations.py:is_stuck".

near(X) :- near(X).
look(X) :- near(X), void(_).
spot(X) :- near(X), seen(X).
