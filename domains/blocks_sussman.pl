% The Sussman anomaly: c on a, a and b on the table; goal a on b on c.
type(block, [a, b, c]).
init(pos(a), table). init(pos(b), table). init(pos(c), a).
init(clear(a), f).   init(clear(b), t).   init(clear(c), t).
init(holding, nil).
goal_pos(a, b). goal_pos(b, c). goal_pos(c, table).
task(move_blocks).
