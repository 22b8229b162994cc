% expect: 9:25: error[E116]: `meetingroom` has no keyword `n_flors`
% expect: 9:52: error[E116]: `n_buildings` expects an integer, got a string
% expect: 9:73: error[E116]: `walls_fixed` expects `true` or `false`, got `1`
% expect: 10:22: error[E116]: keyword `max_steps` given twice
% expect: 11:1: error[E106]: a second `env` declaration
% expect: 14:14: error[E108]: valuation `in_elevatr/1`: `nudge_dsl.envs.meetingroom.valuations` has no function `in_elevatr`
% expect: 15:26: error[E110]: `meetingroom` has no action `nxt`
% expect: 16:28: error[E110]: `meetingroom` has no action `jump`
:- env meetingroom with n_flors = 4, n_buildings = "two", walls_fixed = 1,
    max_steps = 100, max_steps = 50.
:- env meetingroom.
:- type agent = [agent].
:- valuation below_target(agent).
:- valuation in_elevatr(agent).
:- action go_up(agent) = nxt.
:- action go_down(agent) = jump.
go_up(X) :- below_target(X).
go_down(X) :- in_elevatr(X).
