% Blocks world with the method structure of GTPyhop's blocks_htn example
% (itself after Gupta and Nau's near-optimal algorithm), for benchmarks.
% Problems: blocks_sussman.pl, or from the generator: rae generate blocks N --seed S
% A problem declares type(block, [...]), init/2 facts and goal_pos/2 facts.

state_var(pos(block), [table, hand | block]).
state_var(clear(block), boolean).
state_var(holding, [nil | block]).

action(pickup(B), [pos(B) = table, clear(B) = t, holding = nil],
       [pos(B) := hand, clear(B) := f, holding := B]).
action(unstack(B, C), [pos(B) = C, C \= table, clear(B) = t, holding = nil],
       [pos(B) := hand, clear(B) := f, holding := B, clear(C) := t]).
action(putdown(B), [pos(B) = hand],
       [pos(B) := table, clear(B) := t, holding := nil]).
action(stack(B, C), [pos(B) = hand, clear(C) = t],
       [pos(B) := C, clear(B) := t, holding := nil, clear(C) := f]).

% is_done(B): B and everything under it are where the goal wants them.
derived(is_done(table), true).
derived(is_done(B), [B \= table, \+ (goal_pos(B, G), G \= pos(B)),
                     (pos(B) = table ; is_done(pos(B)))]).

% status(B, S), as GTPyhop computes it: the first case that applies.
derived(status(B, S),
        [ (   is_done(B) -> S = done
          ;   clear(B) = f -> S = inaccessible
          ;   (\+ goal_pos(B, _) ; goal_pos(B, table)) -> S = move_to_table
          ;   goal_pos(B, C), is_done(C), clear(C) = t -> S = move_to_block
          ;   S = waiting
          ) ]).

% movable(B, Dest): B can go straight to its final place Dest.
derived(movable(B, D),
        [ status(B, S),
          (   S = move_to_table -> D = table
          ;   S = move_to_block -> goal_pos(B, D)
          ) ]).

% move_blocks: the first clear block (in declaration order) that can go to
% its final place goes there; else a clear waiting block not on the table
% goes to the table; else nothing needs moving. (GTPyhop: m_moveblocks.)
method(m_moveblocks, move_blocks,
       [],
       [ if(some(B-D, [isa(B, block), clear(B) = t, movable(B, D)]),
            [take(B), put(B, D), move_blocks],
            if(some(B1, [isa(B1, block), clear(B1) = t, status(B1, waiting),
                         pos(B1) \= table]),
               [take(B1), put(B1, table), move_blocks],
               [])) ]).

method(m_take(B), take(B), [clear(B) = t],
       [ if(pos(B) = table, [pickup(B)], [unstack(B, pos(B))]) ]).

method(m_put(B, Dest), put(B, Dest), [holding = B],
       [ if(Dest = table, [putdown(B)], [stack(B, Dest)]) ]).
