% The flat baseline for Atari Seaquest: one head per action on the same object-centric
% observation. Train it with `--meta neural` (flat PPO); `nudge lint --meta neural` passes.

:- env gym("ALE/Seaquest-v5") with features = "nudge_dsl.envs.atari:Seaquest".

:- type sub = [player].

:- action noop(sub) = noop.
:- action fire(sub) = fire.
:- action up(sub) = up.
:- action right(sub) = right.
:- action left(sub) = left.
:- action down(sub) = down.
:- action up_right(sub) = up_right.
:- action up_left(sub) = up_left.
:- action down_right(sub) = down_right.
:- action down_left(sub) = down_left.
:- action up_fire(sub) = up_fire.
:- action right_fire(sub) = right_fire.
:- action left_fire(sub) = left_fire.
:- action down_fire(sub) = down_fire.
:- action up_right_fire(sub) = up_right_fire.
:- action up_left_fire(sub) = up_left_fire.
:- action down_right_fire(sub) = down_right_fire.
:- action down_left_fire(sub) = down_left_fire.
