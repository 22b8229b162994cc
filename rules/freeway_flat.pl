% The flat baseline for Atari Freeway: one head per action on the same object-centric
% observation. Train it with `--meta neural` (flat PPO); `nudge lint --meta neural` passes.

:- env gym("ALE/Freeway-v5") with features = "nudge_dsl.envs.atari:Freeway".

:- type player = [chicken].

:- action noop(player) = noop.
:- action up(player) = up.
:- action down(player) = down.
