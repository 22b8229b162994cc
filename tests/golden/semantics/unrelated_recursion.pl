% The closure beside an unrelated recursive predicate that is always false: each
% component repeats on its own, so neither changes the other's passes or values.
% facts: v4(c1, c4) v4(c3, c1) v4(c4, c3) v4(c4, c4) v4(c5, c5) w(c0) w(c1) w(c2) w(c3) w(c4) w(c5)
:- type t = [c0, c1, c2, c3, c4, c5].
:- valuation v4(t, t).
:- valuation w(t).

1.0 :: d0(X, Y) :- v4(X, Y).
1.0 :: d0(X, Y) :- d0(X, Z), d0(Z, Y).
1.0 :: d3(X, Y) :- w(X), d3(Y, _).
