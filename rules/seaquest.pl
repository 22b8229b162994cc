% ω-NUDGE for Atari Seaquest through OCAtari (the `[atari]` extra): attack while the air
% lasts, and surface when it runs low with a diver aboard; each is an option with a goal.
% `attack` learns from the game's points (its goal only ends it: running low on air earns
% nothing); `surface` learns from reaching the surface.

:- env gym("ALE/Seaquest-v5") with features = "nudge_dsl.envs.atari:Seaquest".

:- type sub = [player].
:- type bar = [oxygen_bar].

:- valuation oxygen_low(bar).
:- valuation at_surface(sub).
:- valuation has_diver(sub).

:- option attack(sub) over [fire, up_fire, down_fire, left_fire, right_fire]
    until oxygen_low(oxygen_bar)
    within 64
    with hidden = [64, 64], bonus = 0.0, extrinsic = 1.0.
:- option surface(sub) over [up, up_left, up_right]
    until at_surface(player)
    within 64
    with hidden = [64, 64].

attack(player) :- not oxygen_low(oxygen_bar).
attack(player) :- oxygen_low(oxygen_bar), not has_diver(player).
surface(player) :- oxygen_low(oxygen_bar), has_diver(player).
