% The flat baseline for MiniGrid's UnlockPickup: one head per action on the same object-centric
% observation. Train it with `--meta neural` (flat PPO); `nudge lint --meta neural` passes.

:- env gym("MiniGrid-UnlockPickup-v0")
    with features = "nudge_dsl.envs.minigrid:ObjectView".

:- type agent = [agent].

:- action left(agent) = left.
:- action right(agent) = right.
:- action forward(agent) = forward.
:- action pickup(agent) = pickup.
:- action drop(agent) = drop.
:- action toggle(agent) = toggle.
:- action done(agent) = done.
