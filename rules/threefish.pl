% ω-NUDGE for ThreeFish (NUDGE's fish game): swim at the smaller fish, and flee the bigger
% one while it is close. The rules point the hunt with NUDGE's direction predicates, one
% step at a time; fleeing is a learned option over the five moves, ended by its goal: the
% bigger fish no longer close. Train with `--preset fast --set gamma=0.99 --set
% gae_lambda=0.95` (docs/results.md).

:- env threefish.

:- type agent = [agent].
:- type fish = [small, big].
:- type image = [img].

:- valuation closeby(agent, fish).
:- valuation on_top(fish, agent).
:- valuation at_bottom(fish, agent).
:- valuation on_left(fish, agent).
:- valuation on_right(fish, agent).

% one step each way: all the rules leave them to learn is their weights
:- option up_to_eat(image) over [up] within 1 with hidden = [64, 64].
:- option down_to_eat(image) over [down] within 1 with hidden = [64, 64].
:- option left_to_eat(image) over [left] within 1 with hidden = [64, 64].
:- option right_to_eat(image) over [right] within 1 with hidden = [64, 64].
:- option flee(image) over [left, down, idle, up, right]
    until not closeby(agent, big)
    within 10
    with hidden = [64, 64].

up_to_eat(img) :- on_top(small, agent), not closeby(agent, big).
down_to_eat(img) :- at_bottom(small, agent), not closeby(agent, big).
left_to_eat(img) :- on_left(small, agent), not closeby(agent, big).
right_to_eat(img) :- on_right(small, agent), not closeby(agent, big).
flee(img) :- closeby(agent, big).
