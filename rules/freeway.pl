% ω-NUDGE for Atari Freeway through OCAtari (the `[atari]` extra): the chicken crosses
% the lower five lanes, then the upper five: each half is an option with a goal, over
% waiting and stepping up. A crossing puts the chicken back on the bottom sidewalk, which
% is the upper half's goal: no knock-back from the upper half reaches it. ALE v5
% defaults: frameskip 4, sticky actions 0.25.

:- env gym("ALE/Freeway-v5") with features = "nudge_dsl.envs.atari:Freeway".

:- type player = [chicken].

:- valuation upper_half(player).
:- valuation lower_half(player).
:- valuation at_sidewalk(player).

:- option cross_lower(player) over [noop, up]
    until upper_half(chicken)
    within 128
    with hidden = [64, 64].
:- option cross_upper(player) over [noop, up]
    until at_sidewalk(chicken)
    within 128
    with hidden = [64, 64].

cross_lower(chicken) :- lower_half(chicken).
cross_upper(chicken) :- upper_half(chicken).
