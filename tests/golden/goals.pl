% expect: 15:9: warning[W203]: type `side` is never used
% expect: 23:31: error[E121]: the goal of `to_elevator` reads the option head `to_target`, which is a choice of the meta policy, not a fact of the state
% expect: 23:49: error[E101]: undefined predicate `lift/2`
% expect: 24:12: error[E122]: option `to_elevator` times out after 0 steps
% expect: 26:50: error[E104]: variable `Y` in `not north_free` of the goal of `to_target` is not bound by a positive goal atom
% expect: 27:35: error[E116]: `extrinsic` is the share of the environment reward, in [0, 1]
% expect: 29:41: error[E121]: the goal of `via` reads the option head `to_target` (through chosen → to_target), which is a choice of the meta policy, not a fact of the state
% expect: 29:62: error[E122]: option `via` times out after 3000000000 steps
% expect: 31:55: error[E103]: `left` is a `side`, but argument 1 of `in_elevator` is an `agent`, so the goal can never hold
% expect: 33:42: warning[W206]: the goal of `hold` holds wherever a rule chooses the option, so it ends after one step
% expect: 34:43: warning[W207]: the goal of `never` can never hold, so the option runs until it times out or the episode ends
% expect: 36:51: error[E116]: `step_cost` shapes the reward for reaching the option's goal, but `plain` has none
:- env meetingroom with n_buildings = 1, n_floors = 4.
:- type agent = [agent].
:- type side = [left, right].
:- valuation on_target_floor(agent).
:- valuation below_target(agent).
:- valuation in_elevator(agent).
:- valuation north_free(agent).

% a goal is checked like a rule body, and may not read the meta policy's choices
:- option to_elevator(agent) over [north, east, south, west]
    until in_elevator(agent), to_target(agent), lift(agent, X)
    within 0.
:- option to_target(agent) over [north, east, south, west]
    until on_target_floor(agent), not north_free(Y)
    with bonus = 2.0, extrinsic = 1.5.
% a derived predicate does not hide the meta policy's choice
:- option via(agent) over [north] until chosen(agent) within 3000000000.
% a constant of the wrong type makes the goal unreachable
:- option typed(agent) over [north] until in_elevator(left).
% W206: the goal holds wherever the option is chosen; W207: it never holds
:- option hold(agent) over [north] until below_target(agent).
:- option never(agent) over [north] until in_elevator(agent), not in_elevator(agent).
% the intrinsic reward needs a goal
:- option plain(agent) over [north] within 5 with step_cost = 0.1.
% a goal through a derived predicate, with a variable that means "some value"
:- option reach(agent) over [north] until ready(agent, S).

to_elevator(X) :- below_target(X).
to_target(X) :- on_target_floor(X).
hold(X) :- below_target(X).
never(X) :- on_target_floor(X).
plain(X) :- in_elevator(X).
reach(X) :- in_elevator(X).
typed(X) :- in_elevator(X).
via(X) :- in_elevator(X).
chosen(X) :- to_target(X).
ready(X, left) :- north_free(X).
