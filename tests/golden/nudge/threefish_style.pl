% Imported from the NUDGE rule set threefish_style/.
% import-nudge: renamed `type` to `type_` (a reserved word of the rule language)
% import-nudge: grounded `X` to `obj1` in `idle(X):-.`: a fact, and `agent` has one constant

:- env threefish_style.

:- type agent = [obj1].
:- type fish = [obj2, obj3].
:- type type_ = [agent, fish].

:- valuation type_(fish, type_).
:- valuation on_top(fish, agent).
:- valuation at_bottom(fish, agent).
:- valuation bigger_than(agent, fish).
:- valuation high_level(fish, agent).

:- action up_to_eat(agent) = up.
:- action down_to_eat(agent) = down.
:- action up_to_dodge(agent) = up.
:- action idle(agent) = idle.

up_to_eat(X) :- type_(F, fish), on_top(F, X), bigger_than(X, F).
down_to_eat(X) :- type_(F, fish), at_bottom(F, X), bigger_than(X, F).
up_to_dodge(X) :- type_(F, fish), high_level(F, X).
idle(obj1).
