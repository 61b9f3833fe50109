% Dead ends for depth-first search: 16 independent choices, and a check at
% the end that only one combination passes. SeRPE tries the methods in
% order, so it meets 2^16 - 1 failing checks before the one that works;
% the ASP engine propagates the check's precondition back to every choice.
%   rae plan domains/dead_ends.pl --node-limit 100000      # node_limit
%   rae plan domains/dead_ends.pl --backend asp            # solved

type(bit, [b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11, b12, b13, b14, b15, b16]).

state_var(v(bit), boolean, f).

action(set_off(B), [], [v(B) := f]).
action(set_on(B), [], [v(B) := t]).

method(m_off(B), choose(B), [], [set_off(B)]).     % tried first
method(m_on(B), choose(B), [], [set_on(B)]).

method(m_all, all, [], [choose(b1), choose(b2), choose(b3), choose(b4), choose(b5), choose(b6), choose(b7), choose(b8), choose(b9), choose(b10), choose(b11), choose(b12), choose(b13), choose(b14), choose(b15), choose(b16), check]).
method(m_check, check, [forall(isa(B, bit), v(B) = t)], []).

task(all).
