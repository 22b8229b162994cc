% ω-NUDGE for GetOut (NUDGE's platformer): fetch the key, then walk to the door, and get
% past the enemy when it comes close. The rules point the walking with NUDGE's direction
% predicates, one step at a time; getting past the enemy is a learned option, ended by
% its goal: more than 2 apart. Train with `--preset fast --set gamma=0.99 --set
% gae_lambda=0.95`: the key can lie 40 steps away, past the default γ = 0.9's horizon
% (docs/results.md, NUDGE's games).

:- env getout.

:- type object = [agent, key, door, enemy].
:- type image = [img].

:- valuation closeby(object, object).
:- valuation safe(object, object).
:- valuation on_left(object, object).
:- valuation on_right(object, object).
:- valuation have_key(image).
:- valuation not_have_key(image).

% one step each way: all the rules leave them to learn is their weights
:- option step_left(image) over [left] within 1 with hidden = [64, 64].
:- option step_right(image) over [right] within 1 with hidden = [64, 64].
:- option dodge(image) over [stay, left, right, jump]
    until safe(agent, enemy)
    within 20
    with hidden = [64, 64].

step_left(img) :-
    not_have_key(img),
    on_left(key, agent),
    not closeby(agent, enemy).
step_right(img) :-
    not_have_key(img),
    on_right(key, agent),
    not closeby(agent, enemy).
step_left(img) :-
    have_key(img),
    on_left(door, agent),
    not closeby(agent, enemy).
step_right(img) :-
    have_key(img),
    on_right(door, agent),
    not closeby(agent, enemy).
dodge(img) :- closeby(agent, enemy).
