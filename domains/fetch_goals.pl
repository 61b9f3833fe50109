% fetch.pl plus the goal-directed fetch method of the notes' "Goals" slide.
include('fetch.pl').

% The goal-directed variant of fetch from the notes' "Goals" slide.
method(m_fetch_goal(R, C), fetch(R, C),
       [],
       [ achieve(pos(C) \= unknown),
         if(loc(R) \= pos(C), [move_to(R, pos(C))]),
         take(R, C, pos(C)) ]).

