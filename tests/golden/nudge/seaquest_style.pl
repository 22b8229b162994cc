% Imported from the NUDGE rule set seaquest_style/.
% import-nudge: grounded `X` to `img` in `noop(X):-.`: a fact, and `image` has one constant
% import-nudge: grounded `X` to `img` in `up_air(X):-oxygen_low(B).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `fire_left(X):-same_depth_enemy(P,E),visible_enemy(E),facing_left(P),right_of_enemy(P,E).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `left_to_diver(X):-right_of_diver(P,D),close_by_diver(P,D),visible_diver(D).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `up_evade(X):-close_by_missile(P,M),visible_missile(M).`: no body literal binds it, and `image` has one constant
% import-nudge: grounded `X` to `img` in `down_evade(X):-close_by_missile(P,M),visible_missile(M).`: no body literal binds it, and `image` has one constant

:- env seaquest_style.

:- type image = [img].
:- type player = [obj1].
:- type enemy = [obj2, obj3, obj4].
:- type diver = [obj5, obj6].
:- type missile = [obj7].

:- valuation oxygen_low(image).
:- valuation same_depth_enemy(player, enemy).
:- valuation visible_enemy(enemy).
:- valuation facing_left(player).
:- valuation right_of_enemy(player, enemy).
:- valuation right_of_diver(player, diver).
:- valuation close_by_diver(player, diver).
:- valuation visible_diver(diver).
:- valuation close_by_missile(player, missile).
:- valuation visible_missile(missile).

:- action noop(image) = noop.
:- action up_air(image) = up.
:- action fire_left(image) = fire.
:- action left_to_diver(image) = left.
:- action up_evade(image) = up.
:- action down_evade(image) = down.

noop(img).
up_air(img) :- oxygen_low(B).
fire_left(img) :-
    same_depth_enemy(P, E),
    visible_enemy(E),
    facing_left(P),
    right_of_enemy(P, E).
left_to_diver(img) :-
    right_of_diver(P, D),
    close_by_diver(P, D),
    visible_diver(D).
up_evade(img) :- close_by_missile(P, M), visible_missile(M).
down_evade(img) :- close_by_missile(P, M), visible_missile(M).
