% expect: 15:14: error[E002]: unexpected character `;`
% expect: 16:12: error[E001]: unexpected `.`; expected `,` or `)`
% expect: 17:1: error[E001]: unexpected keyword `type`; expected a name, a number or `:-`
% expect: 18:1: error[E001]: unexpected variable `Head`; expected a name, a number or `:-`
% expect: 19:15: error[E001]: unexpected `.`; expected a name, `not` or `\+`
% expect: 20:11: error[E002]: unexpected character `'`
% expect: 21:29: error[E005]: unknown escape `\q` in string
% expect: 22:26: error[E001]: unexpected `]`; expected a name
% expect: 24:14: error[E001]: unexpected `:-`; expected `,` or `.`
% expect: 25:7: error[E001]: unexpected `.`; expected a name or a string
% expect: 26:15: error[E003]: unterminated string
% Syntax errors: each is reported once, and parsing resumes at the next clause.
:- type agent = [agent].
:- valuation p(agent) = "golden_valuations.py:is_stuck".
a(X) :- p(X) ; p(X).
b(X) :- p(X.
type(X) :- p(X).
Head(X) :- p(X).
c(X) :- p(X), .
d(X) :- p('x').
:- valuation q(agent) = "bad \q escape".
:- option o(agent) over [] .
e(X) :- p(X).
f(X) :- p(X) :- p(X).
:- env.
g(X) :- p(X), "unterminated
h(X) :- p(X).
