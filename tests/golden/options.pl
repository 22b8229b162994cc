% expect: 14:26: error[E117]: options choose over each other in a cycle: a → b → a
% expect: 16:29: error[E113]: `walk` is neither an option nor an action of `meetingroom`
% expect: 16:42: error[E113]: `north` is listed twice
% expect: 16:63: error[E116]: `hidden` expects a list of positive layer widths
% expect: 16:72: error[E116]: options have no keyword `frozn`
% expect: 17:46: error[E116]: `frozen` expects `true`, `false` or a list of parts
% expect: 17:75: error[E116]: `checkpoint` expects a string path
% expect: 19:26: error[E113]: `step` is an action head; options choose over env actions or other options
% expect: 23:1: error[E118]: option `d` is chosen by the neural option `c`, so this rule has no effect
% Option hierarchies: cycles, unknown choices and bad keywords.
:- env meetingroom.
:- type agent = [agent].
:- valuation below_target(agent).
:- option a(agent) over [b, north].
:- option b(agent) over [a, south].
:- option c(agent) over [d, walk, north, north] with hidden = [16, 0], frozn = true.
:- option d(agent) over [east] with frozen = [actor, brain], checkpoint = 3.
:- action step(agent) = east.
:- option e(agent) over [step].

a(X) :- below_target(X).
c(X) :- below_target(X).
d(X) :- below_target(X).
e(X) :- below_target(X).
step(X) :- below_target(X).
