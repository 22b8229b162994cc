% expect: 10:43: error[E103]: `X` is an `image` as argument 1 of `east_of_target` but a `local_view` as argument 1 of `wall_west`, so the rule can never fire
% expect: 11:53: error[E103]: `view` is a `local_view`, but argument 1 of `east_of_target` is an `image`, so the rule can never fire
% Rules that a type mismatch makes dead: NUDGE silently turned them into FALSE.
:- type image = [img].
:- type local_view = [view].
:- valuation wall_west(local_view) = "golden_valuations.py:is_stuck".
:- valuation east_of_target(image) = "golden_valuations.py:is_stuck".
:- valuation seen(image) = "golden_valuations.py:is_stuck".

bypass(X) :- wall_west(X), east_of_target(X).
look(X) :- seen(X), wall_west(view), east_of_target(view).
go(X) :- seen(X), east_of_target(img).
